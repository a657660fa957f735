#pragma once
/// The safety scenarios' motion source: the pick-and-place path (pick_place_path.hpp) as a
/// Cartesian reference for the safety stage, advanced in nominal time τ at a rate r ≤ 1 that a
/// path-rate governor sets after the safety stage: the reference waits for a robot held back by
/// the barriers (its tip too far behind) or slowed by SSM (its speed scale).
///
/// Wiring, in the 1 kHz order: PickPlaceSource → SafetyStage → PathRateGovernor.

#include "tandem/app/pick_place_path.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/safety/cartesian_pd.hpp"

namespace tandem::app {

class PickPlaceSource : public runtime::Stage {
 public:
  /// The tip keeps `orientation` (base frame); period in s.
  PickPlaceSource(const PickPlaceParams& p, const Quat& orientation, double period)
      : path_(p), orientation_(orientation), period_(period) {}
  const char* name() const noexcept override { return "pick_place_source"; }
  /// The reference at the current τ, its velocity scaled by the current rate.
  void update(runtime::Cycle&) noexcept override {
    point_ = path_.at(tau_);
    reference_ = safety::CartesianReference{};
    reference_.pose = Pose{point_.position, orientation_};
    reference_.twist.head<3>() = rate_ * point_.velocity;
  }
  /// Sets the rate (in [0, 1]) and advances τ by one period at it.
  void advance(double rate) noexcept {
    rate_ = rate;
    tau_ += rate_ * period_;
  }

  const safety::CartesianReference& reference() const noexcept { return reference_; }
  const PathPoint& point() const noexcept { return point_; }  ///< at this period's τ
  double rate() const noexcept { return rate_; }
  double tau() const noexcept { return tau_; }  ///< s of nominal time
  double cycles() const noexcept { return tau_ / path_.cycle_time(); }
  const PickPlacePath& path() const noexcept { return path_; }

 private:
  PickPlacePath path_;
  Quat orientation_;
  double period_;
  PathPoint point_;
  safety::CartesianReference reference_;
  double tau_ = 0.0, rate_ = 1.0;
};

class SafetyStage;

/// Tip-error governor times the safety stage's speed scale (SSM; 1 for the other methods):
/// r = clamp((e_stop − e) / (e_stop − e_start), 0, 1) · scale, e the distance of the commanded
/// tip (SafetyStage::commanded_pose, before this period's command) from the reference point;
/// with a `limit` (e.g. the prediction stage's reaction rate, read each period) the rate is
/// min(r, *limit).
class PathRateGovernor : public runtime::Stage {
 public:
  /// Distances in m; not owned: source, safety.
  PathRateGovernor(PickPlaceSource& source, const SafetyStage& safety, double start, double stop,
                   const double* limit = nullptr)
      : source_(source), safety_(safety), start_(start), stop_(stop), limit_(limit) {}
  const char* name() const noexcept override { return "path_rate_governor"; }
  void update(runtime::Cycle& c) noexcept override;

 private:
  PickPlaceSource& source_;
  const SafetyStage& safety_;
  double start_, stop_;
  const double* limit_;
};

}  // namespace tandem::app
