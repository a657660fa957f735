#include "tandem/app/scheduling_runner.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>

#include <fmt/format.h>

#include "tandem/app/progress_bar.hpp"
#include "tandem/app/report_html.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/run_log.hpp"
#include "tandem/app/schedule_command.hpp"
#include "tandem/app/schedule_log.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/scheduling/dispatcher.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"

namespace tandem::app {

using namespace scheduling;

namespace {

/// run.mcap of a scheduling run: /schedule with the layer-1 plan at t = 0, then the two-layer
/// simulated cycle 1 as it unfolds with OE-DTW's end estimates, and /events for each task's
/// start and end (schedule_log.hpp).
void write_schedule_log(const std::filesystem::path& file, const Scenario& s, const TaskModel& m,
                        const Schedule& plan, const CycleMetrics* cycle) {
  RunLog log;
  log.set_metadata("scenario", s.name);
  log.set_metadata("seed", std::to_string(s.cell.seed));
  log.set_metadata("method", "two_layer");
  log.add_channel(log_channel(Topic::schedule));
  log.add_channel(log_channel(Topic::events));
  log.add(Topic::schedule, 0.0, {{"t", 0.0}, {"tasks", schedule_tasks(m, plan_bars(plan))}});
  if (cycle != nullptr) add_cycle_schedule(log, m, cycle->executed, cycle->end_estimates, 0.0, /*after_plan=*/true);
  log.write_mcap(file);
}

}  // namespace

RunResult run_scheduling(const Scenario& s, const RunOptions& o) {
  const SchedulingScenario& sc = s.scheduling;
  const TaskModel& m = *s.task_model;
  const auto t0 = std::chrono::steady_clock::now();
  const Schedule plan = solve_schedule(m);
  const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!plan.feasible())  // see run_schedule_command: an input problem
    throw ConfigError(s.source_file.string(), "scheduling.tasks", sc.tasks,
                      "a task model the layer-1 MILP solves within its limits (no schedule found)");

  MilpParams replan;
  replan.max_nodes = sc.replan_max_nodes;  // bounded work per re-plan; the best found is used
  MilpPlannerService layer1(replan);
  LineSimulation sim(m, plan, layer1, sc.line);
  ProgressBar bar(s.name, o.progress);
  const auto summaries = compare_methods(sim, sc.cycles, static_cast<std::uint64_t>(s.cell.seed),
                                         [&](int done, int total) { bar.update(double(done) / total); });
  bar.finish();
  RunResult r;
  r.scenario = s.name;
  r.folder = make_run_folder(o.runs_root, s.name);
  std::ofstream csv(r.folder / "cycles.csv");
  csv << "method,cycle,seed,completed,cycle_time_s,robot_idle_s,human_idle_s,replans,dispatches,robot_failures,out_of_plan\n";
  std::vector<double> cycle_index;
  for (int c = 0; c < sc.cycles; ++c) cycle_index.push_back(c + 1);
  std::vector<Series> idle;
  r.metrics = {{"plan_cycle_time_s", "layer-1 plan: cycle time", plan.makespan, "s"},
               {"plan_proven_optimal", "layer-1 plan proven optimal (1/0)", plan.proven_optimal ? 1.0 : 0.0, ""},
               {"plan_solve_time_s", "layer-1 solve time", solve_s, "s"}};
  for (const MethodSummary& ms : summaries) {
    const std::string name = to_string(ms.method);
    Series line{name, cycle_index, {}};
    for (std::size_t c = 0; c < ms.cycles.size(); ++c) {
      const CycleMetrics& cm = ms.cycles[c];
      line.y.push_back(cm.robot_idle);
      csv << fmt::format("{},{},{},{},{:.3f},{:.3f},{:.3f},{},{},{},{}\n", name, c + 1, s.cell.seed + static_cast<int>(c),
                         cm.completed ? 1 : 0, cm.cycle_time, cm.robot_idle, cm.human_idle, cm.replans, cm.dispatches,
                         cm.robot_failures, cm.out_of_plan);
    }
    idle.push_back(std::move(line));
    r.metrics.push_back({name + "_cycle_time_s", name + ": cycle time, mean", ms.cycle_time, "s"});
    r.metrics.push_back({name + "_robot_idle_s", name + ": robot idle per cycle, mean", ms.robot_idle, "s"});
    r.metrics.push_back({name + "_human_idle_s", name + ": human idle per cycle, mean", ms.human_idle, "s"});
    r.metrics.push_back({name + "_replans", name + ": re-plans per cycle", ms.replans, ""});
    r.metrics.push_back({name + "_dispatches", name + ": layer-2 dispatches per cycle", ms.dispatches, ""});
    if (ms.incomplete > 0) r.failed_checks.push_back(fmt::format("{}: {} cycles did not complete", name, ms.incomplete));
  }
  const MethodSummary& fixed = summaries[0];
  const MethodSummary& two = summaries[1];
  r.metrics.push_back({"two_layer_robot_idle_change_percent", "two-layer robot idle vs static plan",
                       fixed.robot_idle > 0 ? 100.0 * (two.robot_idle - fixed.robot_idle) / fixed.robot_idle : 0.0, "%"});
  r.metrics.push_back({"oe_dtw_end_error_s", "predicted end of human tasks (OE-DTW), mean error", two.oe_dtw_end_error, "s"});
  r.metrics.push_back({"nominal_end_error_s", "predicted end from nominal durations, mean error", two.nominal_end_error, "s"});
  if (!plan.proven_optimal) r.failed_checks.push_back("the layer-1 plan is not proven optimal");

  YAML::Emitter cfg;
  cfg << s.resolved();
  write_text_file(r.folder / "config.yaml", std::string("# resolved configuration of this run\n") + cfg.c_str() + "\n");
  write_text_file(r.folder / "summary.json", r.to_json().dump(2) + "\n");
  write_text_file(r.folder / "gantt.svg",
                  render_gantt_svg(m, plan_bars(plan), fmt::format("{}: layer-1 plan, cycle time {:.1f} s", m.name, plan.makespan)));
  write_text_file(r.folder / "gantt-two-layer-cycle1.svg",
                  render_gantt_svg(m, two.cycles.empty() ? std::vector<ExecutedTask>{} : two.cycles.front().executed,
                                   fmt::format("{}: two-layer, simulated cycle 1", m.name)));
  write_svg(r.folder / "idle.svg",
            render_svg_plot({"Robot idle time per simulated cycle", "cycle", "robot idle [s]", idle, {}}));
  write_schedule_log(r.folder / "run.mcap", s, m, plan, two.cycles.empty() ? nullptr : &two.cycles.front());
  std::vector<Metric> table;
  for (const auto& mv : r.metrics) table.push_back({mv.label, mv.value, mv.unit});
  std::string text = s.description + "\n\nTask model: " + sc.tasks;
  text += r.passed() ? "\n\nAll checks passed." : "\n\nFailed checks:";
  for (const auto& f : r.failed_checks) text += "\n- " + f;
  write_report_html(r.folder / "report.html",
                    render_report_html("Tandem run: " + s.name, table,
                                       {{"Run", text + "\n\nFiles: cycles.csv, config.yaml, summary.json, run.mcap (/schedule and /events of the plan and of simulated cycle 1).", {}},
                                        {"Plan", "Layer 1 (MILP, CBC): the timed plan per worker.", {"gantt.svg"}},
                                        {"Simulated cycles", "Cycle 1 with layer 2, and robot idle per cycle for the three methods.",
                                         {"gantt-two-layer-cycle1.svg", "idle.svg"}}}));
  return r;
}

}  // namespace tandem::app
