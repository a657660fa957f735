#include "tandem/prediction/intention_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

namespace tandem::prediction {

const char* to_string(Intention i) noexcept {
  switch (i) {
    case Intention::none:
      return "none";
    case Intention::approaching_robot:
      return "approaching_robot";
    case Intention::other_object:
      return "other_object";
    case Intention::ignore:
      return "ignore";
  }
  return "?";
}

namespace {
const IntentionParams& checked(const IntentionParams& p, const SannModel* model) {
  validate_params(p, "IntentionParams");
  validate(p.fit);
  if (p.approach_threshold >= p.ignore_threshold)
    throw ConfigError("IntentionParams", "ignore_threshold", std::to_string(p.ignore_threshold),
                      "greater than approach_threshold = " + std::to_string(p.approach_threshold));
  if (std::abs(p.segmentation.velocity_filter.sample_period - p.sample_period) > 1e-9)
    throw ConfigError("IntentionParams", "segmentation.velocity_filter.sample_period",
                      std::to_string(p.segmentation.velocity_filter.sample_period),
                      "the tracker period sample_period = " + std::to_string(p.sample_period));
  if (p.predicted_points > 0) {
    if (!model)
      throw ConfigError("IntentionParams", "predicted_points", std::to_string(p.predicted_points),
                        "0 when no predictor network is given");
    if (p.predicted_points > model->future_points)
      throw ConfigError(
          "IntentionParams", "predicted_points", std::to_string(p.predicted_points),
          fmt::format("at most the network's future_points = {}", model->future_points));
    if (std::abs(model->sample_period - p.sample_period) > 1e-6 * p.sample_period)
      throw ConfigError("predictor network", "sample_period", std::to_string(model->sample_period),
                        "the tracker period sample_period = " + std::to_string(p.sample_period));
  }
  return p;
}
}  // namespace

IntentionPredictor::IntentionPredictor(const IntentionParams& p, const RobotTrajectory& robot,
                                       const SannModel* model)
    : p_(checked(p, model)), robot_(robot), seg_(p_.segmentation), rest_places_(p_.rest_places) {
  int N = 0, M = 0, nf = 0;
  if (model) {
    sann_.emplace(*model, p_.adaptation);
    N = sann_->past_points();
    M = sann_->future_points();
    nf = sann_->feature_size();
  }
  const int cap = p_.observed_points + p_.segmentation.max_backtrack +
                  p_.segmentation.velocity_filter.window + M + N + p_.max_fill_gap + 8;
  hist_x_.assign(static_cast<std::size_t>(cap), Vec3::Zero());
  hist_t_.assign(static_cast<std::size_t>(cap), 0.0);
  hist_phi_.assign(model ? static_cast<std::size_t>(cap) : 0u, VecX::Zero(nf));
  fit_t_.assign(static_cast<std::size_t>(p_.observed_points + p_.predicted_points), 0.0);
  fit_x_.assign(fit_t_.size(), Vec3::Zero());
  future_.assign(static_cast<std::size_t>(std::max(M, 1)), Vec3::Zero());
  past_.assign(static_cast<std::size_t>(std::max(N, 1)), Vec3::Zero());
  if (model && p_.adaptation.enabled && p_.adaptation.between_movements) {
    pending_x_.assign(
        static_cast<std::size_t>(p_.adaptation.pending_windows) * static_cast<std::size_t>(N + M),
        Vec3::Zero());
    pending_phi_ = VecX::Zero(nf);
  }
  reset();
}

void IntentionPredictor::reset() noexcept {
  pending_ready_ = pending_count_;  // an abandoned movement's complete windows are still data
  seg_.reset();
  rest_n_ = 0;
  next_index_ = 0;
  start_ = 0;
  have_last_ = false;
  decided_ = false;
  first_ = -1;
  const long movements = state_.movement;
  state_ = PredictionOutput{};
  state_.movement = movements;
}

void IntentionPredictor::reset_adaptation() noexcept {
  if (sann_) sann_->reset();
  pending_head_ = pending_count_ = pending_ready_ = 0;
  rest_places_.reset();
  rest_n_ = 0;  // the rest in progress belonged to the person forgotten
}

void IntentionPredictor::finish_rest() noexcept {
  // The samples from the movement's first one on were counted as rest before the start was
  // detected: take them out.
  for (long j = std::max(first_, rest_first_); j < next_index_ - 1 && rest_n_ > 0; ++j) {
    rest_sum_ -= hist_x_[slot(j)];
    --rest_n_;
  }
  if (rest_n_ > 0 && first_ > rest_first_)
    rest_places_.add_rest(rest_sum_ / static_cast<double>(rest_n_),
                          hist_t_[slot(first_ - 1)] - rest_t0_);
  rest_n_ = 0;
}

void IntentionPredictor::adapt_window(long j) noexcept {
  const int N = sann_->past_points(), M = sann_->future_points();
  if (pending_x_.empty()) {  // the thesis's timing: adapt now
    for (int i = 0; i < M; ++i) future_[static_cast<std::size_t>(i)] = hist_x_[slot(j + 1 + i)];
    sann_->adapt(hist_phi_[slot(j)], hist_x_[slot(j)], future_.data());
    return;
  }
  const long cap = p_.adaptation.pending_windows;
  if (pending_count_ == cap) {  // full: the oldest window goes
    pending_head_ = (pending_head_ + 1) % cap;
    --pending_count_;
    if (pending_ready_ > 0) --pending_ready_;
    ++dropped_adaptations_;
  }
  const std::size_t at = static_cast<std::size_t>((pending_head_ + pending_count_) % cap) *
                         static_cast<std::size_t>(N + M);
  for (int i = 0; i < N + M; ++i)
    pending_x_[at + static_cast<std::size_t>(i)] = hist_x_[slot(j - N + 1 + i)];
  ++pending_count_;
}

void IntentionPredictor::apply_pending(int steps) noexcept {
  const int N = sann_->past_points(), M = sann_->future_points();
  const long cap = p_.adaptation.pending_windows;
  for (; steps > 0 && pending_ready_ > 0; --steps) {
    const Vec3* w =
        &pending_x_[static_cast<std::size_t>(pending_head_) * static_cast<std::size_t>(N + M)];
    sann_->features(w, pending_phi_);
    sann_->adapt(pending_phi_, w[N - 1], w + N);
    pending_head_ = (pending_head_ + 1) % cap;
    --pending_count_;
    --pending_ready_;
  }
}

Status IntentionPredictor::update(const TrackerFrame& frame, PredictionOutput& out) noexcept {
  state_.started = state_.decided = state_.stopped = false;
  if (!std::isfinite(frame.stamp) || (frame.valid && !frame.position.allFinite())) {
    ++invalid_frames_;
    out = state_;
    return Status::invalid_input;
  }
  if (have_last_ && !(frame.stamp > last_stamp_ + 0.5 * p_.sample_period)) {
    ++out_of_order_frames_;  // duplicate, or older than the last accepted frame
    out = state_;
    return Status::invalid_input;
  }
  if (!frame.valid) {
    ++dropped_frames_;  // the gap is bridged (or not) when the hand is seen again
    apply_pending_at_rest();
    out = state_;
    return Status::ok;
  }
  if (have_last_) {
    // Gap length in samples, compared in double first: a stamp jump of any size (hours, or a
    // clock reset to a huge value) must reset, not overflow the integer conversion.
    const double gap = (frame.stamp - last_stamp_) / p_.sample_period;
    const long steps = gap < p_.max_fill_gap + 1.5 ? std::lround(gap) : p_.max_fill_gap + 2L;
    const long missing = steps - 1;
    if (missing > p_.max_fill_gap) {
      ++gap_resets_;
      reset();  // abandons the current movement: nothing is decided across the gap
    } else {
      const Vec3 x0 = last_x_;
      const double t0 = last_stamp_;
      for (long m = 1; m <= missing; ++m) {
        const double s = static_cast<double>(m) / static_cast<double>(steps);
        ++filled_samples_;
        process_sample(t0 + s * (frame.stamp - t0), x0 + s * (frame.position - x0), state_);
      }
    }
  }
  process_sample(frame.stamp, frame.position, state_);
  have_last_ = true;
  last_stamp_ = frame.stamp;
  last_x_ = frame.position;
  apply_pending_at_rest();
  out = state_;
  return Status::ok;
}

void IntentionPredictor::apply_pending_at_rest() noexcept {
  // Once per frame (a frame can bring filled samples too), and only in a frame that ends at rest
  // and decided nothing, so no frame pays for a decision and for deferred steps.
  if (pending_ready_ > 0 && !state_.moving && !state_.decided)
    apply_pending(p_.adaptation.steps_per_frame);
}

void IntentionPredictor::process_sample(double t, const Vec3& x, PredictionOutput& out) noexcept {
  const long k = next_index_++;
  hist_x_[slot(k)] = x;
  hist_t_[slot(k)] = t;
  const int N = sann_ ? sann_->past_points() : 0;
  const int M = sann_ ? sann_->future_points() : 0;
  if (sann_ && k - start_ + 1 >= N) {
    // The N past points are contiguous in time but maybe not in the ring: copy them.
    for (int i = 0; i < N; ++i) past_[static_cast<std::size_t>(i)] = hist_x_[slot(k - N + 1 + i)];
    sann_->features(past_.data(), hist_phi_[slot(k)]);
  }
  const SegmentEvent ev = seg_.push(k, x);
  auto adapt_at = [&](long j) {  // the prediction made at j is complete at j + M
    if (!sann_ || j - N + 1 < first_ || j - N + 1 < start_ || j + M > k) return;
    adapt_window(j);
  };
  if (ev.started) {
    first_ = std::max(ev.first_sample, start_);
    decided_ = false;
    ++out.movement;
    out.started = true;
    out.moving = true;
    out.intention = Intention::none;
    out.onset_time = hist_t_[slot(first_)];
    out.detected_onset_time = hist_t_[slot(std::max(ev.detected_sample, first_))];
    out.rms = out.final_time = out.receding = out.start_distance = 0.0;
    out.receded = out.homed = false;
    out.home_rms = 0.0;
    out.observed = out.predicted = 0;
    for (long j = first_ + N - 1; j <= k - M; ++j) adapt_at(j);  // catch up (table 5.1)
    finish_rest();
  } else if (out.moving) {
    adapt_at(k - M);
  }
  if (out.moving && !decided_ && k - first_ + 1 >= p_.observed_points) decide(out);
  if (ev.stopped && out.moving) {
    out.moving = false;
    out.stopped = true;
    if (!decided_ && k - first_ + 1 >= p_.min_points) decide(out);
    pending_ready_ = pending_count_;  // the movement's steps may now be applied
    rest_n_ = 0;                      // a new rest begins
  }
  if (!out.moving) {
    if (rest_n_ == 0) {
      rest_sum_.setZero();
      rest_first_ = k;
      rest_t0_ = t;
    }
    rest_sum_ += x;
    ++rest_n_;
  }
}

void IntentionPredictor::decide(PredictionOutput& out) noexcept {
  const long k = next_index_ - 1;
  const int n_obs = static_cast<int>(std::min<long>(k - first_ + 1, p_.observed_points));
  const long last = first_ + n_obs - 1;
  int n = 0;
  for (long j = first_; j <= last; ++j, ++n) {
    fit_t_[static_cast<std::size_t>(n)] = hist_t_[slot(j)];
    fit_x_[static_cast<std::size_t>(n)] = hist_x_[slot(j)];
  }
  int n_pred = 0;
  if (sann_ && p_.predicted_points > 0 && last - sann_->past_points() + 1 >= start_) {
    sann_->predict(hist_phi_[slot(last)], hist_x_[slot(last)], future_.data());
    const double t_last = hist_t_[slot(last)];
    for (; n_pred < p_.predicted_points; ++n_pred, ++n) {
      fit_t_[static_cast<std::size_t>(n)] = t_last + (n_pred + 1) * p_.sample_period;
      fit_x_[static_cast<std::size_t>(n)] = future_[static_cast<std::size_t>(n_pred)];
    }
  }
  fit_n_ = n;
  fit_xi_ = hist_x_[slot(first_)];
  fit_ti_ = hist_t_[slot(first_)];
  last_fit_ = fit_minimum_jerk(fit_t_.data(), fit_x_.data(), n, fit_xi_, fit_ti_, robot_, p_.fit);
  decided_ = true;
  out.decided = true;
  out.decision_time = hist_t_[slot(k)];
  out.observed = n_obs;
  out.predicted = n_pred;
  out.rms = last_fit_.rms;
  out.final_time = last_fit_.final_time;
  // Receding: distance to where the end-effector is at each point's own time.
  const std::size_t end = static_cast<std::size_t>(n - 1);
  out.start_distance = (fit_xi_ - robot_.position(fit_ti_)).norm();
  out.receding = (fit_x_[end] - robot_.position(fit_t_[end])).norm() - out.start_distance;
  out.receded = out.homed = false;
  out.home_rms = 0.0;
  // rules_on_approach: an "approaching the robot" decision goes through the receding and home
  // rules too (a cell that pauses for it must not pause for a hand leaving the tool or going
  // home near the robot's future path).
  const bool approach = last_fit_.status != Status::invalid_input &&
                        last_fit_.rms < p_.approach_threshold;
  if (last_fit_.status == Status::invalid_input)
    out.intention = Intention::none;
  else if (approach && !p_.rules_on_approach)
    out.intention = Intention::approaching_robot;
  else if (last_fit_.rms > p_.ignore_threshold)
    out.intention = Intention::ignore;
  else if (p_.receding_rule && out.start_distance < p_.receding_start_radius &&
           out.receding > p_.receding_margin) {
    out.intention = Intention::ignore;
    out.receded = true;
  } else {
    out.intention = approach ? Intention::approaching_robot : Intention::other_object;
    Vec3 home = Vec3::Zero();
    if (p_.home_rule && rest_places_.home(home) &&
        (fit_xi_ - home).norm() > p_.rest_places.radius) {
      home_target_.set(home);
      const MinJerkFit h =
          fit_minimum_jerk(fit_t_.data(), fit_x_.data(), n, fit_xi_, fit_ti_, home_target_, p_.fit);
      if (h.status != Status::invalid_input) {
        out.home_rms = h.rms;
        // A home near where the tool will be when the hand gets there is no way out of its path.
        const bool clear = (home - robot_.position(h.final_time)).norm() > p_.home_clearance;
        if (h.rms < p_.home_threshold && clear) {
          out.intention = Intention::ignore;
          out.homed = true;
        }
      }
    }
  }
}

}  // namespace tandem::prediction
