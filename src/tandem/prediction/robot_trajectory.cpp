#include "tandem/prediction/robot_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tandem::prediction {

SampledTrajectory::SampledTrajectory(std::vector<double> times, std::vector<Vec3> points,
                                     bool periodic)
    : t_(std::move(times)), p_(std::move(points)), periodic_(periodic) {
  if (t_.size() < 2 || t_.size() != p_.size())
    throw ConfigError("SampledTrajectory", "samples", std::to_string(t_.size()),
                      "at least 2 samples, as many times as points");
  for (std::size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i]) || !p_[i].allFinite())
      throw ConfigError("SampledTrajectory", "sample " + std::to_string(i), "non-finite",
                        "finite times and positions");
    if (i > 0 && !(t_[i] > t_[i - 1]))
      throw ConfigError("SampledTrajectory", "times[" + std::to_string(i) + "]",
                        std::to_string(t_[i]), "strictly increasing times");
  }
}

Vec3 SampledTrajectory::position(double t) const noexcept {
  const double t0 = t_.front(), t1 = t_.back();
  if (!std::isfinite(t)) return p_.front();
  if (periodic_) {
    const double T = t1 - t0;
    t = t0 + std::fmod(std::fmod(t - t0, T) + T, T);
  }
  if (t <= t0) return p_.front();
  if (t >= t1) return p_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin());  // t_[i-1] <= t < t_[i]
  const double s = (t - t_[i - 1]) / (t_[i] - t_[i - 1]);
  return p_[i - 1] + s * (p_[i] - p_[i - 1]);
}

EllipsePath::EllipsePath(const EllipsePathParams& p) : p_(p) {
  validate_params(p_, "EllipsePathParams");
}

Vec3 EllipsePath::position(double t) const noexcept {
  const double w = 2.0 * M_PI / p_.period;
  const double a = w * t + p_.phase;
  return p_.centre +
         Vec3(p_.radius_x * std::cos(a), p_.radius_y * std::sin(a), p_.height * std::sin(2.0 * a));
}

}  // namespace tandem::prediction
