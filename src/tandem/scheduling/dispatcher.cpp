#include "tandem/scheduling/dispatcher.hpp"

#include <algorithm>

namespace tandem::scheduling {

namespace {
std::size_t u(int i) { return static_cast<std::size_t>(i); }

bool preds_done(const TaskModel& m, const DispatchState& s, int i) {
  for (int p : m.tasks[u(i)].predecessors)
    if (!s.done[u(p)]) return false;
  return true;
}
}  // namespace

Schedule MilpPlannerService::plan(const TaskModel& m, const PlanContext& ctx) {
  ++calls_;
  return solve_schedule(m, ctx, p_);
}

DispatchDecision dispatch_robot_task(const TaskModel& m,
                                     const std::vector<std::vector<char>>& reach,
                                     const DispatchState& s) {
  DispatchDecision d;
  if (s.robot_queue.empty()) return d;
  const int front = s.robot_queue.front();
  if (preds_done(m, s, front)) {
    d.task = front;
    return d;
  }
  // Predicted time at which the front can start.
  double ready_at = s.now;
  bool depends_on_running = false;
  for (std::size_t h = 0; h < s.human_tasks.size(); ++h) {
    const int t = s.human_tasks[h];
    if (t >= 0 && reach[u(front)][u(t)]) {
      ready_at = std::max(ready_at, s.human_predicted_end[h]);
      depends_on_running = true;
    }
  }
  if (!depends_on_running)
    for (std::size_t h = 0; h < s.human_tasks.size(); ++h)
      if (s.human_tasks[h] >= 0) ready_at = std::max(ready_at, s.human_predicted_end[h]);
  d.gap = ready_at - s.now;
  double best = 0.0;
  for (std::size_t k = 1; k < s.robot_queue.size(); ++k) {
    const int i = s.robot_queue[k];
    if (s.started[u(i)] || !preds_done(m, s, i) || !m.can_do(i, s.robot)) continue;
    bool zone_busy = false;
    for (int t : s.human_tasks)
      zone_busy = zone_busy || (t >= 0 && !m.tasks[u(i)].zone.empty() &&
                                m.tasks[u(i)].zone == m.tasks[u(t)].zone);
    const double dur = m.duration(i, s.robot);
    if (zone_busy || dur > d.gap) continue;
    if (dur > best) best = dur, d.task = i;
  }
  d.out_of_order = d.task >= 0;
  return d;
}

}  // namespace tandem::scheduling
