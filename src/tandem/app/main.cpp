// tandem: the command-line front end. Exit codes: 0 ok, 1 a run failed its checks, 2 bad input.
#include <cstdio>
#include <iostream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tandem/app/dds_commands.hpp"
#include "tandem/app/dds_perf_command.hpp"
#include "tandem/app/dds_run.hpp"
#include "tandem/app/node_commands.hpp"
#include "tandem/app/driver_choice.hpp"
#include "tandem/app/excitation_runner.hpp"
#include "tandem/app/live_run.hpp"
#include "tandem/app/oscillation_study.hpp"
#include "tandem/app/prediction_commands.hpp"
#include "tandem/app/rt_check_command.hpp"
#include "tandem/app/rsi_commands.hpp"
#include "tandem/app/scenario_runner.hpp"
#include "tandem/app/schedule_command.hpp"
#include "tandem/app/serve_command.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/app/threshold_tuning.hpp"
#include "tandem/interaction/tool_identification.hpp"
#include "tandem/core/config.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/model/tool_description.hpp"

namespace {

using namespace tandem;

constexpr int kOk = 0, kChecksFailed = 1, kBadInput = 2;

struct CommonRunFlags {
  bool json = false;
  std::string out = "runs";
  std::optional<int> seed;
  std::optional<double> duration;
  std::string driver = "sim";  // `run` only
  std::string robot;
  app::DdsRunOptions dds;      // `run` only
  std::optional<std::string> configs;  // `run` only, prediction_loop scenarios
  std::optional<int> people;
  bool live = false;  // `run --live` and its options
  app::LiveRunOptions live_options;
  std::string tap_times;
};

void add_run_flags(CLI::App* cmd, CommonRunFlags& f) {
  cmd->add_flag("--json", f.json,
                "print one JSON object with the metrics on stdout (nothing else)");
  cmd->add_option("--out", f.out, "folder under which the run folder is created")
      ->capture_default_str();
  cmd->add_option("--seed", f.seed,
                  "override the scenario's seed (same seed: same run, bit for bit)");
  cmd->add_option("--duration", f.duration, "override the scenario's duration, s");
}

int run_one(const std::filesystem::path& file, const CommonRunFlags& f) {
  app::RunOptions o;
  o.driver = app::parse_driver_choice(f.driver, f.robot);  // sim: today's in-process run
  o.runs_root = f.out;
  o.seed = f.seed;
  o.duration = f.duration;
  o.configurations = f.configs;
  o.people = f.people;
  o.progress = !f.json;
  // Everything is loaded and validated before a folder is made or a step is taken.
  const app::Scenario s = app::with_options(app::load_scenario(file), o);
  // --dds: the cell's state on ROS 2 topics from the tap after the runner's own stages.
  std::optional<app::DdsRunPublisher> dds;
  if (f.dds.enabled) {
    dds.emplace(s, f.dds);
    o.stages_after.push_back(&dds->tap());
    o.cell_events = dds->events();
    dds->wait_for_readers();
  }
  std::string live_stats;
  app::RunResult r;
  if (f.live) {
    app::LiveRunOptions l = f.live_options;
    l.json = f.json;
    l.tap_times_csv = f.tap_times;
    app::LiveRunResult lr = app::run_live(s, o, l);
    r = std::move(lr.run);
    live_stats = std::move(lr.stats_json);
  } else {
    r = app::run_scenario(s, o);
  }
  if (dds) dds->stop();
  if (f.json) {
    nlohmann::json j = r.to_json();
    if (dds) j["dds"] = dds->summary();
    std::cout << j.dump() << std::endl;
  } else {
    std::cout << app::format_metrics_table(r) << "  report: " << (r.folder / "report.html").string()
              << std::endl;
    if (dds) std::cout << "  dds: " << dds->summary().dump() << std::endl;
  }
  if (!live_stats.empty()) std::cout << live_stats << std::endl;
  if (dds) dds->linger();  // after the output: a reader started on it joins late
  return r.passed() ? kOk : kChecksFailed;
}

/// The demo: every scenario a capability contributes, in order; one table (or JSON) each.
int run_demo(const CommonRunFlags& f) {
  const std::vector<std::string> names = {"demo.yaml", "walkthrough-painting.yaml", "coaching-single.yaml",
                                          "cell-assembly-short.yaml"};
  app::RunOptions o;
  o.runs_root = f.out;
  o.seed = f.seed;
  o.progress = !f.json;
  std::vector<app::Scenario> scenarios;  // all validated before any runs
  for (const auto& n : names) {
    app::Scenario s = app::load_scenario(model::data_dir() / "scenarios" / n);
    app::RunOptions so = o;
    if (s.type == "cartesian_tracking") so.duration = f.duration;  // --duration: the tracking demo
    scenarios.push_back(app::with_options(std::move(s), so));
  }
  nlohmann::json runs = nlohmann::json::object();
  bool passed = true;
  for (const auto& s : scenarios) {
    const app::RunResult r = app::run_scenario(s, o);
    passed = passed && r.passed();
    if (f.json)
      runs[r.scenario] = r.to_json();
    else
      std::cout << app::format_metrics_table(r) << "  report: " << (r.folder / "report.html").string() << "\n\n";
  }
  if (f.json) std::cout << nlohmann::json{{"passed", passed}, {"runs", runs}}.dump() << std::endl;
  return passed ? kOk : kChecksFailed;
}

int identify_tool(const std::string& log, bool json) {
  const auto samples = interaction::read_identification_log(log);
  const interaction::ToolFit fit = [&] {
    try {
      return interaction::identify_tool(samples);
    } catch (const ConfigError& e) {  // e.g. too few samples: a problem of the log, so name it
      throw ConfigError(log, e.key(), e.value(), e.allowed());
    }
  }();
  const auto metrics = app::fit_metrics(fit);
  const bool ok = fit.physical && fit.rank == 16;
  if (json) {
    nlohmann::json m = nlohmann::json::object();
    for (const auto& v : metrics) m[v.key] = v.value;
    std::cout << nlohmann::json{{"log", log}, {"passed", ok}, {"metrics", m}}.dump() << std::endl;
  } else {
    std::cout << fmt::format("tool identified from {} ({} samples)\n", log, fit.samples);
    for (const auto& v : metrics) std::cout << fmt::format("  {:<44} {:>12.5g} {}\n", v.label, v.value, v.unit);
    if (fit.rank < 16)
      std::cout << "  warning: the motion did not excite every parameter (rank < 16); move the wrist through more orientations\n";
    if (!fit.physical) std::cout << "  warning: the fit is not physically consistent; do not use it\n";
  }
  return ok ? kOk : kChecksFailed;
}

int tune_threshold(const std::string& file, double period, double alpha, double skip, const std::string& svg, bool json) {
  const app::PsiLog log = app::read_psi_log(file, period, skip);
  interaction::ThresholdParams p;
  p.alpha = alpha;
  const interaction::ThresholdFit fit = interaction::fit_threshold(log.psi, log.sample_period, p);
  const std::string out_svg = svg.empty() ? std::filesystem::path(file).replace_extension(".threshold.svg").string() : svg;
  app::write_svg(out_svg, app::render_threshold_histogram(fit, log.psi));
  if (json) {
    std::cout << nlohmann::json{{"log", file},
                                {"valid", fit.valid},
                                {"reason", fit.reason},
                                {"histogram", out_svg},
                                {"metrics",
                                 {{"threshold", fit.threshold},
                                  {"mu", fit.mu},
                                  {"sigma", fit.sigma},
                                  {"medcouple", fit.medcouple},
                                  {"q1", fit.q1},
                                  {"q3", fit.q3},
                                  {"lower_fence", fit.lower_fence},
                                  {"upper_fence", fit.upper_fence},
                                  {"samples", fit.samples},
                                  {"outliers", fit.outliers},
                                  {"outlier_fraction", fit.outlier_fraction},
                                  {"longest_outlier_run_s", fit.longest_outlier_run},
                                  {"sample_period_s", log.sample_period},
                                  {"skipped_leading_samples", log.skipped_leading}}}}
                     .dump()
              << std::endl;
  } else {
    if (log.skipped_leading > 0)
      std::cout << fmt::format("skipped the first {} samples (--skip, or psi = 0: robot not guided yet)\n", log.skipped_leading);
    std::cout << fmt::format("threshold (alpha {}): {:.6g}\n", alpha, fit.threshold)
              << fmt::format("  log-normal fit of ln psi: mu {:.6g}, sigma {:.6g} ({} samples, T = {:g} s)\n", fit.mu,
                             fit.sigma, fit.samples, log.sample_period)
              << fmt::format("  adjusted boxplot: medcouple {:.4g}, fences [{:.4g}, {:.4g}], outliers {} ({:.2f} %), "
                             "longest run {:.3f} s\n",
                             fit.medcouple, fit.lower_fence, fit.upper_fence, fit.outliers,
                             100 * fit.outlier_fraction, fit.longest_outlier_run)
              << (fit.valid ? "  the log is valid for tuning\n" : "  NOT VALID for tuning: " + fit.reason + "\n")
              << "  histogram: " << out_svg << "\n";
  }
  return fit.valid ? kOk : kChecksFailed;
}

int list_models(bool json) {
  nlohmann::json j;
  j["robots"] = nlohmann::json::array();
  j["tools"] = nlohmann::json::array();
  for (const auto& name : model::list_robots()) {
    const auto r = model::load_robot(model::find_robot_file(name));
    j["robots"].push_back({{"name", name}, {"dof", r.dof()}, {"description", r.description}});
  }
  for (const auto& name : model::list_tools()) {
    const auto t = model::load_tool(model::find_tool_file(name));
    j["tools"].push_back(
        {{"name", name}, {"mass_kg", t.inertial.mass}, {"description", t.description}});
  }
  if (json) {
    std::cout << j.dump() << std::endl;
    return kOk;
  }
  std::cout << "Robots (models/robots):\n";
  for (const auto& r : j["robots"])
    std::cout << fmt::format("  {:<22} {} DOF  {}\n", r["name"].get<std::string>(),
                             r["dof"].get<int>(), r["description"].get<std::string>());
  std::cout << "Tools (models/tools):\n";
  for (const auto& t : j["tools"])
    std::cout << fmt::format("  {:<22} {:.2f} kg  {}\n", t["name"].get<std::string>(),
                             t["mass_kg"].get<double>(), t["description"].get<std::string>());
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "Tandem: physical human-robot collaboration on position-controlled industrial arms.\n"
      "Runs in the MuJoCo cell by default. Every run writes runs/<name>-<time>/ with the resolved\n"
      "configuration, signals.csv, summary.json, plots and report.html.\n"
      "Exit codes: 0 ok, 1 a run failed its checks, 2 bad input."};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", "tandem 0.1.0");

