#include "tandem/app/dds_perf_command.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/runtime/dds_cell_publisher.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/realtime_executor.hpp"

namespace tandem::app {

namespace {

constexpr const char* kSkeletonTopic = "rt/tandem/skeleton_fused";

struct PerfCli {
  CLI::App* cmd = nullptr;
  double seconds = 60.0;
  double rate = 1000.0;
  double skeleton_rate = 30.0;
  bool reliable = false;
  int domain = 0;
  std::string config;
  std::string role = "pub";
  bool json = false;
  int fifo_priority = 80;
};
PerfCli& perf_cli() {
  static PerfCli c;
  return c;
}

double monotonic_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

runtime::DdsParams dds_params(const PerfCli& c) {
  runtime::DdsParams p;
  p.domain_id = c.domain;
  p.config = c.config;
  return p;
}

runtime::DdsQosSpec stream_qos(const PerfCli& c, bool reader) {
  runtime::DdsQosSpec q = runtime::DdsQosSpec::state();
  if (c.reliable) {
    q.reliability = runtime::DdsReliability::reliable;
    q.depth = 1000;
  } else if (reader) {
    q.depth = 100;
  }
  return q;
}

// The executor's last stage: the state of the period, stamped with CLOCK_MONOTONIC at the push
// and numbered in q[0] (the latency and the losses the subscriber measures).
class PerfTap final : public runtime::Stage {
 public:
  explicit PerfTap(runtime::CellStatePublisher& pub) : pub_(pub) {}
  const char* name() const noexcept override { return "dds_perf_tap"; }
  void update(runtime::Cycle& c) noexcept override {
    if (c.measurement == nullptr || !running_.load(std::memory_order_acquire)) return;
    state_.q = c.measurement->q;
    state_.qd = c.measurement->qd;
    state_.q[0] = static_cast<double>(seq_++);
    state_.time = monotonic_s();
    pub_.push(state_);
  }
  void start() noexcept { running_.store(true, std::memory_order_release); }
  void stop() noexcept { running_.store(false, std::memory_order_release); }
  std::uint64_t sent() const noexcept { return seq_; }

