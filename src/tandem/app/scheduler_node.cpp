#include "tandem/app/scheduler_node.hpp"

#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <thread>

#include <fmt/format.h>

#include "tandem/app/cell_assembly_runner.hpp"
#include "tandem/app/cell_scheduler.hpp"
#include "tandem/app/dds_run.hpp"
#include "tandem/app/scheduler_link.hpp"
#include "tandem/core/config.hpp"

namespace tandem::app {

namespace {
using Clock = std::chrono::steady_clock;
/// Real time: an idle robot's time-dependent dispatch (two_layer) is asked for every 10 periods
/// (10 ms of cell time), not every one: a report per period at --pace x 1 kHz crowds the 2 cores.
constexpr int kRealtimePollPeriods = 10;

/// One method's scheduler with its own simulated lane.
struct SchedulerRun {
  int index = -1;
  std::unique_ptr<runtime::WorkerLane> lane;
  std::unique_ptr<CellScheduler> scheduler;
};

scheduling::Method scheduler_method(const std::string& name) {
  return name == "two_layer" ? scheduling::Method::two_layer : scheduling::Method::static_plan;
}
}  // namespace

int run_scheduler_node(const Scenario& scenario, const NodeOptions& o, std::ostream& log) {
  check(o);
  if (scenario.type != "cell_assembly")
    throw ConfigError(scenario.source_file.string(), "type", scenario.type,
                      "a cell_assembly scenario (tandem node scheduler runs the cell's scheduler)");
  Scenario s = scenario;
  // Plan first: the control node takes this node's endpoints for a scheduler ready to answer
  // (a restarted one gets the cell's state at once).
  std::optional<CellProductionPlan> plan;
  plan.emplace(plan_cell_production(s));
  const runtime::DdsParticipant p(node_dds_params(o));
  runtime::DdsReader reports(p, tandem_msgs_msg_dds__CellReport__desc, kNodeCellReportTopic, scheduler_link_qos(o));
  runtime::DdsWriter answers(p, tandem_msgs_msg_dds__SchedulerAnswer__desc, kNodeSchedulerAnswerTopic,
                             scheduler_link_qos(o));
  auto schedules = make_cell_event_publisher(p, s, o.lease, false, true);
  log << fmt::format("tandem node scheduler: planned (seed {}, cycle {:.3f} s), waiting for the control node\n",
                     s.cell.seed, plan->plan.makespan)
      << std::flush;
  SchedulerRun run;
  long answered = 0, write_errors = 0;
  bool end = false, seen_any = false;
  auto last = Clock::now();
  const auto started = Clock::now();
  CellReport r;
  CellAnswer a;
  while (!end) {
    const int n = reports.take(
        [&](const void* sample) {
          if (end) return;
          const auto& w = *static_cast<const tandem_msgs_msg_dds__CellReport_*>(sample);
          if (w.end) {
            end = true;
            return;
          }
          decode(w, r);
          // A run starts with its first report (begin) or, for a scheduler that (re)started in
          // real time, with the cell's state (resync); a report of another run before either
          // is not answered (this node has not its state).
          if (!r.begin && !r.resync && run.index != r.run) return;
          if (r.begin || r.resync || run.index != r.run) {
            if (w.seed != s.cell.seed) {  // the control node's seed decides
              s.cell.seed = w.seed;
              plan.emplace(plan_cell_production(s));
            }
            // A new run (method): its own lane and scheduler, as the in-process run has.
            const auto k = static_cast<std::size_t>(r.run);
            run.scheduler.reset();
            run.lane = std::make_unique<runtime::WorkerLane>(runtime::WorkerLane::Mode::simulated, 8, plan->latency);
            run.scheduler = std::make_unique<CellScheduler>(
                plan->model, s.cell_assembly, scheduler_method(s.cell_assembly.methods.at(k)), r.run, plan->plan,
                plan->predictors(), *run.lane, cell_scheduler_seed(s), schedules.get(),
                o.lockstep ? 1 : kRealtimePollPeriods);
            run.index = r.run;
            log << fmt::format("tandem node scheduler: run {} ({}), seed {}{}\n", r.run,
                               s.cell_assembly.methods.at(k), s.cell.seed,
                               r.resync ? fmt::format(", from the cell's state at t = {:.3f} s", r.time) : "")
                << std::flush;
          }
          run.lane->begin_period(r.index);
          run.scheduler->step(r, a);
          run.lane->run_posted(r.index);
          const auto out = encode(a, r.run);
          if (!answers.write(&out)) ++write_errors;
          ++answered;
        },
        0.1);
    if (n > 0) {
      last = Clock::now();
      seen_any = true;
    }
    if (end) break;
    if (!seen_any) {
      if (std::chrono::duration<double>(Clock::now() - started).count() > o.wait) {
        log << fmt::format("tandem node scheduler: no control node within {:g} s\n", o.wait);
        return 1;
      }
      continue;
    }
    if (reports.matched() == 0) {
      log << fmt::format("tandem node scheduler: the control node went away after {} answers\n", answered);
      return 1;
    }
    // Lock-step: every period is reported. Real time: a cell whose workers are busy reports
    // nothing for a while; only its going away ends this node.
    if (o.lockstep && std::chrono::duration<double>(Clock::now() - last).count() > o.answer_timeout) {
      log << fmt::format("tandem node scheduler: no report for {:g} s after {} answers\n", o.answer_timeout,
                         answered);
      return 1;
    }
  }
  schedules->stop();
  log << fmt::format("tandem node scheduler: {} done, {} answers, {} write errors, {} schedules\n",
                     o.lockstep ? "lock-step" : "real time", answered, write_errors, schedules->schedules_published());
  return 0;
}

}  // namespace tandem::app
