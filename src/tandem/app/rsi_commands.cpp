#include "tandem/app/rsi_commands.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <sched.h>
#include <sys/mman.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "tandem/app/driver_choice.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/app/walkthrough_rsi.hpp"
#include "tandem/core/config.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/runtime/rsi_driver.hpp"
#include "tandem/runtime/rsi_fake_controller.hpp"

namespace tandem::app {

namespace {
namespace rsi_cli {  // unique names: app/ is built as a unity build

constexpr int kOk = 0, kRunFailed = 1;

struct FakeOptions {
  std::string source;  // scenario file or robot
  int port = 49152;
  double latency_ms = 0.0, jitter_ms = 0.0, loss = 0.0;
  int late_limit = 10;
  int holdon = 1;
  int period_ms = 4;
  double seconds = 0.0;  // 0: until Ctrl-C
  bool kinematic = false;
  bool rt = false;
  std::uint64_t seed = 1;
  bool json = false;
};

struct CheckOptions {
  std::string robot;  // HOST:PORT
  std::string bind;   // default: 127.0.0.1 for a loopback robot, else 0.0.0.0
  double seconds = 10.0;
  int period_ms = 4;
  int dof = 6;  // axes A1..A<dof> in AIPos and AK
  double amplitude_deg = 0.5;
  double frequency_hz = 0.2;
  double timeout_ms = 100.0;
  bool json = false;
  bool rt = false;
};

FakeOptions fake_opts;
CheckOptions check_opts;
CLI::App* fake_cmd = nullptr;
CLI::App* check_cmd = nullptr;

// Ctrl-C: the loops poll this once per cycle.
std::atomic<bool> interrupted{false};
void on_sigint(int) { interrupted.store(true); }

/// --rt: lock memory and ask for SCHED_FIFO; says on stderr what it got (never fails the run).
void try_realtime(int priority, bool quiet) {
  std::string what;
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    what += fmt::format("mlockall failed ({}); ", std::strerror(errno));
  sched_param sp{};
  sp.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    what += fmt::format(
        "SCHED_FIFO {} not permitted ({}): running with normal priority, expect "
        "late answers under load (run as root or grant CAP_SYS_NICE / rtprio)",
        priority, std::strerror(errno));
  else
    what += fmt::format("SCHED_FIFO priority {}", priority);
  if (!quiet) std::cerr << "real-time: " << what << "\n";
}

/// A robot description and its start pose from a robot name/file or a scenario file.
/// `scenario` receives the scenario when the source is one.
std::pair<model::RobotDescription, JointVec> robot_and_start(const std::string& source,
                                                             std::optional<Scenario>& scenario) {
  const std::filesystem::path p(source);
  if (std::filesystem::is_regular_file(p) && p.extension() != ".urdf") {
    YAML::Node n;
    try {
      n = YAML::LoadFile(p.string());
    } catch (const YAML::Exception& e) {
      throw ConfigError::file_problem(p.string(), e.what());
    }
    if (!n.IsMap())  // e.g. garbage that parses as one scalar
      throw ConfigError::file_problem(p.string(), "not a scenario or robot description (a map of keys)");
    if (!n["joints"]) {  // not a robot description: a scenario
      scenario = load_scenario(p);
      return {scenario->robot_description, scenario->robot_description.home};
    }
  }
  model::RobotDescription r = model::load_robot(model::find_robot_file(source));
  JointVec home = r.home;
  return {std::move(r), home};
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

int run_fake_controller(const FakeOptions& o) {
  std::optional<Scenario> scenario;
  auto [robot, q_start] = robot_and_start(o.source, scenario);
  // A scenario's cell.runtime.fake_rsi (its RSI cycle, its seed) unless an option says otherwise.
  runtime::RsiFakeControllerParams p = scenario ? scenario->runtime.fake_rsi : runtime::RsiFakeControllerParams{};
  const auto given = [&](const char* option) { return !scenario || fake_cmd->count(option) > 0; };
  p.sensor_port = o.port;
  p.period = given("--period-ms") ? o.period_ms * 1e-3 : scenario->runtime.rsi.period;
  if (given("--latency-ms")) p.latency = o.latency_ms * 1e-3;
  if (given("--jitter-ms")) p.jitter = o.jitter_ms * 1e-3;
  if (given("--loss")) p.loss = o.loss;
  if (given("--late-limit")) p.late_limit = o.late_limit;
  if (given("--holdon")) p.holdon = o.holdon;
  p.use_mujoco = !o.kinematic;
  p.seed = given("--seed") ? o.seed : static_cast<std::uint64_t>(scenario->cell.seed);
  // A walk-through scenario: its cell with the tool and the painter who teaches by hand.
  const bool painter = scenario && scenario->type == "walkthrough" && !o.kinematic;
  std::unique_ptr<WalkthroughFakeCell> walkthrough;
  std::unique_ptr<runtime::RsiFakeController> bare;
  if (painter)
    walkthrough = std::make_unique<WalkthroughFakeCell>(*scenario, p);
  else
    bare = std::make_unique<runtime::RsiFakeController>(robot, q_start, p);
  runtime::RsiFakeController& fc = painter ? walkthrough->controller() : *bare;
  if (o.rt) try_realtime(80, o.json);
  if (!o.json)
    std::cerr << fmt::format(
        "fake RSI controller: {} ({} axes, {}), sending <Rob> every {} ms to 127.0.0.1:{}; "
        "HOLDON={}, late limit {}; Ctrl-C to end\n",
        robot.name, robot.dof(),
        o.kinematic ? "kinematic" : painter ? "MuJoCo cell, the scenario's painter at the tool" : "MuJoCo cell",
        1e3 * p.period, o.port, p.holdon, p.late_limit);
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  const double chunk = 0.1;  // s: run in slices so Ctrl-C is seen
  double elapsed = 0.0;
  while (!interrupted.load() && !fc.stopped() && (o.seconds <= 0.0 || elapsed < o.seconds - 1e-9)) {
    const double slice = o.seconds > 0.0 ? std::min(chunk, o.seconds - elapsed) : chunk;
    fc.run(slice);
    elapsed += slice;
  }
  const auto& c = fc.counters();
  nlohmann::json j{{"cycles", c.cycles},
                   {"sent", c.sent},
                   {"dropped", c.dropped},
                   {"answers", c.answers},
                   {"late_answers", c.late_answers},
                   {"stale_answers", c.stale_answers},
                   {"malformed_answers", c.malformed_answers},
                   {"max_late_in_row", c.max_late_in_row},
                   {"overruns", c.overruns},
                   {"max_wake_late_ms", c.max_wake_late * 1e3},
                   {"limited_cycles", c.limited},
                   {"waiting_cycles", c.waiting},
                   {"stopped", fc.stopped()},
                   {"period_ms", 1e3 * p.period},
                   {"latency_ms", 1e3 * p.latency},
                   {"jitter_ms", 1e3 * p.jitter},
                   {"loss", p.loss},
                   {"late_limit", p.late_limit},
                   {"holdon", p.holdon},
                   {"seed", p.seed},
                   {"stop_reason", fc.stop_reason()}};
  if (o.json) {
    std::cout << j.dump() << std::endl;
  } else {
    std::cout << fmt::format(
        "cycles {}  sent {}  dropped {}  answers {}  late answers {} (max {} in a row)  stale {}  "
        "malformed {}  waiting for the sensor side {}  own overruns {} (latest start {:.2f} ms "
        "late)\n",
        c.cycles, c.sent, c.dropped, c.answers, c.late_answers, c.max_late_in_row, c.stale_answers,
        c.malformed_answers, c.waiting, c.overruns, c.max_wake_late * 1e3);
  }
  if (fc.stopped()) {
    const std::string reason = fc.stop_reason();
    std::cerr << "fake controller stopped the motion: " << reason << "\n";
    if (reason != "stop_requested") return kRunFailed;  // a fault, not the sensor side's Stop
  }
  return kOk;
}

int run_rsi_check(const CheckOptions& o) {
  // Port 0: any free port, printed below (tests run in parallel without choosing one).
  const RobotAddress robot = parse_robot_address(o.robot, "rsi-check --robot", 0);
  const std::string& host = robot.host;
  const int port = robot.port;
  runtime::RsiDriverParams p;
  p.robot_address = host;
  p.port = port;
  p.bind_address =
      !o.bind.empty() ? o.bind : (host.rfind("127.", 0) == 0 ? "127.0.0.1" : "0.0.0.0");
  p.period = o.period_ms * 1e-3;
  p.dof = o.dof;
  p.timeout = o.timeout_ms * 1e-3;
  runtime::RsiDriver d(p);
  if (!o.json || port == 0)  // with port 0 the caller needs the one bound
    std::cerr << fmt::format("rsi-check: waiting for <Rob> from {} on UDP {}:{} ...\n", host,
                             p.bind_address, d.local_port())
              << std::flush;
  if (o.rt) try_realtime(70, o.json);
  d.start(JointVec());  // no expected pose: the check moves around wherever RSI was started
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  const JointVec q0 = d.q_start();
  std::vector<double> latency_us;
  latency_us.reserve(static_cast<std::size_t>(o.seconds / p.period) + 16);
  runtime::DriverMeasurement m;
  runtime::DriverCommand c;
  c.q_set = q0;
  const std::int64_t stamp0 = d.last_packet().ipoc;
  const double amplitude = o.amplitude_deg / runtime::rsi::kDegPerRad;
  runtime::DriverFault fatal = runtime::DriverFault::none;
  while (!interrupted.load()) {
    const Status s = d.read(m);
    if (s == Status::fault && d.fault() == runtime::DriverFault::timeout) {
      fatal = runtime::DriverFault::timeout;
      break;
    }
    if (s == Status::fault) continue;  // counted by the driver; nothing to answer
    const double t = static_cast<double>(d.last_packet().ipoc - stamp0) * 1e-3;
    if (t >= o.seconds) break;
    const double offset = amplitude * std::sin(2.0 * std::numbers::pi * o.frequency_hz * t);
    for (int k = 0; k < q0.size(); ++k) c.q_set[k] = q0[k] + offset;
    d.write(c);
    latency_us.push_back(static_cast<double>(d.last_answer_latency_ns()) * 1e-3);
  }
  // Answer the last packet with Stop: the controller ends the RSI motion where it is (a normal
  // end, not a late-answer fault).
  c.stop = true;
  d.write(c);
  const auto& k = d.counters();
  const double p50 = percentile(latency_us, 0.5), p99 = percentile(latency_us, 0.99);
  const double mx =
      latency_us.empty() ? 0.0 : *std::max_element(latency_us.begin(), latency_us.end());
  d.stop();
  if (o.json) {
    std::cout << nlohmann::json{{"packets", k.packets},
                                {"answers", k.answers},
                                {"late_packets", k.late_packets},
                                {"lost_packets", k.skipped_ipoc},
                                {"malformed", k.malformed},
                                {"wrong_joint_count", k.wrong_joint_count},
                                {"repeated_ipoc", k.repeated_ipoc},
                                {"invalid_values", k.invalid_values},
                                {"foreign", k.foreign},
                                {"answer_latency_us_p50", p50},
                                {"answer_latency_us_p99", p99},
                                {"answer_latency_us_max", mx},
                                {"fault", runtime::to_string(fatal)}}
                     .dump()
              << std::endl;
  } else {
    std::cout << fmt::format(
        "packets {}  answers {}  answer latency p50 {:.1f} us  p99 {:.1f} us  max {:.1f} us\n"
        "late <Rob> (a gap over 1.5 cycles, or queued behind a newer one) {}  lost (skipped IPOC) {}  malformed {}  wrong joint count {}  repeated IPOC {}  "
        "invalid values {}  from other hosts {}\n",
        k.packets, k.answers, p50, p99, mx, k.late_packets, k.skipped_ipoc, k.malformed,
        k.wrong_joint_count, k.repeated_ipoc, k.invalid_values, k.foreign);
  }
  if (fatal != runtime::DriverFault::none) {
    std::cerr << fmt::format(
        "error: driver fault: {} (no <Rob> for {} s: the controller stopped RSI)\n",
        runtime::to_string(fatal), p.timeout);
    return kRunFailed;
  }
  return kOk;
}

}  // namespace rsi_cli
}  // namespace

void add_rsi_commands(CLI::App& cli) {
  using namespace rsi_cli;
  auto* fake =
      cli.add_subcommand("fake-controller", "loopback robot controllers for testing drivers");
  fake->require_subcommand(1);
  fake_cmd = fake->add_subcommand(
      "rsi",
      "a KUKA RSI controller on 127.0.0.1: every 4 (or 12) ms it sends <Rob> to the sensor port, "
      "waits\n"
      "for the <Sen> answer with the same IPOC within the cycle and moves the MuJoCo cell toward\n"
      "start + AK within the robot's limits; counts late answers and stops beyond --late-limit;\n"
      "prints its counters at the end (exit 1 if it stopped the motion). With a scenario, its\n"
      "cell.runtime.fake_rsi, cell.runtime.rsi.period and cell.seed are the defaults of the options");
  auto& f = fake_opts;
  fake_cmd
      ->add_option("source", f.source,
                   "scenario YAML (its robot, start at home) or a robot name/file")
      ->required();
  fake_cmd->add_option("--port", f.port, "UDP port of the sensor side (RsiDriver) on 127.0.0.1")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  fake_cmd->add_option("--latency-ms", f.latency_ms, "delay of every outgoing <Rob>, ms")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  fake_cmd->add_option("--jitter-ms", f.jitter_ms, "extra uniform delay in [0, J], ms")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  fake_cmd->add_option("--loss", f.loss, "probability that a <Rob> is not sent")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  fake_cmd
      ->add_option("--late-limit", f.late_limit,
                   "late answers in a row tolerated; one more stops the motion")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  fake_cmd
      ->add_option("--holdon", f.holdon,
                   "HOLDON of the correction: 1 repeat the last, 0 reset to 0 (faults on the jump)")
      ->capture_default_str()
      ->check(CLI::IsMember({0, 1}));
  fake_cmd->add_option("--period-ms", f.period_ms, "RSI cycle, ms")
      ->capture_default_str()
      ->check(CLI::IsMember({4, 12}));
  fake_cmd->add_option("--seconds", f.seconds, "run time, s (default: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  fake_cmd->add_option("--seed", f.seed, "seed of latency jitter and loss")->capture_default_str();
  fake_cmd->add_flag("--kinematic", f.kinematic,
                     "no MuJoCo cell: AIPos is the interpolated set-point");
  fake_cmd->add_flag("--rt", f.rt, "mlockall and SCHED_FIFO (priority 80) when permitted");
  fake_cmd->add_flag("--json", f.json, "print one JSON object with the counters on stdout");

  auto& c = check_opts;
  check_cmd = cli.add_subcommand(
      "rsi-check",
      "check an RSI link: runs the RSI driver, answering a small sine motion (all axes) around "
      "the\n"
      "pose where RSI started, and prints the answer latency p50/p99/max (from receiving <Rob> to\n"
      "sending <Sen>) and the late, lost and malformed packets (exit 1 if the link times out)");
  check_cmd
      ->add_option("--robot", c.robot,
                   "HOST:PORT: the controller's address, and the local UDP port its RSI ETHERNET "
                   "object sends to (0: any free port, printed on stderr)")
      ->required();
  check_cmd->add_option(
      "--bind", c.bind,
      "local IPv4 to listen on (default 127.0.0.1 for a 127.x robot, else 0.0.0.0)");
  check_cmd->add_option("--seconds", c.seconds, "length of the check, s (controller time)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  check_cmd->add_option("--period-ms", c.period_ms, "RSI cycle, ms")
      ->capture_default_str()
      ->check(CLI::IsMember({4, 12}));
  check_cmd->add_option("--dof", c.dof, "robot axes A1..A<N> the controller sends")
      ->capture_default_str()
      ->check(CLI::Range(1, 6));
  check_cmd->add_option("--amplitude-deg", c.amplitude_deg, "sine amplitude on every axis, deg")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  check_cmd->add_option("--frequency-hz", c.frequency_hz, "sine frequency, Hz")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 2.0));
  check_cmd
      ->add_option("--timeout-ms", c.timeout_ms,
                   "no <Rob> for this long is the fault 'timeout', ms")
      ->capture_default_str()
      ->check(CLI::Range(12.0, 10000.0));
  check_cmd->add_flag(
      "--rt", c.rt, "mlockall and SCHED_FIFO (priority 70) when permitted, as on the real cell PC");
  check_cmd->add_flag("--json", c.json, "print one JSON object on stdout");
}

std::optional<int> run_rsi_command() {
  using namespace rsi_cli;
  if (fake_cmd && *fake_cmd) return run_fake_controller(fake_opts);
  if (check_cmd && *check_cmd) return run_rsi_check(check_opts);
  return std::nullopt;
}

}  // namespace tandem::app
