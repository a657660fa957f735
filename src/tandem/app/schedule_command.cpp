#include "tandem/app/schedule_command.hpp"

#include <chrono>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/markup_escape.hpp"
#include "tandem/app/run_folder.hpp"

namespace tandem::app {

namespace {
using namespace tandem::scheduling;
std::size_t u(int i) { return static_cast<std::size_t>(i); }

}  // namespace

std::vector<ExecutedTask> plan_bars(const Schedule& s) {
  std::vector<ExecutedTask> bars;
  for (const auto& list : s.by_worker)
    for (const auto& e : list) bars.push_back({e.task, e.worker, e.start, e.end});
  return bars;
}

std::string render_gantt_svg(const TaskModel& m, const std::vector<ExecutedTask>& bars,
                             const std::string& title) {
  const double left = 110, right = 20, top = 40, row = 34, width = 1000;
  double t_end = 1e-9;
  for (const auto& b : bars) t_end = std::max(t_end, b.end);
  const double height = top + row * m.worker_count() + 40;
  const double sx = (width - left - right) / t_end;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"{}\" y=\"20\" font-size=\"14\">",
      width, height, left);
  append_escaped(s, title);
  s += "</text>\n";
  const char* colours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00"};
  for (int w = 0; w < m.worker_count(); ++w) {
    s += fmt::format("<text x=\"5\" y=\"{}\">", top + row * w + row * 0.6);
    append_escaped(s, m.workers[u(w)].name);
    s += "</text>\n";
  }
  for (const auto& b : bars) {
    const double x = left + b.start * sx, y = top + row * b.worker + 3;
    const char* fill = b.failed ? "#999999" : colours[u(b.worker % 6)];
    s += fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\" "
        "stroke=\"{}\" stroke-width=\"{}\"><title>",
        x, y, std::max(0.5, (b.end - b.start) * sx), row - 6, fill,
        b.out_of_order || b.out_of_plan ? "black" : "white",
        b.out_of_order || b.out_of_plan ? 2 : 1);
    append_escaped(s,
                   fmt::format("{} {:.1f}-{:.1f} s{}{}{}", m.tasks[u(b.task)].name, b.start, b.end,
                               b.failed ? " (failed)" : "", b.out_of_order ? " (layer 2)" : "",
                               b.out_of_plan ? " (out of plan)" : ""));
    s += "</title></rect>\n";
  }
  // Time axis with ~10 ticks.
  const double step = std::pow(10.0, std::floor(std::log10(t_end / 5)));
  const double y_axis = top + row * m.worker_count() + 5;
  for (double tk = 0; tk <= t_end + 1e-9; tk += (t_end / step > 20 ? 5 : 1) * step)
    s += fmt::format(
        "<line x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#ccc\"/>"
        "<text x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4:g}</text>\n",
        left + tk * sx, top, y_axis, y_axis + 14, tk);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time [s]</text>\n</svg>\n",
                   left + (width - left - right) / 2, y_axis + 30);
  return s;
}

