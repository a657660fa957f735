#include "tandem/app/intent_wander.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace tandem::app {

IntentWander::IntentWander(double amplitude, std::uint32_t seed) : amplitude_(amplitude) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 2.0 * std::numbers::pi);
  for (double& ph : phase_) ph = u(rng);
}

Vec3 IntentWander::at(double t) const noexcept {
  if (amplitude_ <= 0.0 || t <= 0.0) return Vec3::Zero();
  const double w = 2.0 * std::numbers::pi;
  const double fade = std::min(1.0, t);  // starts from the hand at rest
  Vec3 d;
  for (int j = 0; j < 3; ++j)
    d[j] = std::sin(w * (0.2 + 0.15 * j) * t + phase_[static_cast<std::size_t>(j)]) +
           0.5 * std::sin(w * (0.7 + 0.2 * j) * t + phase_[static_cast<std::size_t>(3 + j)]);
  return fade * amplitude_ / 1.5 * d;
}

}  // namespace tandem::app
