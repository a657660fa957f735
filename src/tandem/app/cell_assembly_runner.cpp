#include "tandem/app/cell_assembly_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>

#include <fmt/format.h>

#include "tandem/app/cell_assembly_log.hpp"
#include "tandem/app/cell_production_stage.hpp"
#include "tandem/app/cell_scheduler.hpp"
#include "tandem/app/coaching_runner.hpp"
#include "tandem/app/live_person_stage.hpp"
#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/prediction_stage.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/safety_cell.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/app/schedule_command.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/app/walkthrough_runner.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

namespace {

using scheduling::Method;
using scheduling::WorkerKind;

/// The truth each period: the true robot's capsules against the true person's (usable parts),
/// the smallest per production cycle, and a 50 Hz trace for the plots.
class CellTruth : public runtime::Stage {
 public:
  CellTruth(const model::Kinematics& kin, const std::vector<safety::RobotCapsuleSpec>& tool,
            const runtime::SimProbe& probe, const LivePersonStage& person,
            const CellProductionStage& production, const PickPlaceSource& source,
            const PredictionStage& prediction, int cycles, double period, double time_limit)
      : probe_(probe),
        person_(person),
        production_(production),
        source_(source),
        prediction_(prediction),
        body_(kin, tool),
        every_(std::max(1L, std::lround(1.0 / (period * 50.0)))),
        min_(static_cast<std::size_t>(cycles) + 1, kInf),
        trace_(std::make_unique<runtime::Recorder>(std::vector<std::string>{"t", "clearance_m", "path_rate", "reaction_rate", "robot_task", "person_task",
                "cycle", "hand_moving"},
               static_cast<std::size_t>(time_limit / period) / static_cast<std::size_t>(every_) + 4)) {}
  const char* name() const noexcept override { return "cell_truth"; }
  void update(runtime::Cycle& c) noexcept override {
    body_.update(probe_.true_q(), JointVec::Zero(body_.dof()));
    const model::HumanBody& hb = person_.body();
    double d = kInf;
    for (int k = 0; k < body_.size(); ++k)
      for (const auto& part : hb.parts)
        if (part.usable)
          d = std::min(d, model::capsule_distance(body_.capsule(k).capsule, part.capsule).distance);
    const auto i = static_cast<std::size_t>(std::min(production_.cycle_index(), static_cast<int>(min_.size()) - 1));
    min_[i] = std::min(min_[i], d);
    if (ticks_++ % every_ != 0) return;
    const double row[] = {c.time,
                          d,
                          source_.rate(),
                          *prediction_.rate(),
                          static_cast<double>(production_.robot_task()),
                          static_cast<double>(production_.person_task()),
                          static_cast<double>(production_.cycle_index()),
                          person_.person().moving() ? 1.0 : 0.0};
    trace_->add_row(row, std::size(row));
  }
  double min_clearance(int cycle) const { return min_[static_cast<std::size_t>(cycle)]; }
  std::unique_ptr<runtime::Recorder> take_trace() {
    trace_->commit();
    return std::move(trace_);
  }

