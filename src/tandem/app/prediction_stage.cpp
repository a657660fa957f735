#include "tandem/app/prediction_stage.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::app {

PlanTrajectory::PlanTrajectory(const PickPlacePath& path, std::size_t history)
    : path_(path), t_(std::max<std::size_t>(history, 2), 0.0), tau_(t_.size(), 0.0) {}

void PlanTrajectory::record(double t, double tau) noexcept {
  t_[head_] = t;
  tau_[head_] = tau;
  head_ = (head_ + 1) % t_.size();
  count_ = std::min(count_ + 1, t_.size());
}

Vec3 PlanTrajectory::position(double t) const noexcept {
  if (count_ == 0) return path_.at(0.0).position;
  const std::size_t n = t_.size();
  auto at = [&](std::size_t k) { return (head_ + n - count_ + k) % n; };  // k-th oldest
  const std::size_t newest = at(count_ - 1);
  if (!std::isfinite(t)) return path_.at(tau_[newest]).position;
  if (t >= t_[newest])
    return path_.at(tau_[newest] + std::max(0.0, t - t_[newest] - hold_)).position;
  if (t <= t_[at(0)]) return path_.at(tau_[at(0)]).position;
  std::size_t lo = 0, hi = count_ - 1;  // t_[at(lo)] < t <= t_[at(hi)]
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (t_[at(mid)] < t ? lo : hi) = mid;
  }
  const double t0 = t_[at(lo)], t1 = t_[at(hi)];
  const double s = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return path_.at(tau_[at(lo)] + s * (tau_[at(hi)] - tau_[at(lo)])).position;
}

namespace {
const PredictionStageParams& checked(const PredictionStageParams& p) {
  validate_params(p, "PredictionStageParams");
  return p;
}
}  // namespace

PredictionStage::PredictionStage(const PredictionStageParams& p, const PickPlaceSource& source,
                                 const SafetyStage& safety, model::SkeletonJoint hand,
                                 const prediction::SannModel* model)
    : p_(checked(p)),
      source_(source),
      safety_(safety),
      hand_(model::index(hand)),
      // 4 s of periods at 1 kHz: longer than the fit's longest movement back from a decision.
      plan_(source.path(), 4096),
      predictor_(p_.intention, plan_, p_.intention.predicted_points > 0 ? model : nullptr),
      policy_(p_.reaction) {
  events_.reserve(8192);
}

void PredictionStage::update(runtime::Cycle& c) noexcept {
  plan_.record(c.time, source_.tau());
  if (c.time + 1e-9 >= next_frame_) {
    next_frame_ += p_.intention.sample_period;
    ++frames_;
    const TrackedPerson& seen = safety_.person();
    const estimation::FusedJoint& h = seen.fused.joints[static_cast<std::size_t>(hand_)];
    const bool valid = seen.known && h.valid && h.age <= p_.hand_timeout &&
                       h.position.allFinite() && c.time - seen.time <= p_.hand_timeout;
    if (valid && first_valid_ < 0.0) first_valid_ = c.time;
    if (first_valid_ < 0.0 || c.time - first_valid_ < p_.start_after) return;  // settling
    plan_.set_hold(policy_.paused() ? p_.paused_hold : 0.0);
    const prediction::TrackerFrame f{c.time, h.position, valid};
    const Status st = predictor_.update(f, out_);
    const long pauses_before = policy_.pauses();
    const prediction::RobotCommand cmd = policy_.update(c.time, out_, st == Status::ok && valid);
    target_ = cmd == prediction::RobotCommand::pause  ? 0.0
              : cmd == prediction::RobotCommand::slow ? p_.slow_rate
                                                      : 1.0;
    const bool began = policy_.pauses() > pauses_before;
    if ((out_.decided || began) && events_.size() < events_.capacity())
      events_.push_back({c.time, out_.onset_time,
                         out_.decided ? out_.intention : prediction::Intention::none, cmd, began,
                         out_.rms});
  }
  // Ramp: a pause stops the reference within stop_time, a resume takes resume_time.
  const double step = c.period / (target_ < rate_ ? p_.stop_time : p_.resume_time);
  rate_ = target_ < rate_ ? std::max(target_, rate_ - step) : std::min(target_, rate_ + step);
}

}  // namespace tandem::app
