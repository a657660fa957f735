#include "tandem/app/coaching_paths.hpp"

#include <algorithm>
#include <cmath>

#include "tandem/core/so3.hpp"
#include "tandem/motion/path_join.hpp"

namespace tandem::app {

using interaction::CoachingReference;

CoachingReference NominalPath::at(double t) const noexcept {
  const double u = (t - lead_) / dt_;
  CoachingReference r;
  if (u <= 0.0) {
    r.pose = traj_.pose.front();
    return r;
  }
  const auto last = traj_.size() - 1;
  if (u >= static_cast<double>(last)) {
    r.pose = traj_.pose.back();
    return r;
  }
  const auto i = static_cast<std::size_t>(u);
  const double f = u - static_cast<double>(i);
  const Pose& a = traj_.pose[i];
  const Pose& b = traj_.pose[i + 1];
  r.pose.position = a.position + f * (b.position - a.position);
  r.pose.orientation = quat_slerp(a.orientation, b.orientation, f);
  r.velocity = (1 - f) * traj_.velocity[i].vector() + f * traj_.velocity[i + 1].vector();
  r.acceleration =
      (1 - f) * traj_.acceleration[i].vector() + f * traj_.acceleration[i + 1].vector();
  return r;
}

JoinedReference::JoinedReference(std::vector<Pose> poses, double t0, double dt)
    : p_(std::move(poses)), t0_(t0), dt_(dt) {
  const std::size_t n = p_.size();
  v_.assign(n, Vec6::Zero());
  a_.assign(n, Vec6::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(n - 1, i + 1);
    const double h = dt_ * static_cast<double>(hi - lo);
    v_[i].head<3>() = (p_[hi].position - p_[lo].position) / h;
    v_[i].tail<3>() = angular_velocity_between(p_[lo].orientation, p_[hi].orientation, h);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(n - 1, i + 1);
    a_[i] = (v_[hi] - v_[lo]) / (dt_ * static_cast<double>(hi - lo));
  }
}

CoachingReference JoinedReference::at(double t) const noexcept {
  const double u = std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(p_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), p_.size() - 2);
  const double f = u - static_cast<double>(i);
  CoachingReference r;
  r.pose.position = p_[i].position + f * (p_[i + 1].position - p_[i].position);
  r.pose.orientation = quat_slerp(p_[i].orientation, p_[i + 1].orientation, f);
  r.velocity = (1 - f) * v_[i] + f * v_[i + 1];
  r.acceleration = (1 - f) * a_[i] + f * a_[i + 1];
  return r;
}

std::optional<CoachingJoin> join_at_release(const NominalPath& nominal, const CoachingScenario& c,
                                            double t, const Pose& release,
                                            const Pose& release_prev) {
  const double dt = c.join_period;
  const double end = nominal.end_time() + std::max(0.0, c.path.tail_time - 0.2);
  const auto n = static_cast<std::size_t>(std::floor((end - t) / dt)) + 1;
  if (n < 3) return std::nullopt;
  CoachingJoin j;
  j.t_release = t;
  j.release = release;
  j.release_prev = release_prev;
  j.corresponding = nominal.pose(t);
  for (std::size_t i = 0; i < n; ++i)
    j.retained.push_back(nominal.pose(t + dt * static_cast<double>(i)));
  motion::PathJoinParams jp = c.join;
  jp.epsilon = motion::equivalent_epsilon(c.join.epsilon, c.join_period_ref, dt);
  j.joined = motion::join_pose_path(j.retained, j.release_prev, j.release, jp);
  // Constraints of eq. 4.30 on the poses returned (positions; orientations in the release chart).
  const Quat qi = release.orientation.conjugate();
  auto coords = [&](const Pose& X) -> Vec6 {
    Vec6 v;
    v << X.position, quat_log(X.orientation * qi);
    return v;
  };
  const Vec6 y1 = coords(j.joined[0]), y2 = coords(j.joined[1]);
  const Vec6 cr_n = coords(j.release), cr_n1 = coords(j.release_prev);
  j.constraint_residual = std::max((y1 - cr_n).cwiseAbs().maxCoeff(),
                                   ((cr_n1 - cr_n) - (y1 - y2)).cwiseAbs().maxCoeff());
  auto gap = [&](std::size_t i) {
    return std::max((j.joined[i].position - j.retained[i].position).norm(),
                    orientation_error(j.retained[i].orientation, j.joined[i].orientation).norm());
  };
  std::size_t reach = n;
  for (std::size_t i = n; i-- > 0;) {
    if (gap(i) > c.join_tolerance) break;
    reach = i;
  }
  j.final_gap = gap(n - 1);
  j.reach_time = reach < n ? dt * static_cast<double>(reach) : -1.0;
  return j;
}

}  // namespace tandem::app
