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
  if (!o.lockstep)
    throw ConfigError("tandem node scheduler", "--lockstep", "off",
                      "--lockstep (the real-time scheduler node is not built yet)");
  Scenario s = scenario;
  const runtime::DdsParticipant p(node_dds_params(o));
  runtime::DdsReader reports(p, tandem_msgs_msg_dds__CellReport__desc, kNodeCellReportTopic, scheduler_link_qos(o));
  runtime::DdsWriter answers(p, tandem_msgs_msg_dds__SchedulerAnswer__desc, kNodeSchedulerAnswerTopic,
                             scheduler_link_qos(o));
  auto schedules = make_cell_event_publisher(p, s, o.lease, false, true);
  std::optional<CellProductionPlan> plan;
  plan.emplace(plan_cell_production(s));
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
          if (r.begin || run.index != r.run) {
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
                plan->predictors(), *run.lane, cell_scheduler_seed(s), schedules.get());
            run.index = r.run;
            log << fmt::format("tandem node scheduler: run {} ({}), seed {}\n", r.run,
                               s.cell_assembly.methods.at(k), s.cell.seed)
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
    if (std::chrono::duration<double>(Clock::now() - last).count() > o.answer_timeout) {
      log << fmt::format("tandem node scheduler: no report for {:g} s after {} answers\n", o.answer_timeout,
                         answered);
      return 1;
    }
  }
  schedules->stop();
  log << fmt::format("tandem node scheduler: lock-step done, {} answers, {} write errors, {} schedules\n",
                     answered, write_errors, schedules->schedules_published());
  return 0;
}

}  // namespace tandem::app
