#include "tandem/app/scheduling_runner.hpp"

#include <chrono>
#include <fstream>

#include <fmt/format.h>

#include "tandem/app/progress_bar.hpp"
#include "tandem/app/report_html.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/schedule_command.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/scheduling/dispatcher.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"

namespace tandem::app {

using namespace scheduling;

RunResult run_scheduling(const Scenario& s, const RunOptions& o) {
  const SchedulingScenario& sc = s.scheduling;
  const TaskModel& m = *s.task_model;
  const auto t0 = std::chrono::steady_clock::now();
  const Schedule plan = solve_schedule(m);
  const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!plan.feasible()) throw std::runtime_error("no schedule found for " + sc.tasks);

  MilpParams replan;
  replan.max_nodes = sc.replan_max_nodes;  // bounded work per re-plan; the best found is used
  MilpPlannerService layer1(replan);
  LineSimulation sim(m, plan, layer1, sc.line);
  ProgressBar bar(s.name, o.progress);
  struct Totals {
    double cycle = 0, robot_idle = 0, human_idle = 0, replans = 0, dispatches = 0;
    int incomplete = 0;
  };
  const Method methods[] = {Method::static_plan, Method::two_layer, Method::greedy};
  Totals tot[3];
  std::vector<double> idle[3], cycle_index;
  double dtw_err = 0, nominal_err = 0;
  long samples = 0;
  RunResult r;
  r.scenario = s.name;
  r.folder = make_run_folder(o.runs_root, s.name);
  std::ofstream csv(r.folder / "cycles.csv");
  csv << "method,cycle,seed,completed,cycle_time_s,robot_idle_s,human_idle_s,replans,dispatches,robot_failures,out_of_plan\n";
  std::vector<ExecutedTask> first_two_layer;
  for (int c = 0; c < sc.cycles; ++c) {
    cycle_index.push_back(c + 1);
    for (int k = 0; k < 3; ++k) {
      const auto seed = static_cast<std::uint64_t>(s.cell.seed + c);
      const CycleMetrics cm = sim.run_cycle(methods[k], seed);
      tot[k].cycle += cm.cycle_time;
      tot[k].robot_idle += cm.robot_idle;
      tot[k].human_idle += cm.human_idle;
      tot[k].replans += cm.replans;
      tot[k].dispatches += cm.dispatches;
      tot[k].incomplete += !cm.completed;
      idle[k].push_back(cm.robot_idle);
      if (methods[k] == Method::two_layer) {
        dtw_err += cm.prediction_abs_error_sum;
        nominal_err += cm.nominal_abs_error_sum;
        samples += cm.prediction_samples;
        if (c == 0) first_two_layer = cm.executed;
      }
      csv << fmt::format("{},{},{},{},{:.3f},{:.3f},{:.3f},{},{},{},{}\n", to_string(methods[k]), c + 1, seed,
                         cm.completed ? 1 : 0, cm.cycle_time, cm.robot_idle, cm.human_idle, cm.replans, cm.dispatches,
                         cm.robot_failures, cm.out_of_plan);
    }
    bar.update(double(c + 1) / sc.cycles);
  }
  bar.finish();
  const double n = sc.cycles;
  r.metrics = {{"plan_cycle_time_s", "layer-1 plan: cycle time", plan.makespan, "s"},
               {"plan_proven_optimal", "layer-1 plan proven optimal (1/0)", plan.proven_optimal ? 1.0 : 0.0, ""},
               {"plan_solve_time_s", "layer-1 solve time", solve_s, "s"}};
  for (int k = 0; k < 3; ++k) {
    const std::string name = to_string(methods[k]);
    r.metrics.push_back({name + "_cycle_time_s", name + ": cycle time, mean", tot[k].cycle / n, "s"});
    r.metrics.push_back({name + "_robot_idle_s", name + ": robot idle per cycle, mean", tot[k].robot_idle / n, "s"});
    r.metrics.push_back({name + "_human_idle_s", name + ": human idle per cycle, mean", tot[k].human_idle / n, "s"});
    r.metrics.push_back({name + "_replans", name + ": re-plans per cycle", tot[k].replans / n, ""});
    r.metrics.push_back({name + "_dispatches", name + ": layer-2 dispatches per cycle", tot[k].dispatches / n, ""});
    if (tot[k].incomplete > 0) r.failed_checks.push_back(fmt::format("{}: {} cycles did not complete", name, tot[k].incomplete));
  }
  const double static_idle = tot[0].robot_idle / n;
  r.metrics.push_back({"two_layer_robot_idle_change_percent", "two-layer robot idle vs static plan",
                       static_idle > 0 ? 100.0 * (tot[1].robot_idle / n - static_idle) / static_idle : 0.0, "%"});
  r.metrics.push_back({"oe_dtw_end_error_s", "predicted end of human tasks (OE-DTW), mean error",
                       samples ? dtw_err / static_cast<double>(samples) : 0.0, "s"});
  r.metrics.push_back({"nominal_end_error_s", "predicted end from nominal durations, mean error",
                       samples ? nominal_err / static_cast<double>(samples) : 0.0, "s"});
  if (!plan.proven_optimal) r.failed_checks.push_back("the layer-1 plan is not proven optimal");

  YAML::Emitter cfg;
  cfg << s.resolved();
  write_text_file(r.folder / "config.yaml", std::string("# resolved configuration of this run\n") + cfg.c_str() + "\n");
  write_text_file(r.folder / "summary.json", r.to_json().dump(2) + "\n");
  std::vector<ExecutedTask> plan_bars;
  for (int w = 0; w < m.worker_count(); ++w)
    for (const auto& e : plan.by_worker[static_cast<std::size_t>(w)]) plan_bars.push_back({e.task, w, e.start, e.end});
  write_text_file(r.folder / "gantt.svg",
                  render_gantt_svg(m, plan_bars, fmt::format("{}: layer-1 plan, cycle time {:.1f} s", m.name, plan.makespan)));
  write_text_file(r.folder / "gantt-two-layer-cycle1.svg",
                  render_gantt_svg(m, first_two_layer, fmt::format("{}: two-layer, simulated cycle 1", m.name)));
  write_svg(r.folder / "idle.svg",
            render_svg_plot({"Robot idle time per simulated cycle", "cycle", "robot idle [s]",
                             {{"static plan", cycle_index, idle[0]}, {"layer 1 + layer 2", cycle_index, idle[1]},
                              {"greedy", cycle_index, idle[2]}},
                             {}}));
  std::vector<Metric> table;
  for (const auto& mv : r.metrics) table.push_back({mv.label, mv.value, mv.unit});
  std::string text = s.description + "\n\nTask model: " + sc.tasks;
  text += r.passed() ? "\n\nAll checks passed." : "\n\nFailed checks:";
  for (const auto& f : r.failed_checks) text += "\n- " + f;
  write_report_html(r.folder / "report.html",
                    render_report_html("Tandem run: " + s.name, table,
                                       {{"Run", text + "\n\nFiles: cycles.csv, config.yaml, summary.json.", {}},
                                        {"Plan", "Layer 1 (MILP, CBC): the timed plan per worker.", {"gantt.svg"}},
                                        {"Simulated cycles", "Cycle 1 with layer 2, and robot idle per cycle for the three methods.",
                                         {"gantt-two-layer-cycle1.svg", "idle.svg"}}}));
  return r;
}

}  // namespace tandem::app