 private:
  runtime::CellStatePublisher& pub_;
  runtime::CellState state_;
  std::uint64_t seq_ = 0;
  std::atomic<bool> running_{false};
};

// ---------------------------------------------------------------- subscriber side
struct StreamStats {
  std::vector<double> latency_us;
  std::vector<bool> seen;
  std::uint64_t duplicates = 0, out_of_order = 0;
  std::int64_t last = -1;
  void add(std::int64_t seq, double latency) {
    if (seq < 0 || seq > 100'000'000) return;
    const auto i = static_cast<std::size_t>(seq);
    if (seen.size() <= i) seen.resize(i + 1, false);
    if (seen[i]) {
      ++duplicates;
      return;
    }
    seen[i] = true;
    if (seq < last) ++out_of_order;
    last = std::max(last, seq);
    latency_us.push_back(latency * 1e6);
  }
  nlohmann::json to_json() {
    std::sort(latency_us.begin(), latency_us.end());
    const auto q = [&](double p) {
      if (latency_us.empty()) return 0.0;
      const auto k =
          static_cast<std::size_t>(std::ceil(p * static_cast<double>(latency_us.size()))) -
          (p > 0 ? 1 : 0);
      return latency_us[std::min(k, latency_us.size() - 1)];
    };
    const auto received = static_cast<std::uint64_t>(latency_us.size());
    // Lost: numbers below the highest one received that never came (the sender's count tells
    // the tail, which the publishing side adds).
    const std::uint64_t span = last >= 0 ? static_cast<std::uint64_t>(last) + 1 : 0;
    return {{"received", received},
            {"highest_seq", last},
            {"missing_below_highest", span - received},
            {"duplicates", duplicates},
            {"out_of_order", out_of_order},
            {"latency_us", {{"p50", q(0.5)}, {"p90", q(0.9)}, {"p99", q(0.99)}, {"max", q(1.0)}}}};
  }
};

int run_sub(const PerfCli& c) {
  const runtime::DdsParticipant participant(dds_params(c));
  runtime::DdsReader joints(participant, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states",
                            stream_qos(c, true));
  runtime::DdsReader skeleton(participant, tandem_msgs_msg_dds__SkeletonFused__desc, kSkeletonTopic,
                              stream_qos(c, true));
  StreamStats js, sk;
  js.latency_us.reserve(static_cast<std::size_t>(c.seconds * c.rate * 1.1) + 16);
  std::atomic<double> last_sample{0.0};
  std::atomic<bool> stop{false};
  const auto loop = [&](runtime::DdsReader& r, auto&& on_sample) {
    while (!stop.load()) {
      r.take(
          [&](const void* s) {
            on_sample(s, monotonic_s());
            last_sample.store(monotonic_s());
          },
          0.05);
    }
  };
  std::thread tj([&] {
    loop(joints, [&](const void* s, double now) {
      const auto& m = *static_cast<const sensor_msgs_msg_dds__JointState_*>(s);
      if (m.position._length == 0) return;
      js.add(std::llround(m.position._buffer[0]), now - runtime::from_ros_time(m.header.stamp));
    });
  });
  std::thread ts([&] {
    loop(skeleton, [&](const void* s, double now) {
      const auto& m = *static_cast<const tandem_msgs_msg_dds__SkeletonFused_*>(s);
      sk.add(std::llround(m.age), now - runtime::from_ros_time(m.header.stamp));
    });
  });
  // Until 1.5 s without samples once they came, or the run's length and a margin.
  const double start = monotonic_s();
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double now = monotonic_s();
    const double last = last_sample.load();
    if ((last > 0.0 && now - last > 1.5) || now - start > c.seconds + 20.0) break;
  }
  stop.store(true);
  joints.wake();
  skeleton.wake();
  tj.join();
  ts.join();
  std::cout << nlohmann::json{{"joint_states", js.to_json()}, {"skeleton", sk.to_json()}}.dump()
            << std::endl;
  return 0;
}

// ---------------------------------------------------------------- publisher side
int run_pub(const PerfCli& c) {
  // The subscriber: this binary again, its stdout into a pipe.
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("dds-perf: pipe failed");
  const pid_t child = fork();
  if (child == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    const std::string self = "/proc/self/exe";
    std::vector<std::string> args = {self,        "dds-perf",
                                     "--role",    "sub",
                                     "--domain",  std::to_string(c.domain),
                                     "--seconds", fmt::format("{}", c.seconds)};
    if (c.reliable) args.push_back("--reliable");
    if (!c.config.empty()) {
      args.push_back("--dds-config");
      args.push_back(c.config);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(self.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);

  const runtime::DdsParticipant participant(dds_params(c));
  runtime::CellStatePublisherParams pp;
  pp.joint_names = {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"};
  pp.clock = false;
  pp.queue = 256;
  pp.qos = stream_qos(c, false);
  runtime::CellStatePublisher pub(participant, pp);
  runtime::DdsWriter skeleton(participant, tandem_msgs_msg_dds__SkeletonFused__desc, kSkeletonTopic,
                              stream_qos(c, false));
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while ((pub.joint_states().matched() == 0 || skeleton.matched() == 0) &&
         std::chrono::steady_clock::now() < wait_end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (pub.joint_states().matched() == 0 || skeleton.matched() == 0) {
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    std::cerr << "dds-perf: the subscriber process did not match within 15 s\n";
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its side of the match

  runtime::FakeDriverParams dp;
  dp.dof = 6;
  dp.period = 1.0 / c.rate;
  runtime::FakeDriver driver(dp);
  PerfTap tap(pub);
  runtime::Pipeline pipeline;
  pipeline.add(tap);
  runtime::RealtimeExecutorParams ep;
  ep.fifo_priority = c.fifo_priority;
  ep.lock_memory = true;
  runtime::RealtimeExecutor exec(driver, pipeline, ep);
  exec.start(JointVec::Zero(6));

  std::atomic<bool> skeleton_run{true};
  std::uint64_t skeleton_sent = 0;
  std::thread sk([&] {
    runtime::SkeletonSample s;
    s.known = true;
    for (int j = 0; j < model::kSkeletonJoints; ++j) {
      s.position[j] = Vec3(1.0, 0.1 * j, 1.0);
      s.valid[j] = true;
    }
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const auto period_ns = static_cast<long>(1e9 / c.skeleton_rate);
    while (skeleton_run.load()) {
      next.tv_nsec += period_ns;
      while (next.tv_nsec >= 1'000'000'000L) {
        next.tv_nsec -= 1'000'000'000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      s.age = static_cast<double>(skeleton_sent++);
      s.stamp = monotonic_s();
      const auto w = runtime::encode(s, "base_link");
      skeleton.write(&w);
    }
  });
  tap.start();
  std::this_thread::sleep_for(std::chrono::duration<double>(c.seconds));
  tap.stop();
  skeleton_run.store(false);
  sk.join();
  exec.stop();
  pub.stop();

  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  nlohmann::json sub = nlohmann::json::parse(out, nullptr, false);
  if (sub.is_discarded()) {
    std::cerr << "dds-perf: the subscriber printed no result\n";
    return 1;
  }
  const auto lost = [](const nlohmann::json& s, std::uint64_t sent) {
    return static_cast<std::int64_t>(sent) - s["received"].get<std::int64_t>();
  };
  const std::uint64_t js_sent = tap.sent() - pub.dropped();  // pushed and handed to dds_write
  sub["joint_states"]["sent"] = js_sent;
  sub["joint_states"]["lost"] = lost(sub["joint_states"], js_sent);
  sub["joint_states"]["queue_dropped"] = pub.dropped();
  sub["skeleton"]["sent"] = skeleton_sent;
  sub["skeleton"]["lost"] = lost(sub["skeleton"], skeleton_sent);
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  const nlohmann::json j = {
      {"seconds", c.seconds},
      {"rate_hz", c.rate},
      {"skeleton_rate_hz", c.skeleton_rate},
      {"qos", c.reliable ? "reliable, keep last 1000"
                         : "best effort (writer keep last 1, reader keep last 100)"},
      {"domain", c.domain},
      {"streams", sub},
      {"executor",
       {{"periods", exec.periods()},
        {"overruns", exec.overruns()},
        {"missed_periods", exec.missed_periods()},
        {"sched_fifo", exec.setup().fifo},
        {"mlockall", exec.setup().memory_locked},
        {"lateness_p99_us", us(exec.jitter().quantile(0.99))},
        {"lateness_max_us", us(exec.jitter().max())}}}};
  if (c.json) {
    std::cout << j.dump() << std::endl;
    return 0;
  }
  std::cout << fmt::format(
      "dds-perf: {:g} s, JointState at {:g} Hz and SkeletonFused at {:g} Hz over loopback, {}\n",
      c.seconds, c.rate, c.skeleton_rate, j["qos"].get<std::string>());
  for (const char* name : {"joint_states", "skeleton"}) {
    const auto& s = sub[name];
    std::cout << fmt::format(
        "  {:<13} sent {:>7} received {:>7} lost {:>5}  latency p50 {:.0f} us, p90 {:.0f} us, p99 "
        "{:.0f} us, max {:.0f} us\n",
        name, s["sent"].get<std::int64_t>(), s["received"].get<std::int64_t>(),
        s["lost"].get<std::int64_t>(), s["latency_us"]["p50"].get<double>(),
        s["latency_us"]["p90"].get<double>(), s["latency_us"]["p99"].get<double>(),
        s["latency_us"]["max"].get<double>());
  }
  std::cout << fmt::format(
      "  executor: {} periods, {} overruns, lateness p99 {:.0f} us, max {:.0f} us (SCHED_FIFO {}, "
      "mlockall {})\n",
      exec.periods(), exec.overruns(), us(exec.jitter().quantile(0.99)), us(exec.jitter().max()),
      exec.setup().fifo ? "yes" : "no", exec.setup().memory_locked ? "yes" : "no");
  return 0;
}

}  // namespace

void add_dds_perf_command(CLI::App& cli) {
  PerfCli& c = perf_cli();
  c.cmd = cli.add_subcommand(
      "dds-perf",
      "measure the cell's DDS streaming over loopback: JointState from the 1 kHz executor and a\n"
      "30 Hz skeleton to a second process; losses and latency p50/p99 (compare with ddsperf;\n"
      "docs/distribution.md)");
  c.cmd->add_option("--seconds", c.seconds, "how long to stream, s")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 86400.0));
  c.cmd->add_option("--rate", c.rate, "JointState rate (the executor's), Hz")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  c.cmd->add_option("--skeleton-rate", c.skeleton_rate, "skeleton rate, Hz")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  c.cmd->add_flag("--reliable", c.reliable,
                  "reliable streams (keep last 1000) instead of the state QoS");
  c.cmd->add_option("--domain", c.domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  c.cmd->add_option("--dds-config", c.config,
                    "Cyclone DDS XML configuration (default: the loopback one)");
  c.cmd->add_option("--fifo-priority", c.fifo_priority, "SCHED_FIFO priority of the loop (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  c.cmd->add_option("--role", c.role, "pub (default) or sub (the subscriber process it starts)")
      ->check(CLI::IsMember({"pub", "sub"}));
  c.cmd->add_flag("--json", c.json, "print one JSON object on stdout");
}

std::optional<int> run_dds_perf_command() {
  PerfCli& c = perf_cli();
  if (c.cmd == nullptr || !*c.cmd) return std::nullopt;
  return c.role == "sub" ? run_sub(c) : run_pub(c);
}

}  // namespace tandem::app
