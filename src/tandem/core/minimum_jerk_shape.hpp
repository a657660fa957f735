#pragma once
/// The minimum-jerk profile (Flash & Hogan 1985; thesis eq. 5.5 with the sign fixed): the share
/// s(u) = 10u³ − 15u⁴ + 6u⁵ of a point-to-point movement done at normalised time u, clamped to
/// [0, 1]. Used by the simulated people, the demonstrations and the prediction model.

#include <algorithm>

namespace tandem {

inline double minimum_jerk_shape(double u) noexcept {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

}  // namespace tandem