int run_schedule_command(const ScheduleOptions& o) {
  const TaskModel m = load_task_model(o.tasks);  // throws before anything is solved or written
  const auto t0 = std::chrono::steady_clock::now();
  MilpStats stats;
  const Schedule plan = solve_schedule(m, {}, {}, &stats);
  const double solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The loader has checked that every task can be done and the precedences have no cycle, so a
  // plan exists; none found means the solver's limits were hit on this model: an input problem.
  if (!plan.feasible())
    throw ConfigError(o.tasks.string(), "tasks",
                      fmt::format("{} tasks, {} workers", m.task_count(), m.worker_count()),
                      "a task model the layer-1 MILP solves within its limits (no schedule found)");

  const auto folder = make_run_folder(o.runs_root, "schedule-" + m.name);
  write_text_file(folder / "gantt.svg",
                  render_gantt_svg(
                      m, plan_bars(plan),
                      fmt::format("{}: layer-1 plan, cycle time {:.1f} s", m.name, plan.makespan)));
  nlohmann::json j;
  j["tasks_file"] = o.tasks.string();
  j["model"] = m.name;
  j["folder"] = folder.string();
  j["proven_optimal"] = plan.proven_optimal;
  j["metrics"] = {{"cycle_time_s", plan.makespan}, {"cost", plan.cost},
                  {"objective", plan.objective},   {"best_bound", plan.best_bound},
                  {"nodes", plan.nodes},           {"solve_time_s", solve_s},
                  {"binaries", stats.binaries},    {"rows", stats.rows}};
  j["plan"] = nlohmann::json::object();
  for (int w = 0; w < m.worker_count(); ++w) {
    auto& list = j["plan"][m.workers[u(w)].name] = nlohmann::json::array();
    for (const auto& e : plan.by_worker[u(w)])
      list.push_back({{"task", m.tasks[u(e.task)].name}, {"start", e.start}, {"end", e.end}});
  }

  std::string table;
  if (o.simulate_cycles > 0) {
    MilpParams rp;
    rp.max_nodes = 200;  // re-plans: bounded work, best found is used
    MilpPlannerService layer1(rp);
    LineSimulation sim(m, plan, layer1);
    nlohmann::json sj = nlohmann::json::object();
    table = fmt::format(
        "simulated {} cycles per method (seeds {}..{}):\n  {:<10} {:>10} {:>12} {:>12} {:>8} "
        "{:>10}\n",
        o.simulate_cycles, o.seed, o.seed + o.simulate_cycles - 1, "method", "cycle [s]",
        "robot idle", "human idle", "replans", "dispatches");
    const auto summaries = compare_methods(sim, o.simulate_cycles, static_cast<std::uint64_t>(o.seed));
    const double static_idle = summaries.front().robot_idle;
    for (const MethodSummary& s : summaries) {
      const Method me = s.method;
      if (me == Method::two_layer && !s.cycles.empty())
        write_text_file(folder / "gantt-two-layer-cycle1.svg",
                        render_gantt_svg(m, s.cycles.front().executed,
                                         fmt::format("{}: two-layer, simulated cycle 1, {:.1f} s", m.name,
                                                     s.cycles.front().cycle_time)));
      table += fmt::format("  {:<10} {:>10.1f} {:>12.1f} {:>12.1f} {:>8.2f} {:>10.2f}\n",
                           to_string(me), s.cycle_time, s.robot_idle, s.human_idle, s.replans, s.dispatches);
      sj[to_string(me)] = {{"cycle_time_s", s.cycle_time},
                           {"robot_idle_s", s.robot_idle},
                           {"human_idle_s", s.human_idle},
                           {"replans", s.replans},
                           {"dispatches", s.dispatches}};
      if (me == Method::two_layer) {
        sj["robot_idle_change_vs_static_percent"] =
            static_idle > 0 ? 100.0 * (s.robot_idle - static_idle) / static_idle : 0.0;
        sj["oe_dtw_end_error_s"] = s.oe_dtw_end_error;
        sj["nominal_end_error_s"] = s.nominal_end_error;
        table += fmt::format(
            "  (predicted end of human tasks at 20-80 %: OE-DTW mean error {:.2f} s, nominal "
            "durations {:.2f} s)\n",
            s.oe_dtw_end_error, s.nominal_end_error);
      }
    }
    table += fmt::format("  two-layer robot idle vs static: {:+.1f} %\n",
                         sj["robot_idle_change_vs_static_percent"].get<double>());
    j["simulation"] = sj;
  }
  write_text_file(folder / "plan.json", j.dump(2) + "\n");

  if (o.json) {
    std::cout << j.dump() << std::endl;
  } else {
    std::cout << fmt::format(
        "{}: cycle time {:.1f} s, cost {:.1f}, objective {:.1f} ({}, {} nodes, {:.2f} s)\n", m.name,
        plan.makespan, plan.cost, plan.objective,
        plan.proven_optimal ? "proven optimal" : "NOT proven optimal", plan.nodes, solve_s);
    for (int w = 0; w < m.worker_count(); ++w) {
      std::cout << fmt::format("  {} ({}):\n", m.workers[u(w)].name,
                               to_string(m.workers[u(w)].kind));
      for (const auto& e : plan.by_worker[u(w)])
        std::cout << fmt::format("    {:7.1f} - {:7.1f}  {}\n", e.start, e.end,
                                 m.tasks[u(e.task)].name);
    }
    std::cout << table << "  gantt: " << (folder / "gantt.svg").string() << std::endl;
  }
  return plan.proven_optimal ? 0 : 1;
}

}  // namespace tandem::app
