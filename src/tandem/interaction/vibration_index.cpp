#include "tandem/interaction/vibration_index.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace tandem::interaction {

VibrationIndex::VibrationIndex(const VibrationIndexParams& p) : p_(p) {
  validate_params(p_, "VibrationIndexParams");
  if (!(p_.index_low < p_.index_high))
    throw ConfigError("VibrationIndexParams", "index_low",
                      fmt::format("{:g} (index_high {:g})", p_.index_low, p_.index_high),
                      "index_low < index_high");
  size_ = std::max(3, static_cast<int>(std::lround(p_.window / p_.sample_period)));
  narrow_ = std::max(1, static_cast<int>(std::lround(p_.narrow_window / p_.sample_period)));
  if (2 * narrow_ + 1 > size_ / 2)
    throw ConfigError("VibrationIndexParams", "narrow_window", fmt::format("{:g} s", p_.narrow_window),
                      "a narrow window shorter than a quarter of the wide window");
  buffer_.assign(static_cast<std::size_t>(size_ * p_.channels), 0.0);
}

void VibrationIndex::reset() noexcept {
  std::fill(buffer_.begin(), buffer_.end(), 0.0);
  head_ = 0;
  filled_ = 0;
  index_.setZero();
  scale_.setOnes();
}

double VibrationIndex::scale_for(double index) const noexcept {
  const double u = std::clamp((index - p_.index_low) / (p_.index_high - p_.index_low), 0.0, 1.0);
  return 1.0 + (p_.max_scale - 1.0) * u;
}

double VibrationIndex::channel_index(int c) const noexcept {
  const double* ring = buffer_.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(size_);
  const int n = filled_;
  const int start = n < size_ ? 0 : head_;  // oldest sample
  const auto at = [&](int i) { return ring[(start + i) % size_]; };
  const int max_gap = static_cast<int>(std::lround(p_.max_half_period / p_.sample_period));
  int last_i = -1;
  int last_type = 0;  // +1 max, -1 min
  double last_v = 0.0;
  double sum = 0.0;
  for (int i = narrow_; i < n - narrow_; ++i) {
    const double v = at(i);
    bool is_max = true, is_min = true;
    for (int k = 1; k <= narrow_ && (is_max || is_min); ++k) {
      const double a = at(i - k), b = at(i + k);
      // Strict on the left, non-strict on the right: a plateau gives one extremum.
      is_max = is_max && v > a && v >= b;
      is_min = is_min && v < a && v <= b;
    }
    const int type = is_max ? 1 : (is_min ? -1 : 0);
    if (type == 0) continue;
    if (type == last_type) {
      // Two maxima (minima) in a row: keep the more extreme one.
      if ((type > 0 && v > last_v) || (type < 0 && v < last_v)) {
        last_v = v;
        last_i = i;
      }
      continue;
    }
    if (last_type != 0) {
      const double swing = std::abs(v - last_v);
      if (swing >= p_.min_swing && i - last_i <= max_gap) sum += swing;
    }
    last_type = type;
    last_v = v;
    last_i = i;
  }
  return sum / p_.window;
}

Status VibrationIndex::update(const Vec6& velocity, Vec6& index, Vec6& scale) noexcept {
  if (!velocity.head(p_.channels).allFinite()) {
    index = index_;
    scale = scale_;
    return Status::invalid_input;
  }
  for (int c = 0; c < p_.channels; ++c)
    buffer_[static_cast<std::size_t>(c * size_ + head_)] = velocity[c];
  head_ = (head_ + 1) % size_;
  filled_ = std::min(filled_ + 1, size_);
  for (int c = 0; c < p_.channels; ++c) {
    index_[c] = channel_index(c);
    scale_[c] = scale_for(index_[c]);
  }
  index = index_;
  scale = scale_;
  return Status::ok;
}

}  // namespace tandem::interaction
