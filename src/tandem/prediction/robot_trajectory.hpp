#pragma once
/// The robot's known end-effector trajectory, queried by time: the x_f(t_f) of the minimum-jerk
/// fit (thesis sec. 5.3.1, Alg. 2 line 3). Only the robot's own plan is known to the predictor;
/// other objects in the cell are not.

#include <functional>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"

namespace tandem::prediction {

/// End-effector (tool grasp point) position in the world frame W, m, at time t, s (the same
/// clock as the tracker stamps). Implementations must be real-time safe and total (finite for
/// every finite t).
class RobotTrajectory {
 public:
  virtual ~RobotTrajectory() = default;
  virtual Vec3 position(double t) const noexcept = 0;
};

/// A sampled trajectory: linear interpolation between (time, position) samples; before the
/// first and after the last sample it holds the end point, or wraps around when `periodic`
/// (period = last time − first time, the last sample then equals the first).
class SampledTrajectory final : public RobotTrajectory {
 public:
  /// Times strictly increasing, at least 2 samples, all finite; throws ConfigError otherwise.
  SampledTrajectory(std::vector<double> times, std::vector<Vec3> points, bool periodic = false);
  Vec3 position(double t) const noexcept override;

 private:
  std::vector<double> t_;
  std::vector<Vec3> p_;
  bool periodic_;
};

/// Periodic elliptical path of the end-effector in a horizontal plane, a simple stand-in for a
/// taught Cartesian cycle: p(t) = centre + (a cos ωt, b sin ωt, h sin 2ωt), ω = 2π / period.
struct EllipsePathParams {
  Vec3 centre{0.55, 0.0, 0.30};  ///< m, in W
  double radius_x = 0.12;        ///< a, m
  double radius_y = 0.18;        ///< b, m
  double height = 0.04;          ///< h, m: vertical wave
  double period = 12.0;          ///< s
  double phase = 0.0;            ///< rad, added to ωt

  template <class V>
  void visit(V& v) {
    v("centre", centre, Range::any(), "m");
    v("radius_x", radius_x, Range::non_negative(), "m");
    v("radius_y", radius_y, Range::non_negative(), "m");
    v("height", height, Range::non_negative(), "m");
    v("period", period, Range::positive(), "s");
    v("phase", phase, Range::any(), "rad");
  }
};

class EllipsePath final : public RobotTrajectory {
 public:
  explicit EllipsePath(const EllipsePathParams& p);
  Vec3 position(double t) const noexcept override;
  const EllipsePathParams& params() const noexcept { return p_; }

 private:
  EllipsePathParams p_;
};

/// A target that does not move (e.g. the hand's rest position), settable without allocation.
class FixedPoint final : public RobotTrajectory {
 public:
  explicit FixedPoint(const Vec3& p = Vec3::Zero()) : p_(p) {}
  void set(const Vec3& p) noexcept { p_ = p; }
  Vec3 position(double) const noexcept override { return p_; }

 private:
  Vec3 p_;
};

/// Adapter for any callable (e.g. a planner's interpolator). The callable must be real-time
/// safe if the predictor is used in a real-time loop.
class FunctionTrajectory final : public RobotTrajectory {
 public:
  explicit FunctionTrajectory(std::function<Vec3(double)> f) : f_(std::move(f)) {}
  Vec3 position(double t) const noexcept override { return f_(t); }

 private:
  std::function<Vec3(double)> f_;
};

}  // namespace tandem::prediction
