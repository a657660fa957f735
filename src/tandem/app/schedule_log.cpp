#include "tandem/app/schedule_log.hpp"

#include <algorithm>
#include <string>

#include "tandem/app/log_channels.hpp"

namespace tandem::app {

using namespace scheduling;

namespace {
constexpr double kEps = 1e-9;

const std::string& task_name(const TaskModel& m, int i) { return m.tasks[static_cast<std::size_t>(i)].name; }
const std::string& worker_name(const TaskModel& m, int w) { return m.workers[static_cast<std::size_t>(w)].name; }
}  // namespace

nlohmann::json schedule_tasks(const TaskModel& m, const std::vector<ExecutedTask>& tasks, double offset) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : tasks)
    out.push_back({{"id", task_name(m, t.task)}, {"worker", worker_name(m, t.worker)},
                   {"start", offset + t.start}, {"end", offset + t.end}});
  return out;
}

nlohmann::json schedule_at(const TaskModel& m, const std::vector<ExecutedTask>& executed,
                           const std::vector<EndEstimate>& estimates, double now, double offset) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : executed) {
    if (t.start > now + kEps) continue;
    nlohmann::json bar = {{"id", task_name(m, t.task)}, {"worker", worker_name(m, t.worker)}, {"start", offset + t.start}};
    if (t.end <= now + kEps) {
      bar["end"] = offset + t.end;
    } else {
      bar["end"] = offset + t.start + m.duration(t.task, t.worker);
      for (const EndEstimate& e : estimates)  // the latest estimate of this run of the task
        if (e.t <= now + kEps && e.task == t.task && e.worker == t.worker && e.start == t.start)
          bar["predicted_end"] = offset + e.predicted_end;
    }
    out.push_back(std::move(bar));
  }
  return out;
}

void add_cycle_schedule(RunLog& log, const TaskModel& m, const std::vector<ExecutedTask>& executed,
                        const std::vector<EndEstimate>& estimates, double offset, bool after_plan,
                        double estimate_period) {
  std::vector<double> times;
  for (const auto& t : executed) {
    const std::string what = task_name(m, t.task) + " by " + worker_name(m, t.worker) + (t.failed ? " (failed)" : "");
    log.add(Topic::events, offset + t.start, event_message(offset + t.start, "task_start", what));
    log.add(Topic::events, offset + t.end, event_message(offset + t.end, "task_end", what));
    times.push_back(t.start);
    times.push_back(t.end);
  }
  double next_estimate = 0.0;
  for (const EndEstimate& e : estimates)
    if (e.t >= next_estimate) {
      times.push_back(e.t);
      next_estimate = e.t + estimate_period;
    }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  for (double t : times)
    if (!(after_plan && t <= kEps))
      log.add(Topic::schedule, offset + t, {{"t", offset + t}, {"tasks", schedule_at(m, executed, estimates, t, offset)}});
}

}  // namespace tandem::app
