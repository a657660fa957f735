#pragma once
/// Anything the simulated cameras can look at: a person whose true skeleton is known at a given
/// time. Two implementations: the scripted sim::HumanMotion (immutable, any time) and the live
/// sim::LivePerson (stepped with the cell, re-targeting online; its current step only).

#include "tandem/model/skeleton.hpp"

namespace tandem::sim {

class HumanSource {
 public:
  virtual ~HumanSource() = default;
  /// The true skeleton at time t (s): robot frame, camera = -1, every joint valid. A live
  /// source answers for t within its current step (the cameras capture between two steps).
  virtual model::SkeletonFrame skeleton(double t) const noexcept = 0;
};

}  // namespace tandem::sim
