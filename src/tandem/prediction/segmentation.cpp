#include "tandem/prediction/segmentation.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace tandem::prediction {

namespace {
estimation::SavitzkyGolayParams checked_filter(const SegmentationParams& p) {
  validate_params(p, "SegmentationParams");
  if (p.velocity_filter.derivative != 1)
    throw ConfigError("SegmentationParams", "velocity_filter.derivative",
                      std::to_string(p.velocity_filter.derivative), "1 (a velocity filter)");
  if (p.stop_speed > p.start_speed)
    throw ConfigError("SegmentationParams", "stop_speed", std::to_string(p.stop_speed),
                      "at most start_speed = " + std::to_string(p.start_speed));
  return p.velocity_filter;
}
}  // namespace

SubmovementSegmenter::SubmovementSegmenter(const SegmentationParams& p)
    : p_(p), sg_(checked_filter(p)) {
  speeds_.assign(static_cast<std::size_t>(p_.max_backtrack + 4), 0.0);
  reset();
}

void SubmovementSegmenter::reset() noexcept {
  sg_.reset();
  newest_speed_ = -1;
  oldest_speed_ = 0;
  moving_ = false;
  first_ = -1;
}

double SubmovementSegmenter::speed_at(long index) const noexcept {
  const long cap = static_cast<long>(speeds_.size());
  if (newest_speed_ < 0 || index > newest_speed_ || index < oldest_speed_ ||
      index <= newest_speed_ - cap)
    return std::numeric_limits<double>::quiet_NaN();
  return speeds_[static_cast<std::size_t>(index % cap)];
}

SegmentEvent SubmovementSegmenter::push(long index, const Vec3& x) noexcept {
  SegmentEvent ev;
  ev.speed = std::numeric_limits<double>::quiet_NaN();
  if (!sg_.push(x)) return ev;
  const long j = index - delay();  // the sample the filter output belongs to
  const double v = sg_.value().norm();
  const long cap = static_cast<long>(speeds_.size());
  if (newest_speed_ < 0) oldest_speed_ = j;
  speeds_[static_cast<std::size_t>(((j % cap) + cap) % cap)] = v;
  newest_speed_ = j;
  ev.speed = v;
  if (!moving_ && v > p_.start_speed) {
    long first = j;
    for (int b = 0; b < p_.max_backtrack; ++b) {
      const double s = speed_at(first - 1);
      if (!(s > p_.onset_speed)) break;
      --first;
    }
    moving_ = true;
    first_ = first;
    ev.started = true;
    ev.first_sample = first;
    ev.detected_sample = j;
  } else if (moving_ && v < p_.stop_speed) {
    moving_ = false;
    ev.stopped = true;
    ev.first_sample = first_;
    ev.last_sample = j;
  }
  return ev;
}

}  // namespace tandem::prediction
