#pragma once
/// Joint-space playback of a taught path (walk-through programming, thesis sec. 2.3: "the robot
/// controller records all the significant poses ... and thus it will be able to interpolate
/// them and play the trajectory back").
///
/// 1. Knots: the recorded samples (1 kHz, noisy) are thinned to knots `knot_spacing` apart in
///    taught time; each interior knot is a local least-squares quadratic fit of the samples in
///    a window of that width centred on it, evaluated at its centre (Savitzky-Golay: averages
///    the noise without a plain mean's curvature bias), kept within the window's samples; the
///    first and last knots are the first and last samples exactly.
/// 2. Interpolant: per joint, a C2 cubic spline through the knots with zero velocity at both
///    ends (clamped spline; one tridiagonal solve per retiming iteration).
/// 3. Retiming: segment k lasts c_k times its taught duration, c_k = 1 / speed_scale at the
///    start; each segment whose exact maximum |q̇_i| or |q̈_i| exceeds limit_margin · limit is
///    stretched by max(v/v_lim, sqrt(a/a_lim)) (times 1.01), c is smoothed so that neighbours
///    differ by at most a factor kMaxStretchStep = 1.02 (so the playback stays close to a smooth
///    re-parametrisation of the taught spline: the geometric path is kept and the acceleration
///    caused by the changing speed, q' d²τ/dt², stays small), the spline is solved again, and
///    so on; if that has not converged after kMaxRetimeIterations, all durations are scaled by
///    the remaining ratio, which bounds velocity and acceleration exactly (uniform scaling by s
///    divides q̇ by s and q̈ by s²). The extrema are exact, not sampled: q̈ is linear on a
///    segment (extremes at the knots), q̇ quadratic (extremes at the ends or where q̈ = 0).
/// 4. Taught time: playback knot times map to taught knot times; in between, linearly.

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/motion/taught_path.hpp"

namespace tandem::motion {

struct PlaybackParams {
  double speed_scale = 1.0;    ///< (0, 1]: 1 = as fast as taught (if the limits allow)
  double knot_spacing = 0.02;  ///< s: samples are thinned to knots this far apart in taught time
  double limit_margin = 0.95;  ///< (0, 1]: use this fraction of the velocity/acceleration limits

  template <class V>
  void visit(V& v) {
    v("speed_scale", speed_scale, Range::open_closed(0.0, 1.0));
    v("knot_spacing", knot_spacing, Range::open_closed(0.0, 10.0), "s");
    v("limit_margin", limit_margin, Range::open_closed(0.0, 1.0));
  }
};

class JointPlayback {
 public:
  /// Retiming iterations before the uniform-scaling fallback.
  static constexpr int kMaxRetimeIterations = 100;

  /// Builds the knots, the clamped C2 cubic spline and its timing (see the file comment).
  /// Allocates. Throws ConfigError for an empty path, a path whose dof differs from the
  /// robot's, non-positive velocity/acceleration limits or params outside their ranges;
  /// ConfigError naming the file and line of the sample (TaughtPath::source()) if a knot lies
  /// outside the joint position limits.
  JointPlayback(const TaughtPath& path, const model::RobotDescription& robot,
                const PlaybackParams& p);

  /// s, playback duration (0 for a one-sample path).
  double duration() const noexcept { return knot_t_.back(); }
  int dof() const noexcept { return dof_; }
  /// Number of knots kept from the taught samples.
  std::size_t knots() const noexcept { return knot_t_.size(); }
  /// Stretching iterations used (kMaxRetimeIterations + 1 when the uniform fallback ran).
  int retime_iterations() const noexcept { return iterations_; }

  /// Set-point at playback time t (s, clamped to [0, duration]): position (rad), velocity
  /// (rad/s), acceleration (rad/s²) and the tool flag of the taught sample at taught_time(t)
  /// (the last sample at or before it). Real-time safe: no allocation (binary search).
  /// Returns ok; limited if t was clamped or a position was clamped to its limits (the spline
  /// can overshoot a knot that sits at a limit by a little); invalid_input for a non-finite t,
  /// with the start set-point, zero velocity and acceleration and the tool off (the caller
  /// keeps its last set-point).
  Status sample(double t, JointVec& q, JointVec& qd, JointVec& qdd, bool& tool_on) const noexcept;

  /// Largest |q̇_i| / v_limit_i and |q̈_i| / a_limit_i over the whole playback (exact extrema of
  /// the spline; at most limit_margin after retiming).
  double max_velocity_ratio() const noexcept { return max_velocity_ratio_; }
  double max_acceleration_ratio() const noexcept { return max_acceleration_ratio_; }

  /// Taught time (the clock of PathSample::t) at playback time t (clamped): monotonic,
  /// piecewise linear between knots, taught_time(0) = first sample's t.
  double taught_time(double t) const noexcept;

 private:
  struct Segment {
    JointVec a, b, c, d;  // q(s) = a + b s + c s² + d s³, s = t − knot_t_[k]
  };
  void solve_spline(const std::vector<double>& h);
  /// Per segment: max over joints of max(v/v_max, sqrt(a/a_max)) with the margin applied,
  /// and the unscaled ratios for the report.
  void segment_ratios(const std::vector<double>& h, std::vector<double>& r, double& vel_ratio,
                      double& acc_ratio) const;
  std::size_t segment_at(double t) const noexcept;

  int dof_ = 0;
  std::vector<JointVec> knot_q_;
  std::vector<double> knot_tau_;  // taught time of each knot
  std::vector<double> knot_t_;    // playback time of each knot
  std::vector<Segment> seg_;
  std::vector<double> switch_tau_;  // taught times where the tool flag changes
  std::vector<char> switch_on_;     // flag from that time on
  bool tool_start_ = false;
  JointVec lower_, upper_, v_max_, a_max_;  // a_max_, v_max_ already times the margin
  JointVec v_lim_, a_lim_;
  double max_velocity_ratio_ = 0.0, max_acceleration_ratio_ = 0.0;
  int iterations_ = 0;
};

}  // namespace tandem::motion
