#include "tandem/scheduling/oe_dtw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace tandem::scheduling {

OeDtw::OeDtw(std::vector<Vec3> reference, std::vector<double> times, const OeDtwParams& p)
    : ref_(std::move(reference)), times_(std::move(times)), p_(p) {
  validate_params(p_, "OeDtwParams");
  if (!(p_.min_rate <= p_.max_rate))
    throw ConfigError("OeDtwParams", "min_rate", fmt::format("{}", p_.min_rate),
                      "min_rate <= max_rate");
  if (ref_.empty() || ref_.size() != times_.size())
    throw ConfigError("OeDtw", "reference",
                      fmt::format("{} samples, {} times", ref_.size(), times_.size()),
                      "a non-empty reference with one time stamp per sample");
  for (std::size_t j = 0; j < ref_.size(); ++j) {
    if (!ref_[j].allFinite() || !std::isfinite(times_[j]) ||
        (j > 0 && !(times_[j] > times_[j - 1])))
      throw ConfigError("OeDtw", fmt::format("reference[{}]", j), fmt::format("{}", times_[j]),
                        "finite samples with strictly increasing time stamps");
  }
  col_.assign(ref_.size(), 0.0);
  prev_.assign(ref_.size(), 0.0);
}

void OeDtw::reset() noexcept {
  n_ = 0;
  last_ = OeDtwEstimate{};
}

Status OeDtw::update(const Vec3& q, double elapsed, OeDtwEstimate& out) noexcept {
  if (!q.allFinite() || !std::isfinite(elapsed)) {
    out = last_;
    return Status::invalid_input;
  }
  const std::size_t m = ref_.size();
  std::swap(col_, prev_);  // swaps buffers, no allocation
  if (n_ == 0) {
    col_[0] = 2.0 * (q - ref_[0]).norm();
    for (std::size_t j = 1; j < m; ++j) col_[j] = col_[j - 1] + (q - ref_[j]).norm();
  } else {
    col_[0] = prev_[0] + (q - ref_[0]).norm();
    for (std::size_t j = 1; j < m; ++j) {
      const double d = (q - ref_[j]).norm();
      col_[j] = std::min({prev_[j] + d, prev_[j - 1] + 2.0 * d, col_[j - 1] + d});
    }
  }
  ++n_;
  // Open end: best normalised cost over the reference (1-based n + j = n_ + j + 1).
  std::size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < m; ++j) {
    const double c = col_[j] / static_cast<double>(n_ + static_cast<int>(j) + 1);
    if (c < best_cost) best_cost = c, best = j;
  }
  OeDtwEstimate e;
  e.match = static_cast<int>(best);
  e.cost = best_cost;
  const double total = times_.back() - times_.front();
  const double done = times_[best] - times_.front();
  e.progress = total > 0.0 ? done / total : 1.0;
  e.remaining_nominal = total - done;
  const double rate = done > 0.0 ? std::clamp(elapsed / done, p_.min_rate, p_.max_rate) : 1.0;
  e.remaining = e.remaining_nominal * rate;
  last_ = e;
  out = e;
  return Status::ok;
}

}  // namespace tandem::scheduling