 private:
  const runtime::SimProbe& probe_;
  const LivePersonStage& person_;
  const CellProductionStage& production_;
  const PickPlaceSource& source_;
  const PredictionStage& prediction_;
  safety::RobotBody body_;
  long every_, ticks_ = 0;
  std::vector<double> min_;
  std::unique_ptr<runtime::Recorder> trace_;
};

/// One method's production run.
struct Production {
  std::string method;
  std::vector<CellCycle> cycles;
  std::vector<CellReplan> replans;
  std::vector<double> min_clearance;  ///< per cycle, m
  double oe_error = NAN, nominal_error = NAN;  ///< s, mean |predicted end − actual end|
  long samples = 0, dropouts = 0, infeasible = 0, stops = 0, pauses = 0;
  int out_of_order = 0, out_of_plan = 0;
  bool person_gone = false;
  double sim_time = 0.0, wall = 0.0;
  std::unique_ptr<runtime::Recorder> trace;
};

/// A reference execution of each of the person's tasks, by a reference person (seed
/// `reference_seed`) with the robot at rest at the path's start: its hand every sample_period
/// (OE-DTW's reference) and its duration (the task's nominal duration for the person).
struct Reference {
  std::vector<std::vector<Vec3>> hand;
  std::vector<std::vector<double>> times;
  std::vector<double> duration;  ///< s, NaN: not the person's
};

Reference reference_executions(const scheduling::TaskModel& m, int human, const CellAssemblyScenario& ca,
                               const Vec3& tool, int reference_seed) {
  Reference ref;
  const auto n = static_cast<std::size_t>(m.task_count());
  ref.hand.resize(n), ref.times.resize(n), ref.duration.assign(n, NAN);
  const double dt = 0.001;
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.can_do(static_cast<int>(i), human)) continue;
    sim::LivePersonParams lp = ca.person;
    lp.seed = reference_seed;
    sim::LivePerson p(lp);
    double t = 0.0;
    const std::vector<Vec3> robot;
    while (!p.idle() && t < 60.0) p.step(t += dt, tool, robot);
    p.append_script(ca.scripts[i], "cell_assembly.scripts");
    const double t0 = t;
    double next = t0;
    do {
      p.step(t += dt, tool, robot);
      if (t >= next - 1e-9) {
        ref.hand[i].push_back(p.hand(t));
        ref.times[i].push_back(t - t0);
        next += ca.sample_period;
      }
    } while (!p.idle() && t < t0 + 600.0);
    ref.duration[i] = t - t0;
  }
  return ref;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(x));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (x - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Method method_of(const std::string& name) {
  return name == "two_layer" ? Method::two_layer : Method::static_plan;
}

}  // namespace

std::vector<std::unique_ptr<scheduling::OeDtw>> CellProductionPlan::predictors() const {
  std::vector<std::unique_ptr<scheduling::OeDtw>> p;
  for (std::size_t k = 0; k < hand.size(); ++k)
    p.push_back(hand[k].size() >= 2 ? std::make_unique<scheduling::OeDtw>(hand[k], times[k]) : nullptr);
  return p;
}

std::uint64_t cell_scheduler_seed(const Scenario& s) {
  return static_cast<std::uint64_t>(s.cell.seed) * 7919u + 17u;
}

CellProductionPlan plan_cell_production(const Scenario& s) {
  const CellAssemblyScenario& ca = s.cell_assembly;
  const scheduling::TaskModel& file_model = *s.task_model;
  CellProductionPlan pp;
  pp.human = file_model.workers[0].kind == WorkerKind::human ? 0 : 1;
  const SafetyCell cell_setup(s);
  Reference ref = reference_executions(file_model, pp.human, ca, cell_setup.X_start.position, 1000 + s.cell.seed);
  pp.model = file_model;  // the person's nominal durations: the reference's
  scheduling::TaskModel& m = pp.model;
  for (int i = 0; i < m.task_count(); ++i)
    if (m.can_do(i, pp.human)) m.tasks[static_cast<std::size_t>(i)].options[static_cast<std::size_t>(pp.human)]->duration = ref.duration[static_cast<std::size_t>(i)];
  scheduling::MilpParams mp;
  mp.max_seconds = 1e6;  // the node limit decides: the plan is the same on any machine
  mp.max_nodes = 100000;
  pp.plan = scheduling::solve_schedule(m, {}, mp);
  if (!pp.plan.feasible())
    throw ConfigError(file_model.source_file, "tasks", m.name, "a task model layer 1 finds a plan for");
  pp.hand = std::move(ref.hand);
  pp.times = std::move(ref.times);
  pp.period = s.safety.filter.period;
  pp.latency = std::max(1, static_cast<int>(std::ceil(ca.replan.budget / pp.period)));
  return pp;
}

