#pragma once
/// A person's own imprecision while moving a hand along a path: a slow wander of the hand intent
/// (world frame, m), per axis j two sines of 0.2 + 0.15 j Hz and 0.7 + 0.2 j Hz (the second at
/// half the amplitude) with random phases from a seed, scaled so that `amplitude` is about the
/// peak per axis (1.5 = the largest sum of the two), faded in over the first second: a person
/// does not trace a path exactly, nor the same way twice. Used by the guiding task (thesis
/// ch. 3) and the coaching operator (ch. 4).

#include <array>
#include <cstdint>

#include "tandem/core/types.hpp"

namespace tandem::app {

class IntentWander {
 public:
  /// `amplitude` m per axis (0: no wander); the phases from `seed` (same seed, same wander).
  IntentWander(double amplitude, std::uint32_t seed);
  /// The offset of the intent `t` s after the wander starts (zero for t ≤ 0). Real-time safe.
  Vec3 at(double t) const noexcept;

 private:
  double amplitude_;
  std::array<double, 6> phase_{};
};

}  // namespace tandem::app
