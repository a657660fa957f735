#include "tandem/app/guiding_task.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace tandem::app {

namespace {}  // namespace

GuidingTask::GuidingTask(const GuidingTaskParams& p, const Vec3& tcp_start,
                         const Vec3& handle_start)
    : p_(p),
      wander_(p.intent_wander, static_cast<std::uint32_t>(p.wander_seed)),
      start_(tcp_start),
      handle_offset_(handle_start - tcp_start) {
  validate_params(p_, "guiding task");
  if (p_.push_axis.norm() < 1e-9)
    throw ConfigError("guiding task", "push_axis", "[0, 0, 0]", "a non-zero direction");
  axis_ = p_.push_axis.normalized();
  // The arc is centred on the point of the sphere facing the start position and sweeps
  // sideways (horizontally), a path the TCP can follow without turning the tool.
  Vec3 toward_start = -p_.sphere_offset;
  if (toward_start.norm() < 1e-9) toward_start = Vec3::UnitZ();
  arc_u_ = toward_start.normalized();
  Vec3 side = arc_u_.cross(Vec3::UnitZ());
  if (side.norm() < 1e-6) side = arc_u_.cross(Vec3::UnitX());
  arc_v_ = side.normalized();
}

Vec3 GuidingTask::arc_point(double u, double radius) const noexcept {
  const double a = p_.arc_angle * (u - 0.5);
  return sphere_centre() + radius * (std::cos(a) * arc_u_ + std::sin(a) * arc_v_);
}

double GuidingTask::path_start_tau() const noexcept { return p_.start_time + p_.approach_time; }

double GuidingTask::duration() const noexcept {
  if (p_.task == "push") return std::numeric_limits<double>::infinity();
  if (p_.task == "brushing")
    return p_.start_time + 0.5 * p_.stroke_time + p_.strokes * p_.stroke_time +
           (p_.strokes - 1) * 0.25 * p_.stroke_time;
  return path_start_tau() + 2.0 * p_.path_time;
}

Vec3 GuidingTask::tcp_target(double tau) const noexcept {
  const double t = tau - p_.start_time;
  if (t <= 0.0) return start_;
  if (p_.task == "push") {
    // Amplitude faded in over the first period: the hand starts at rest.
    const double fade = minimum_jerk_shape(t * p_.push_frequency);
    return start_ + axis_ * fade * p_.push_amplitude *
                        std::sin(2.0 * std::numbers::pi * p_.push_frequency * t);
  }
  if (p_.task == "brushing") {
    // Strokes sideways (world y) between -L/2 and +L/2 around the start, each followed by a
    // step towards the robot (-x) taking a quarter of a stroke time; first half a stroke to -L/2.
    const double half = 0.5 * p_.stroke_time;
    const double L = p_.stroke_length;
    if (t < half) return start_ + Vec3(0.0, -0.5 * L * minimum_jerk_shape(t / half), 0.0);
    const double tt = t - half;
    const double cycle = 1.25 * p_.stroke_time;
    const int k = std::min(static_cast<int>(tt / cycle), p_.strokes - 1);
    const double tc = tt - k * cycle;
    const double y0 = (k % 2 == 0) ? -0.5 * L : 0.5 * L;
    const double sy = minimum_jerk_shape(tc / p_.stroke_time);
    const double sx = k < p_.strokes - 1
                          ? minimum_jerk_shape((tc - p_.stroke_time) / (0.25 * p_.stroke_time))
                          : 0.0;
    return start_ + Vec3(-p_.stroke_step * (k + sx), y0 - 2.0 * y0 * sy, 0.0);
  }
  // laser_tracking: approach the arc start, then along the arc and back.
  const double r = p_.sphere_radius + p_.standoff;
  if (t < p_.approach_time)
    return start_ + minimum_jerk_shape(t / p_.approach_time) * (arc_point(0.0, r) - start_);
  const double tp = t - p_.approach_time;
  const double u = tp < p_.path_time ? minimum_jerk_shape(tp / p_.path_time)
                                     : 1.0 - minimum_jerk_shape((tp - p_.path_time) / p_.path_time);
  return arc_point(u, r);
}

Vec3 GuidingTask::rate(double tau) const noexcept {
  constexpr double h =
      1e-4;  // central difference of the closed forms above: smooth everywhere used
  return (tcp_target(tau + h) - tcp_target(std::max(0.0, tau - h))) /
         (tau + h - std::max(0.0, tau - h));
}

double GuidingTask::advance(double tau, double lag, double dt) const noexcept {
  if (!paced() || !std::isfinite(lag)) return tau + dt;
  const double e = lag / p_.pacing_lag;
  return tau + dt / (1.0 + e * e);
}

std::vector<Vec3> GuidingTask::drawn_path(int n) const {
  std::vector<Vec3> out;
  if (p_.task != "laser_tracking" || n < 2) return out;
  for (int i = 0; i < n; ++i)
    out.push_back(arc_point(static_cast<double>(i) / (n - 1), p_.sphere_radius));
  return out;
}

}  // namespace tandem::app
