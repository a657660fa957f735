#pragma once
/// Minimum-jerk model of a point-to-point hand movement (Flash & Hogan 1985; thesis eq. 5.5)
/// and the fit of its final time t_f to an observed partial movement (eq. 5.6), with the final
/// position tied to the robot's end-effector at t_f (sec. 5.3.1).
///
///   x(t) = x_i + (x_f − x_i)(10τ³ − 15τ⁴ + 6τ⁵),  τ = (t − t_i)/(t_f − t_i) clamped to [0, 1]
///
/// (the printed eq. 5.5 lost the minus sign of 15τ⁴; see dev-notes). Beyond t_f the hand rests
/// at x_f, before t_i at x_i.

#include "tandem/core/config.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/prediction/robot_trajectory.hpp"

namespace tandem::prediction {

/// Normalised minimum-jerk displacement s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ with τ clamped to [0, 1].
using tandem::minimum_jerk_shape;

/// Minimum-jerk position at time t (eq. 5.5), m. Needs t_f > t_i.
Vec3 minimum_jerk_position(const Vec3& x_i, const Vec3& x_f, double t_i, double t_f,
                           double t) noexcept;

/// Search range and tolerance of the t_f fit. Durations are t_f − t_i.
struct MinJerkFitParams {
  double min_duration = 0.3;  ///< s, shortest movement considered
  double max_duration = 3.0;  ///< s, longest movement considered
  /// Coarse scan points before Brent (the cost can have several minima when the target moves;
  /// Brent refines the best bracket of the scan).
  int scan_points = 24;
  double tolerance = 1e-4;  ///< s, Brent's absolute tolerance on t_f
  int max_iterations = 60;  ///< Brent iterations

  template <class V>
  void visit(V& v) {
    v("min_duration", min_duration, Range::positive(), "s");
    v("max_duration", max_duration, Range::positive(), "s");
    v("scan_points", scan_points, Range::closed(3, 1000));
    v("tolerance", tolerance, Range::positive(), "s");
    v("max_iterations", max_iterations, Range::closed(1, 1000));
  }
};

/// Result of the t_f fit.
struct MinJerkFit {
  Status status = Status::invalid_input;  ///< ok; not_converged; invalid_input (no fit made)
  double final_time = 0.0;                ///< t_f, s (same clock as the samples)
  Vec3 final_position{Vec3::Zero()};      ///< x_f = robot position at t_f, m
  double cost = 0.0;                      ///< C(t_f) of eq. 5.6, m²
  double rms = 0.0;                       ///< RMS norm error sqrt(Σ‖x_k − x̄_k‖² / n), m
  int evaluations = 0;                    ///< cost evaluations
};

/// C(t_f) = ½ Σ_k ‖x(t_k) − x̄_k‖² (eq. 5.6) for x_f = robot.position(t_f).
double minimum_jerk_cost(const double* t, const Vec3* x, int n, const Vec3& x_i, double t_i,
                         double t_f, const RobotTrajectory& robot) noexcept;

/// Fits t_f ∈ [t_i + min_duration, t_i + max_duration] by minimising eq. 5.6 over the n
/// samples (t[k], x[k]) (observed and predicted points alike): a coarse scan, then Brent's
/// method (Brent 1973, ch. 5) on the bracket around the best scan point. Allocation-free.
/// invalid_input for n < 1, non-finite samples or t_i.
MinJerkFit fit_minimum_jerk(const double* t, const Vec3* x, int n, const Vec3& x_i, double t_i,
                            const RobotTrajectory& robot, const MinJerkFitParams& p) noexcept;

/// Validates MinJerkFitParams (and min_duration < max_duration); throws ConfigError.
void validate(const MinJerkFitParams& p);

/// Brent's minimisation of a scalar function on [a, b] (golden section + parabolic steps).
/// Returns the abscissa; `fx` receives f there, `evals` is incremented per evaluation.
template <class F>
double brent_minimize(F&& f, double a, double b, double tol, int max_iter, double& fx, int& evals,
                      bool& converged) noexcept;

}  // namespace tandem::prediction

#include "tandem/prediction/minimum_jerk_inl.hpp"