RunResult run_cell_assembly(const Scenario& s, const RunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const CellAssemblyScenario& ca = s.cell_assembly;
  const SafetyScenario& sc = s.safety;
  RunOptions quiet = o;
  quiet.stages_before.clear(), quiet.stages_after.clear();
  quiet.live = nullptr;  // the cell run does not stream (--live) yet

  // 1. Teaching by walk-through, on the cell's robot.
  Scenario teach = *ca.teaching_scenario;
  teach.cell.seed = s.cell.seed;
  const WalkthroughRun taught = simulate_walkthrough(teach, quiet);

  // 2. One correction by coaching, the taught path its demonstration (at the coaching's
  // demonstration rate).
  Scenario coach = *ca.correction_scenario;
  coach.cell.seed = s.cell.seed;
  CoachingScenario& cs = coach.coaching;
  const auto& samples = taught.taught.samples();
  if (samples.size() < 10)
    throw ConfigError(ca.teaching_scenario->source_file.string(), "painting",
                      fmt::format("{} taught samples", samples.size()), "a path to teach (at least 10 samples)");
  for (const auto& p : samples)
    if (cs.demo_times.empty() || p.t - samples.front().t >= cs.demo_times.back() + 1.0 / cs.path.demo_rate - 1e-9) {
      cs.demo_times.push_back(p.t - samples.front().t);
      cs.demo_poses.push_back(p.pose);
    }
  cs.path.duration = cs.demo_times.back();
  coach.duration = coaching_duration(cs);
  for (std::size_t k = 0; k < cs.corrections.size(); ++k)
    if (cs.corrections[k].end > cs.path.lead_time + cs.path.duration)
      throw ConfigError(ca.correction_scenario->source_file.string(), fmt::format("coaching.corrections[{}].end", k),
                        fmt::format("{:g}", cs.corrections[k].end),
                        fmt::format("within the taught path (lead {:g} s + {:.2f} s taught)", cs.path.lead_time, cs.path.duration));
  const CoachingRun coached = simulate_coaching(coach, false);

  // 3. Production.
  const CellProductionPlan pp = plan_cell_production(s);
  const scheduling::TaskModel& m = pp.model;
  const scheduling::Schedule& plan = pp.plan;
  const SafetyCell cell_setup(s);
  const model::Kinematics& kin = cell_setup.kin;
  const double period = pp.period;
  const int latency = pp.latency;
  const double ds = sc.filter.barriers.barrier.safety_distance;
  std::vector<Production> runs;
  for (const std::string& name : ca.methods) {
    const auto w0 = std::chrono::steady_clock::now();
    sim::CellParams cp = s.cell;
    sim::Cell cell(s.robot_description, s.tool_description, cp);
    cell.reset(cell_setup.q_start);
    runtime::SimRig rig(cell, period, latency);
    sim::LivePersonParams lp = ca.person;
    lp.seed = s.cell.seed;
    LivePersonStage person(lp, cell_setup.human, kin, cell_setup.tool, rig.probe);
    runtime::Latest<TrackedPerson> tracked;
    SafetyTrackingStage tracking(sc, s.cell.seed, cell_setup.seen, cell_setup.seen_one_camera, cell_setup.human, false,
                                 person, tracked);
    PickPlaceSource source(sc.path, cell_setup.X_start.orientation, period);
    SafetyStage safety(sc, SafetyMethod::cbf, kin, cell_setup.tool, source, tracked, person.body(), cell_setup.q_start);
    PredictionStage prediction(ca.prediction, source, safety, person.person().hand_joint(), nullptr);
    std::vector<std::unique_ptr<scheduling::OeDtw>> predictors = pp.predictors();
    const int method_index = static_cast<int>(&name - ca.methods.data());
    CellScheduler scheduler(m, ca, method_of(name), method_index, plan, std::move(predictors), rig.lane,
                            cell_scheduler_seed(s), o.cell_events);
    InProcessSchedulerLink in_process(scheduler);
    CellSchedulerLink& link = o.cell_scheduler ? *o.cell_scheduler : in_process;
    CellProductionStage production(m, ca, plan, link, person.person(), safety, person.person().hand_joint(),
                                   source, prediction.rate(), period, method_index, o.cell_events);
    PathRateGovernor governor(source, safety, sc.governor_start, sc.governor_stop, production.rate_limit());
    const double time_limit = (ca.max_cycle_factor + 1.0) * plan.makespan * ca.cycles + 30.0;
    CellTruth truth(kin, cell_setup.tool, rig.probe, person, production, source, prediction, ca.cycles, period, time_limit);
    rig.add(o.stages_before).add(person).add(tracking).add(source).add(safety).add(prediction)
        .add(production).add(governor).add(truth).add(o.stages_after);
    const double expected = 1.3 * plan.makespan * ca.cycles + 3.0;
    run_with_progress(rig, cell_setup.q_start, fmt::format("{} {} cycles", s.name, name), o.progress, expected,
                      std::numeric_limits<long>::max(),
                      [&] { return production.done() || !(cell.time() < time_limit); }, 200, o.pace);
    Production pr;
    pr.method = name;
    pr.cycles = production.cycles();
    pr.replans = production.replans();
    for (std::size_t k = 0; k < pr.cycles.size(); ++k) pr.min_clearance.push_back(truth.min_clearance(static_cast<int>(k)));
    pr.samples = production.prediction_samples();
    if (pr.samples > 0) {
      pr.oe_error = production.oe_dtw_error_sum() / static_cast<double>(pr.samples);
      pr.nominal_error = production.nominal_error_sum() / static_cast<double>(pr.samples);
    }
    pr.dropouts = production.hand_dropouts();
    pr.out_of_order = production.out_of_order();
    pr.out_of_plan = production.out_of_plan();
    pr.person_gone = production.person_gone();
    pr.infeasible = safety.counters().infeasible;
    pr.stops = safety.counters().stops;
    pr.pauses = prediction.pauses();
    pr.sim_time = cell.time();
    pr.trace = truth.take_trace();
    pr.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    runs.push_back(std::move(pr));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // Metrics.
  RunResult r;
  r.scenario = s.name;
  auto forward = [&](const std::vector<MetricValue>& from, const std::string& prefix, const std::string& label,
                     std::initializer_list<const char*> keys) {
    for (const char* k : keys)
      for (const auto& mv : from)
        if (mv.key == k)
          r.metrics.push_back({prefix + mv.key, mv.label.rfind(label, 0) == 0 ? mv.label : label + mv.label, mv.value, mv.unit});
  };
  forward(taught.result.metrics, "teaching_", "teaching: ",
          {"teach_intent_following_rms_mm", "teach_peak_speed", "taught_samples", "playback_path_error_rms_mm",
           "fault_events", "sim_time_s"});
  forward(coached.metrics, "correction_", "correction: ",
          {"min_tank_energy_j", "tank_delta_j", "tank_limited_draws", "tank_books_error_j", "fault_events"});
  double stored = 0.0, drawn = 0.0;
  for (double x : coached.tank_stored) stored += x;
  for (double x : coached.tank_drawn) drawn += x;
  const double dT = coached.tank.empty() ? 0.0 : coached.tank.back() - coached.tank.front();
  r.metrics.push_back({"correction_tank_stored_j", "correction: energy stored into the tank, all periods", stored, "J"});
  r.metrics.push_back({"correction_tank_drawn_j", "correction: energy drawn from the tank, all periods", drawn, "J"});
  r.metrics.push_back({"correction_tank_change_j", "correction: tank energy, last period − first", dT, "J"});
  r.metrics.push_back({"correction_joins", "correction: joined paths (eq. 4.30)", static_cast<double>(coached.joins.size()), ""});
  double min_clear = kInf, sim_time = taught.result.metric("sim_time_s") + (coached.t.empty() ? 0.0 : coached.t.back());
  long infeasible = 0;
  std::vector<double> replan_ms;
  double gap_max = 0.0;
  for (const Production& pr : runs) {
    const std::string n = pr.method;
    double ct = 0, ri = 0, hi = 0, cmin = kInf;
    int done = 0, replans = 0;
    for (std::size_t k = 0; k < pr.cycles.size(); ++k) {
      const CellCycle& c = pr.cycles[k];
      ct += c.cycle_time(), ri += c.robot_idle, hi += c.human_idle;
      done += c.completed ? 1 : 0;
      replans += c.replans;
      cmin = std::min(cmin, pr.min_clearance[k]);
    }
    const double nc = std::max<double>(1.0, static_cast<double>(pr.cycles.size()));
    r.metrics.push_back({n + "_cycles_completed", n + ": cycles completed", static_cast<double>(done), ""});
    r.metrics.push_back({n + "_cycle_time_mean_s", n + ": cycle time, mean", ct / nc, "s"});
    r.metrics.push_back({n + "_robot_idle_mean_s", n + ": robot idle per cycle, mean", ri / nc, "s"});
    r.metrics.push_back({n + "_human_idle_mean_s", n + ": person idle per cycle, mean", hi / nc, "s"});
    r.metrics.push_back({n + "_replans", n + ": layer-1 re-plans applied", static_cast<double>(replans), ""});
    r.metrics.push_back({n + "_out_of_order", n + ": layer-2 dispatches ahead of the plan", static_cast<double>(pr.out_of_order), ""});
    r.metrics.push_back({n + "_out_of_plan", n + ": robot tasks the person took out of plan", static_cast<double>(pr.out_of_plan), ""});
    r.metrics.push_back({n + "_hand_dropouts", n + ": OE-DTW samples without a usable fused hand", static_cast<double>(pr.dropouts), ""});
    r.metrics.push_back({n + "_min_clearance_mm", n + ": smallest robot-person clearance (capsules, true)", 1e3 * cmin, "mm"});
    r.metrics.push_back({n + "_infeasible_cycles", n + ": infeasible QP periods", static_cast<double>(pr.infeasible), ""});
    r.metrics.push_back({n + "_pauses", n + ": reaction-policy pauses", static_cast<double>(pr.pauses), ""});
    r.metrics.push_back({n + "_oe_dtw_end_error_s", n + ": OE-DTW predicted end of the person's tasks, mean |error| (20-80 % of each task)", pr.oe_error, "s"});
    r.metrics.push_back({n + "_nominal_end_error_s", n + ": start + nominal duration, mean |error| (same samples)", pr.nominal_error, "s"});
    r.metrics.push_back({n + "_sim_time_s", n + ": simulated time", pr.sim_time, "s"});
    min_clear = std::min(min_clear, cmin);
    infeasible += pr.infeasible;
    sim_time += pr.sim_time;
    for (const CellReplan& rp : pr.replans) {
      replan_ms.push_back(1e3 * rp.seconds);
      gap_max = std::max(gap_max, rp.gap);
    }
    for (std::size_t k = 0; k < pr.cycles.size(); ++k)
      if (pr.min_clearance[k] < ds - 0.01)
        r.failed_checks.push_back(fmt::format("{} cycle {}: clearance {:.1f} mm < D_s - 10 mm", n, k + 1, 1e3 * pr.min_clearance[k]));
    if (!pr.person_gone && done < ca.cycles)
      r.failed_checks.push_back(fmt::format("{}: {} of {} cycles completed", n, done, ca.cycles));
  }
  r.metrics.push_back({"replans", "layer-1 re-plans on the worker lane, all methods", static_cast<double>(replan_ms.size()), ""});
  r.metrics.push_back({"replan_wall_p50_ms", "re-plan wall time, median", percentile(replan_ms, 0.5), "ms"});
  r.metrics.push_back({"replan_wall_p95_ms", "re-plan wall time, 95th percentile", percentile(replan_ms, 0.95), "ms"});
  r.metrics.push_back({"replan_gap_max", "re-plan relative gap, largest", gap_max, ""});
  r.metrics.push_back({"plan_makespan_s", "layer-1 plan of a cycle: makespan", plan.makespan, "s"});
  const double faults = taught.result.metric("fault_events") + coached.metric("fault_events");
  r.metrics.push_back({"controller_faults", "controller fault events (teaching + correction)", faults, ""});
  r.metrics.push_back({"min_clearance_mm", "smallest robot-person clearance, every cycle", 1e3 * min_clear, "mm"});
  r.metrics.push_back({"sim_time_s", "simulated time, all phases", sim_time, "s"});
  r.metrics.push_back({"wall_time_s", "wall-clock time", wall, "s"});
  r.metrics.push_back({"real_time_factor", "real-time factor (sim time / wall time)", sim_time / std::max(wall, 1e-9), "x"});
  for (const auto& f : taught.result.failed_checks) r.failed_checks.push_back("teaching: " + f);
  for (const auto& f : coached.failed_checks) r.failed_checks.push_back("correction: " + f);
  if (faults > 0) r.failed_checks.push_back(fmt::format("{:g} controller fault events", faults));
  (void)infeasible;

  // The run folder.
  r.folder = start_run_folder(o, s);
  taught.taught.save(r.folder / "taught_path.csv");
  {
    std::ofstream csv(r.folder / "cycles.csv");
    csv << "method,cycle,cycle_time_s,robot_idle_s,human_idle_s,replans,completed,min_clearance_m\n";
    for (const Production& pr : runs)
      for (std::size_t k = 0; k < pr.cycles.size(); ++k) {
        const CellCycle& c = pr.cycles[k];
        csv << fmt::format("{},{},{:.3f},{:.3f},{:.3f},{},{},{:.4f}\n", pr.method, k + 1, c.cycle_time(), c.robot_idle,
                           c.human_idle, c.replans, c.completed ? 1 : 0, pr.min_clearance[k]);
      }
  }
  {
    std::ofstream csv(r.folder / "tasks.csv");
    csv << "method,cycle,task,worker,start_s,end_s,aborted,out_of_order\n";
    for (const Production& pr : runs)
      for (std::size_t k = 0; k < pr.cycles.size(); ++k)
        for (const auto& e : pr.cycles[k].executed)
          csv << fmt::format("{},{},{},{},{:.3f},{:.3f},{},{}\n", pr.method, k + 1,
                             m.tasks[static_cast<std::size_t>(e.task)].name, m.workers[static_cast<std::size_t>(e.worker)].name,
                             e.start, e.end, e.failed ? 1 : 0, e.out_of_order ? 1 : 0);
  }
  {
    std::ofstream csv(r.folder / "replans.csv");
    csv << "method,cycle,time_s,wall_ms,gap,proven,applied\n";
    for (const Production& pr : runs)
      for (const CellReplan& rp : pr.replans)
        csv << fmt::format("{},{},{:.3f},{:.3f},{:.4g},{},{}\n", pr.method, rp.cycle + 1, rp.time, 1e3 * rp.seconds,
                           rp.gap, rp.proven ? 1 : 0, rp.applied ? 1 : 0);
  }
  for (const Production& pr : runs) pr.trace->write_csv(r.folder / fmt::format("trace-{}.csv", pr.method));

  std::vector<std::string> gantt = {"gantt-plan.svg"};
  write_text_file(r.folder / "gantt-plan.svg",
                  render_gantt_svg(m, plan_bars(plan), fmt::format("{}: layer-1 plan, cycle time {:.1f} s", m.name, plan.makespan)));
  for (const Production& pr : runs)
    if (!pr.cycles.empty()) {
      const std::string f = fmt::format("gantt-{}-cycle1.svg", pr.method);
      write_text_file(r.folder / f, render_gantt_svg(m, pr.cycles.front().executed,
                                                     fmt::format("{}: cycle 1 as run, {:.1f} s", pr.method, pr.cycles.front().cycle_time())));
      gantt.push_back(f);
    }
  // Paths: taught (walk-through), its coaching rollout and the executed (corrected) path.
  auto yz = [](const std::vector<Vec3>& p, const std::string& label) {
    Series se{label, {}, {}};
    for (const Vec3& x : p) se.x.push_back(x.y()), se.y.push_back(x.z());
    return se;
  };
  write_svg(r.folder / "paths.svg",
            render_svg_plot({"The robot's path (world y-z): taught by walk-through, corrected by coaching", "y [m]", "z [m]",
                             {yz(taught.taught_xyz, "taught"), yz(coached.nominal, "DMP of the taught path"),
                              yz(coached.executed, "executed with the correction")}, {}}));
  write_svg(r.folder / "tank.svg",
            render_svg_plot({"Correction: tank energy (eq. 4.27)", "time [s]", "energy [J]",
                             {{"tank", coached.t, coached.tank},
                              {"floor δ", {0.0, coached.t.empty() ? 0.0 : coached.t.back()}, {coached.tank_floor, coached.tank_floor}}},
                             {}}));
  std::vector<Series> clearance, rates;
  double t_end = 0.0;
  for (const Production& pr : runs) {
    const auto t = pr.trace->values("t");
    if (!t.empty()) t_end = std::max(t_end, t.back());
    std::vector<double> mm;
    for (double c : pr.trace->values("clearance_m")) mm.push_back(1e3 * std::min(c, 1.0));
    clearance.push_back({pr.method, t, mm});
    rates.push_back({pr.method + " reaction rate", t, pr.trace->values("reaction_rate")});
    rates.push_back({pr.method + " path rate", t, pr.trace->values("path_rate")});
  }
  clearance.push_back({"D_s", {0.0, t_end}, {1e3 * ds, 1e3 * ds}});
  write_svg(r.folder / "clearance.svg",
            render_svg_plot({"Production: robot-person clearance (capsules, capped at 1 m)", "time [s]", "clearance [mm]", clearance, {}}));
  write_svg(r.folder / "reaction.svg",
            render_svg_plot({"Production: reaction rate (prediction) and path rate (1 full speed, 0 held)", "time [s]", "rate", rates, {}}));
  // run.mcap: layer 1 + 2's production run when it ran, else the first.
  if (!runs.empty()) {
    const Production* logged = &runs.front();
    for (const Production& pr : runs)
      if (pr.method == "two_layer") logged = &pr;
    write_cell_assembly_log(r.folder / "run.mcap", s, m, plan, logged->method, logged->cycles, *logged->trace, ds);
  }
  write_summary(r);

  std::string table = fmt::format("{:<12} {:>6} {:>10} {:>11} {:>11} {:>8} {:>10} {:>10}\n", "method", "cycle", "time [s]",
                                  "robot idle", "person idle", "replans", "min [mm]", "completed");
  for (const Production& pr : runs)
    for (std::size_t k = 0; k < pr.cycles.size(); ++k) {
      const CellCycle& c = pr.cycles[k];
      table += fmt::format("{:<12} {:>6} {:>10.2f} {:>11.2f} {:>11.2f} {:>8} {:>10.1f} {:>10}\n", pr.method, k + 1,
                           c.cycle_time(), c.robot_idle, c.human_idle, c.replans, 1e3 * pr.min_clearance[k],
                           c.completed ? "yes" : "no");
    }
  write_run_report(
      r,
      s.description +
          fmt::format("\n\nTeaching: {} ({}). Correction: {} ({} correction(s)). Production: {} cycles per method of {} "
                      "({} tasks), the person's nominal durations from a reference execution; D_s = {:.0f} mm; "
                      "re-plan budget {:.0f} ms.",
                      ca.teaching, teach.robot, ca.correction, cs.corrections.size(), ca.cycles, m.name, m.task_count(),
                      1e3 * ds, 1e3 * ca.replan.budget),
      "Files: taught_path.csv (the walk-through's recorded path), cycles.csv, tasks.csv (every task as run), "
      "replans.csv, trace-<method>.csv (50 Hz), config.yaml, summary.json, run.mcap (layer 1 + 2's production: "
      "clearance, schedule as run, task events; `tandem serve --replay`).",
      {{"Teaching and correction", "The taught path, the DMP the coaching tracks, and the path as executed with the correction; the tank's energy while the stiffness came back.", {"paths.svg", "tank.svg"}},
       {"Schedule as planned and as run", "Layer 1's plan of a cycle and the first cycle as run per method.", gantt},
       {"Production cycles", table, {}},
       {"Clearance and reactions", "", {"clearance.svg", "reaction.svg"}}});
  return r;
}

}  // namespace tandem::app
