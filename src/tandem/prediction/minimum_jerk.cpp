#include "tandem/prediction/minimum_jerk.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tandem::prediction {

Vec3 minimum_jerk_position(const Vec3& x_i, const Vec3& x_f, double t_i, double t_f,
                           double t) noexcept {
  return x_i + (x_f - x_i) * minimum_jerk_shape((t - t_i) / (t_f - t_i));
}

double minimum_jerk_cost(const double* t, const Vec3* x, int n, const Vec3& x_i, double t_i,
                         double t_f, const RobotTrajectory& robot) noexcept {
  const Vec3 x_f = robot.position(t_f);
  const Vec3 d = x_f - x_i;
  const double inv = 1.0 / (t_f - t_i);
  double c = 0.0;
  for (int k = 0; k < n; ++k)
    c += (x_i + d * minimum_jerk_shape((t[k] - t_i) * inv) - x[k]).squaredNorm();
  return 0.5 * c;
}

void validate(const MinJerkFitParams& p) {
  validate_params(p, "MinJerkFitParams");
  if (!(p.min_duration < p.max_duration))
    throw ConfigError("MinJerkFitParams", "max_duration", std::to_string(p.max_duration),
                      "greater than min_duration = " + std::to_string(p.min_duration));
}

MinJerkFit fit_minimum_jerk(const double* t, const Vec3* x, int n, const Vec3& x_i, double t_i,
                            const RobotTrajectory& robot, const MinJerkFitParams& p) noexcept {
  MinJerkFit out;
  if (n < 1 || !std::isfinite(t_i) || !x_i.allFinite()) return out;
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(t[k]) || !x[k].allFinite()) return out;
  auto cost = [&](double tf) { return minimum_jerk_cost(t, x, n, x_i, t_i, tf, robot); };
  const double lo = t_i + p.min_duration, hi = t_i + p.max_duration;
  const int m = std::max(3, p.scan_points);
  const double step = (hi - lo) / (m - 1);
  int best = 0;
  double best_c = 0.0;
  for (int i = 0; i < m; ++i) {
    const double c = cost(lo + i * step);
    ++out.evaluations;
    if (i == 0 || c < best_c) {
      best = i;
      best_c = c;
    }
  }
  const double a = lo + std::max(0, best - 1) * step;
  const double b = lo + std::min(m - 1, best + 1) * step;
  double fx = 0.0;
  bool converged = false;
  double tf =
      brent_minimize(cost, a, b, p.tolerance, p.max_iterations, fx, out.evaluations, converged);
  if (best_c < fx) {  // the scan point itself is better (flat cost, or a bracket end)
    tf = lo + best * step;
    fx = best_c;
  }
  out.status = converged ? Status::ok : Status::not_converged;
  out.final_time = tf;
  out.final_position = robot.position(tf);
  out.cost = fx;
  out.rms = std::sqrt(2.0 * fx / n);
  return out;
}

}  // namespace tandem::prediction
