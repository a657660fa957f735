#include "tandem/app/node_commands.hpp"

#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/app/control_node.hpp"
#include "tandem/app/monitor_node.hpp"
#include "tandem/app/scheduler_node.hpp"
#include "tandem/app/tracking_node.hpp"

namespace tandem::app {

namespace {

struct NodeCli {
  CLI::App* node = nullptr;
  CLI::App* tracking = nullptr;
  CLI::App* control = nullptr;
  CLI::App* monitor = nullptr;
  CLI::App* scheduler = nullptr;
  MonitorOptions monitor_options;
  std::string scenario;
  std::optional<int> seed;
  std::optional<double> duration;
  std::string out = "runs";
  bool json = false;
  NodeOptions options;
};
NodeCli& node_cli() {
  static NodeCli c;
  return c;
}

void add_node_flags(CLI::App* cmd, NodeCli& c) {
  cmd->add_option("scenario", c.scenario,
                  "a safety scenario file (tracking, control), or a cell_assembly one (control,\n"
                  "scheduler; see scenarios/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", c.seed, "override the scenario's seed (its first person)");
  cmd->add_flag("--lockstep", c.options.lockstep,
                "simulated time: the control node waits for every period's tracking output "
                "(the in-process run's results); else the wall clock");
  cmd->add_option("--domain", c.options.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--dds-config", c.options.config,
                  "Cyclone DDS XML configuration (default: CYCLONEDDS_URI, else the shipped\n"
                  "interfaces/cyclonedds/loopback.xml)");
  cmd->add_option("--lease", c.options.lease, "liveliness lease of the node's writers, s")
      ->capture_default_str();
  cmd->add_option("--wait", c.options.wait, "how long to wait for the other node at the start, s")
      ->capture_default_str();
  cmd->add_option("--answer-timeout", c.options.answer_timeout,
                  "lock-step: how long one period's answer (control) or the next tick "
                  "(tracking) may take, s")
      ->capture_default_str();
}

Scenario load_for_node(const NodeCli& c, RunOptions& o) {
  o.seed = c.seed;
  o.duration = c.duration;
  return with_options(load_scenario(c.scenario), o);
}

int run_control(const NodeCli& c) {
  RunOptions o;
  o.runs_root = c.out;
  o.progress = false;  // the wall clock's pace or the tracking node's, not a bar's
  const Scenario s = load_for_node(c, o);
  const ControlNodeResult r = run_control_node(s, o, c.options);
  if (c.json) {
    nlohmann::json j = r.run.to_json();
    j["node"] = r.node;
    std::cout << j.dump() << std::endl;
  } else {
    std::cout << format_metrics_table(r.run)
              << "  report: " << (r.run.folder / "report.html").string() << "\n  node: "
              << r.node.dump() << std::endl;
  }
  return r.run.passed() ? 0 : 1;
}

int run_scheduler(const NodeCli& c) {
  RunOptions o;
  const Scenario s = load_for_node(c, o);
  return run_scheduler_node(s, c.options, std::cerr);
}

int run_tracking(const NodeCli& c) {
  RunOptions o;
  const Scenario s = load_for_node(c, o);
  return run_tracking_node(s, c.options, std::cerr);
}

}  // namespace

void add_node_commands(CLI::App& cli) {
  NodeCli& c = node_cli();
  c.node = cli.add_subcommand(
      "node", "run one node of the safety cell as a process on DDS (docs/distribution.md)");
  c.node->require_subcommand(1);
  c.tracking = c.node->add_subcommand(
      "tracking",
      "the person, cameras, fusion and body capsules; publishes rt/tandem/skeleton_fused and\n"
      "rt/tandem/body_capsules on the control node's clock");
  c.control = c.node->add_subcommand(
      "control",
      "the robot, the path and the safety layer with the tracking node's capsules; writes the\n"
      "run folder");
  c.scheduler = c.node->add_subcommand(
      "scheduler",
      "the assembly cell's layers 1 and 2 (dispatch, OE-DTW, re-plans): answers the control\n"
      "node's rt/tandem/cell_report, publishes rt/tandem/schedule");
  add_node_flags(c.tracking, c);
  add_node_flags(c.control, c);
  add_node_flags(c.scheduler, c);
  c.control->add_option("--out", c.out, "folder under which the run folder is created")
      ->capture_default_str();
  c.control->add_option("--duration", c.duration, "override the scenario's duration, s");
  c.control->add_option("--state-rate", c.options.state_rate,
                        "real-time mode: Hz of cell time of rt/clock and the state topics")
      ->capture_default_str();
  c.control->add_flag("--json", c.json, "print one JSON object with the metrics on stdout");
  c.control->add_option("--pace", c.options.pace,
                        "real-time mode, cell_assembly: the production's pace, x real time")
      ->capture_default_str();
  c.monitor = c.node->add_subcommand(
      "monitor",
      "watch a running cell: one status line per second (cell time, stream rates, the person,\n"
      "the writers alive)");
  c.monitor->add_option("--seconds", c.monitor_options.seconds, "how long to watch, s")
      ->capture_default_str();
  c.monitor->add_flag("--json", c.monitor_options.json, "one JSON object per line");
  c.monitor->add_option("--domain", c.options.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  c.monitor->add_option("--dds-config", c.options.config, "Cyclone DDS XML configuration");
}

std::optional<int> run_node_command() {
  NodeCli& c = node_cli();
  if (c.node == nullptr || !*c.node) return std::nullopt;
  if (*c.tracking) return run_tracking(c);
  if (*c.scheduler) return run_scheduler(c);
  if (*c.monitor) return run_monitor_node(c.options, c.monitor_options, std::cout);
  return run_control(c);
}

}  // namespace tandem::app