  CommonRunFlags demo_flags, run_flags;
  auto* demo = cli.add_subcommand(
      "demo",
      "run the demonstrations and print their metrics: the UR5 cell following a Cartesian path while the\n"
      "simulated operator grasps and pushes; walk-through teaching of a painting path at 2 m/s and playback;\n"
      "robot coaching: a manual correction of a taught path, rejoined passively (scenarios/coaching-single.yaml);\n"
      "the assembly cell in one run: teach, correct, 2 production cycles beside a live person, static plan vs\n"
      "layer 1 + 2 live (scenarios/cell-assembly-short.yaml)");
  add_run_flags(demo, demo_flags);

  std::string scenario_file;
  auto* run =
      cli.add_subcommand("run", "run a scenario file (see scenarios/) and print its metrics");
  run->add_option("scenario", scenario_file, "scenario YAML file")->required();
  add_run_flags(run, run_flags);
  run->add_option("--driver", run_flags.driver,
                  "robot behind the cell loop: sim (the MuJoCo cell, deterministic) or rsi (a KUKA\n"
                  "controller over RSI, needs --robot)")
      ->capture_default_str();
  run->add_option("--robot", run_flags.robot, "HOST:PORT of the robot controller (--driver rsi)");
  run->add_flag("--dds", run_flags.dds.enabled,
                "publish the cell's state over DDS while it runs (rt/joint_states, rt/ft_sensor/wrench,\n"
                "rt/tcp_pose, rt/clock; ROS 2 names and types; docs/distribution.md)");
  run->add_option("--dds-domain", run_flags.dds.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  run->add_option("--dds-rate", run_flags.dds.rate, "Hz of cell time at which the state is published")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 100000.0));
  run->add_option("--dds-wait-readers", run_flags.dds.wait_readers,
                  "wait until N readers of rt/joint_states have matched before the run starts (at most 10 s)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  run->add_option("--dds-linger", run_flags.dds.linger,
                  "keep the writers S s after the run (a late reader still gets the transient-local\n"
                  "rt/tandem/events and rt/tandem/schedule of a cell-assembly run)")
      ->check(CLI::Range(0.0, 600.0));
  run->add_option("--dds-config", run_flags.dds.config,
                  "Cyclone DDS XML configuration (default: CYCLONEDDS_URI, else the shipped loopback one)");
  run->add_option("--configs", run_flags.configs,
                  "prediction_loop scenarios: the configurations to run, comma-separated, from\n"
                  "cbf (CBF only), cbf+prediction, prediction (pause policy, no barriers)");
  run->add_option("--people", run_flags.people,
                  "prediction_loop scenarios: the number of people (seeds cell.seed ...)");
  run->add_flag("--live", run_flags.live,
                "stream the run live (Foxglove WebSocket + our page, docs/live-view.md), paced to\n"
                "real time; first line: where it listens, last line: the server's counters (JSON)");
  run->add_option("--port", run_flags.live_options.port, "--live: TCP port (0: any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  run->add_option("--bind", run_flags.live_options.bind,
                  "--live: address to listen on (127.0.0.1: this machine only)")
      ->capture_default_str();
  run->add_option("--live-wait", run_flags.live_options.wait_clients,
                  "--live: wait for this many subscribed clients (at most 60 s) before the run")
      ->check(CLI::Range(0, 1000));
  run->add_option("--live-pace", run_flags.live_options.pace, "--live: x real time")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1000.0));
  run->add_option("--live-tap-times", run_flags.tap_times,
                  "--live: write channel, log time and wall time (ns) of every streamed message to\n"
                  "this CSV (latency measurements, scripts/live-latency.cjs)");

  std::string id_log;
  bool id_json = false;
  auto* identify = cli.add_subcommand(
      "identify-tool",
      "fit a tool's mass, centre of mass, inertia and the sensor offset to a logged excitation\n"
      "(CSV: t, fx, fy, fz, tx, ty, tz, ax, ay, az, alphax, alphay, alphaz, wx, wy, wz, gx, gy, gz in the\n"
      "sensor frame; `tandem run scenarios/tool-excitation.yaml` writes one as identification.csv)");
  identify->add_option("log", id_log, "identification log (CSV)")->required();
  identify->add_flag("--json", id_json, "print one JSON object on stdout");

  std::string psi_log, psi_svg;
  double psi_period = 0.001, psi_alpha = 0.9999, psi_skip = 0.0;
  bool psi_json = false;
  auto* tune = cli.add_subcommand(
      "tune-threshold",
      "fit the oscillation-detection threshold to a log of psi (thesis sec. 3.3.3: adjusted boxplot,\n"
      "validity check, log-normal MLE, threshold at CDF = alpha) and write a histogram with the fit");
  tune->add_option("log", psi_log, "CSV with a 'psi' column (and 't' in s), or one psi value per line")->required();
  tune->add_option("--period", psi_period, "sample period (s) when the log has no 't' column")->capture_default_str();
  tune->add_option("--alpha", psi_alpha, "CDF level of the threshold")->capture_default_str()->check(CLI::Range(0.5, 0.999999999));
  tune->add_option("--skip", psi_skip, "seconds at the start of the log to leave out (grasping, robot at rest)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  tune->add_option("--svg", psi_svg, "histogram file (default: <log>.threshold.svg)");
  tune->add_flag("--json", psi_json, "print one JSON object on stdout");

  app::StudyOptions study_opts;
  bool study_json = false;
  auto* study = cli.add_subcommand("study", "simulated studies that reproduce the thesis's experiments");
  study->require_subcommand(1);
  auto* study_osc = study->add_subcommand(
      "oscillations",
      "the user study of thesis ch. 3 in the cell: a seeded population of operators does the laser-tracking\n"
      "and brushing tasks in control modes 1-3 (tuned adaptation, mis-tuned adaptation, fixed high\n"
      "parameters); prints metrics per mode with two-way ANOVA p-values (mode x operator), writes\n"
      "boxplots, and compares the passive method with the two baselines on one operator");
  study_osc->add_option("--operators", study_opts.operators, "number of simulated operators")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000));
  study_osc->add_option("--seed", study_opts.seed, "seed of the population")->capture_default_str();
  study_osc->add_option("--out", study_opts.runs_root, "folder under which the run folder is created")
      ->capture_default_str();
  study_osc->add_flag("--json", study_json, "print one JSON object on stdout");

  bool models_json = false;
  auto* models = cli.add_subcommand("models", "list the shipped robots and tools");
  models->add_flag("--json", models_json, "print one JSON object on stdout");

  app::add_prediction_commands(cli);
  app::add_rt_check_command(cli);
  app::add_serve_command(cli);
  app::add_rsi_commands(cli);
  app::add_dds_commands(cli);
  app::add_dds_perf_command(cli);
  app::add_node_commands(cli);

  app::ScheduleOptions sched_opts;
  auto* schedule = cli.add_subcommand(
      "schedule",
      "split a task model (scenarios/tasks/*.yaml) between people and robots: optimal assignment and\n"
      "timed sequence (layer 1 MILP, CBC), printed per worker, Gantt chart in the run folder;\n"
      "--simulate N compares static plan, two-layer scheduling and a greedy scheduler over N cycles");
  schedule->add_option("tasks", sched_opts.tasks, "task model YAML file")->required();
  schedule->add_flag("--json", sched_opts.json, "print one JSON object on stdout");
  schedule->add_option("--out", sched_opts.runs_root, "folder under which the run folder is created")
      ->capture_default_str();
  schedule->add_option("--simulate", sched_opts.simulate_cycles, "simulated cycles per method (0: none)")
      ->check(CLI::Range(0, 100000));
  schedule->add_option("--seed", sched_opts.seed, "seed of the first simulated cycle")->capture_default_str();

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);
    return kBadInput;
  }

  try {
    if (*demo) return run_demo(demo_flags);
    if (*identify) return identify_tool(id_log, id_json);
    if (*tune) return tune_threshold(psi_log, psi_period, psi_alpha, psi_skip, psi_svg, psi_json);
    if (*run) return run_one(scenario_file, run_flags);
    if (*models) return list_models(models_json);
    if (*study_osc) {
      study_opts.progress = !study_json;  // the bar itself stays off when stderr is not a terminal
      const app::StudyResult r = app::run_oscillation_study(study_opts);
      if (study_json)
        std::cout << r.summary.dump() << std::endl;
      else
        std::cout << r.table << "\nrun folder: " << r.folder.string() << "\nreport: " << (r.folder / "report.html").string() << "\n";
      return kOk;
    }
    if (*schedule) return app::run_schedule_command(sched_opts);
    if (const auto rc = app::run_prediction_command()) return *rc;
    if (const auto rc = app::run_rt_check_command()) return *rc;
    if (const auto rc = app::run_serve_command()) return *rc;
    if (const auto rc = app::run_rsi_command()) return *rc;
    if (const auto rc = app::run_dds_command()) return *rc;
    if (const auto rc = app::run_dds_perf_command()) return *rc;
    if (const auto rc = app::run_node_command()) return *rc;
  } catch (const ConfigError& e) {
    // Every bad-input path of every command ends here: the loaders and option checks throw
    // ConfigError (file, line, key, value, what is allowed), never anything else.
    std::cerr << "error: " << e.what() << std::endl;
    return kBadInput;
  } catch (const std::exception& e) {
    // Not the input: the run could not complete (a write failed, an internal fault).
    std::cerr << "error: the run could not complete: " << e.what() << std::endl;
    return kChecksFailed;
  }
  return kOk;
}
