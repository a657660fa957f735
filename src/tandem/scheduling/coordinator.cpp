#include "tandem/scheduling/coordinator.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "tandem/core/numbers.hpp"

namespace tandem::scheduling {

namespace {
constexpr double kCoordinatorEps = 1e-9;  // s, greedy's "finishes sooner" margin
}  // namespace

const char* to_string(Method m) noexcept {
  switch (m) {
    case Method::static_plan:
      return "static";
    case Method::two_layer:
      return "two_layer";
    case Method::greedy:
      return "greedy";
  }
  return "?";
}

Coordinator::Coordinator(const TaskModel& m, std::vector<std::unique_ptr<OeDtw>> predictors,
                         const CoordinatorParams& p)
    : m_(m),
      p_(p),
      n_(m.task_count()),
      nw_(m.worker_count()),
      predictors_(std::move(predictors)),
      method_(p.method) {
  if (p_.max_robot_failures < 1)
    throw ConfigError("CoordinatorParams", "max_robot_failures",
                      fmt::format("{}", p_.max_robot_failures), ">= 1");
  if (predictors_.empty()) predictors_.resize(idx(n_));
  if (predictors_.size() != idx(n_))
    throw ConfigError("Coordinator", "predictors", fmt::format("{}", predictors_.size()),
                      fmt::format("one per task ({}) or none", n_));
  reach_ = m.transitive_predecessors();
  tail_ = tail_lengths(m);
  dmin_.assign(idx(n_), kInf);
  for (int w = 0; w < nw_; ++w) (is_human(w) ? humans_ : robots_).push_back(w);
  for (int i = 0; i < n_; ++i)
    for (int w = 0; w < nw_; ++w)
      if (m.can_do(i, w)) dmin_[idx(i)] = std::min(dmin_[idx(i)], m.duration(i, w));
  run_.assign(idx(nw_), RunningTask{});
  done_.assign(idx(n_), 0);
  started_.assign(idx(n_), 0);
  forbidden_.assign(idx(n_ * nw_), 0);
  present_.assign(idx(nw_), 1);
  failures_.assign(idx(n_), 0);
  queue_.resize(idx(nw_));
  for (auto& q : queue_) q.reserve(idx(n_));
  ctx_.pending.assign(idx(n_), 0);
  ctx_.task_release.assign(idx(n_), 0.0);
  ctx_.worker_ready.assign(idx(nw_), 0.0);
  ctx_.forbidden.assign(idx(n_ * nw_), 0);
  ds_.done.assign(idx(n_), 0);
  ds_.started.assign(idx(n_), 0);
  ds_.robot_queue.reserve(idx(n_));
  ds_.human_tasks.reserve(humans_.size());
  ds_.human_predicted_end.reserve(humans_.size());
  cand_.reserve(idx(n_));
}

void Coordinator::begin_cycle(const Schedule& plan, Method method, double now) {
  method_ = method;
  std::fill(run_.begin(), run_.end(), RunningTask{});
  for (auto& r : run_) r.start = r.predicted_end = now;
  std::fill(done_.begin(), done_.end(), 0);
  std::fill(started_.begin(), started_.end(), 0);
  std::fill(forbidden_.begin(), forbidden_.end(), 0);
  std::fill(present_.begin(), present_.end(), 1);
  std::fill(failures_.begin(), failures_.end(), 0);
  for (auto& q : queue_) q.clear();
  if (method != Method::greedy) {
    if (plan.by_worker.size() != idx(nw_))
      throw ConfigError("Coordinator", "plan",
                        fmt::format("{} worker lists", plan.by_worker.size()),
                        fmt::format("one per worker ({})", nw_));
    set_queues(plan);
  }
  replan_ = false;
  left_ = n_;
  replans_ = 0;
}

bool Coordinator::ready(int i) const noexcept {
  if (started_[idx(i)]) return false;
  for (int q : m_.tasks[idx(i)].predecessors)
    if (!done_[idx(q)]) return false;
  return true;
}

double Coordinator::expected_end(int w, double now) const noexcept {
  const RunningTask& r = run_[idx(w)];
  if (r.task < 0) return now;
  return std::max(
      now, method_ == Method::two_layer && is_human(w) ? r.predicted_end : r.start + r.nominal);
}

void Coordinator::remove_from_queues(int i) noexcept {
  for (auto& q : queue_) q.erase(std::remove(q.begin(), q.end(), i), q.end());
}

void Coordinator::set_queues(const Schedule& s) noexcept {
  // Capacity n per queue: a plan lists each task at most once. A task that started while layer
  // 1 was planning (live callers) is no longer the plan's to place.
  for (int w = 0; w < nw_; ++w) {
    auto& q = queue_[idx(w)];
    q.clear();
    for (const auto& e : s.by_worker[idx(w)])
      if (!started_[idx(e.task)]) q.push_back(e.task);
  }
}

void Coordinator::task_started(int w, int i, double now) {
  RunningTask& r = run_[idx(w)];
  r.task = i;
  r.start = now;
  r.nominal = m_.duration(i, w);
  r.predicted_end = now + r.nominal;
  if (is_human(w) && predictors_[idx(i)]) predictors_[idx(i)]->reset();
  started_[idx(i)] = 1;
  remove_from_queues(i);
}

void Coordinator::task_finished(int w, double /*now*/) {
  RunningTask& r = run_[idx(w)];
  if (r.task < 0) return;
  done_[idx(r.task)] = 1;
  --left_;
  r.task = -1;
}

void Coordinator::task_failed(int w, double /*now*/) {
  RunningTask& r = run_[idx(w)];
  const int i = r.task;
  if (i < 0) return;
  r.task = -1;
  ++failures_[idx(i)];
  started_[idx(i)] = 0;
  auto& q = queue_[idx(w)];
  q.insert(q.begin(), i);  // within capacity: i had left every queue when it started
  bool someone_else = false;
  for (int v = 0; v < nw_; ++v)
    someone_else = someone_else || (v != w && present_[idx(v)] && m_.can_do(i, v));
  char& forbid = forbidden_[idx(i * nw_ + w)];
  if (method_ == Method::two_layer && failures_[idx(i)] >= p_.max_robot_failures && someone_else &&
      !forbid) {
    forbid = 1;
    replan_ = true;
  }
}

void Coordinator::out_of_plan(int w, int i, double now) {
  task_started(w, i, now);
  if (method_ == Method::two_layer) replan_ = true;
}

void Coordinator::person_left(int w, double /*now*/) {
  RunningTask& r = run_[idx(w)];
  if (r.task >= 0) started_[idx(r.task)] = 0;  // to be done again by someone else
  r.task = -1;
  present_[idx(w)] = 0;
  for (int i = 0; i < n_; ++i) forbidden_[idx(i * nw_ + w)] = 1;
  queue_[idx(w)].clear();
  if (method_ != Method::greedy) replan_ = true;
}

Status Coordinator::hand_sample(int w, const Vec3& hand, double now) noexcept {
  RunningTask& r = run_[idx(w)];
  if (r.task < 0 || !predictors_[idx(r.task)]) return Status::invalid_input;
  const Status s = predictors_[idx(r.task)]->update(hand, now - r.start, est_);
  if (s == Status::ok) r.predicted_end = now + est_.remaining;
  return s;
}

Dispatch Coordinator::decide_greedy(int w, double now) {
  cand_.clear();
  for (int i = 0; i < n_; ++i)
    if (ready(i) && m_.can_do(i, w)) cand_.push_back(i);
  // Longest tail + least duration first, ties in task order: a stable insertion sort (no
  // temporary buffer, unlike std::stable_sort; the same order).
  auto key = [&](int i) { return tail_[idx(i)] + dmin_[idx(i)]; };
  for (std::size_t k = 1; k < cand_.size(); ++k) {
    const int c = cand_[k];
    std::size_t j = k;
    for (; j > 0 && key(c) > key(cand_[j - 1]); --j) cand_[j] = cand_[j - 1];
    cand_[j] = c;
  }
  for (int i : cand_) {
    const double mine = now + m_.duration(i, w);
    bool best = true;
    for (int v = 0; v < nw_; ++v)
      if (v != w && present_[idx(v)] && m_.can_do(i, v) &&
          expected_end(v, now) + m_.duration(i, v) < mine - kCoordinatorEps)
        best = false;
    if (best) return {i, false};
  }
  return {};
}

Dispatch Coordinator::next_dispatch(int w, double now) {
  if (!present_[idx(w)] || run_[idx(w)].task >= 0) return {};
  if (method_ == Method::greedy) return decide_greedy(w, now);
  const auto& q = queue_[idx(w)];
  if (is_human(w) || method_ == Method::static_plan) {
    if (!q.empty() && ready(q.front())) return {q.front(), false};
    return {};
  }
  ds_.done = done_;  // same sizes: copies, no allocation
  ds_.started = started_;
  ds_.robot_queue.assign(q.begin(), q.end());
  ds_.robot = w;
  ds_.now = now;
  ds_.human_tasks.clear();
  ds_.human_predicted_end.clear();
  for (int h : humans_) {
    ds_.human_tasks.push_back(run_[idx(h)].task);
    ds_.human_predicted_end.push_back(expected_end(h, now));
  }
  const DispatchDecision d = dispatch_robot_task(m_, reach_, ds_);
  return {d.task, d.out_of_order};
}

int Coordinator::out_of_plan_candidate(int w) const noexcept {
  for (int r : robots_)
    for (int i : queue_[idx(r)])
      if (ready(i) && m_.can_do(i, w)) return i;
  return -1;
}

const PlanContext& Coordinator::replan_context(double now) {
  replan_ = false;
  ctx_.now = now;
  std::fill(ctx_.task_release.begin(), ctx_.task_release.end(), now);
  std::copy(forbidden_.begin(), forbidden_.end(), ctx_.forbidden.begin());
  for (int i = 0; i < n_; ++i) ctx_.pending[idx(i)] = started_[idx(i)] ? 0 : 1;
  for (int w = 0; w < nw_; ++w) {
    ctx_.worker_ready[idx(w)] = expected_end(w, now);
    const int rt = run_[idx(w)].task;
    if (rt < 0) continue;
    for (int i = 0; i < n_; ++i)
      if (ctx_.pending[idx(i)] && reach_[idx(i)][idx(rt)])
        ctx_.task_release[idx(i)] = std::max(ctx_.task_release[idx(i)], expected_end(w, now));
  }
  return ctx_;
}

bool Coordinator::apply_plan(const Schedule& s) {
  ++replans_;
  if (!s.feasible() || s.by_worker.size() != idx(nw_)) return false;
  set_queues(s);
  return true;
}

}  // namespace tandem::scheduling
