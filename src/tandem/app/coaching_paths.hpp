#pragma once
/// The paths the coaching program tracks (thesis ch. 4): the nominal path (the taught pose
/// DMP's rollout) and, after a release, the joined path of eq. 4.30 from the release point back
/// to the retained path. Building a join allocates: the coaching stage runs it on the worker lane.

#include <optional>
#include <vector>

#include "tandem/app/coaching_scenario.hpp"
#include "tandem/core/types.hpp"
#include "tandem/interaction/coaching_admittance.hpp"
#include "tandem/motion/quaternion_dmp.hpp"

namespace tandem::app {

/// One joined path (eq. 4.30), for plots and checks.
struct CoachingJoin {
  double t_release = 0;            ///< s
  Pose release, release_prev;      ///< y_cr[N], y_cr[N−1] (set-points, join_period apart)
  Pose corresponding;              ///< x_d(t_release) on the old path
  std::vector<Pose> joined;        ///< y_opt, samples join_period apart from t_release
  std::vector<Pose> retained;      ///< y_rtn, the same times on the old path
  double constraint_residual = 0;  ///< max over both constraints and the 6 coordinates (m, rad)
  double dense_deviation = 0;      ///< max |y_opt − dense KKT solve of eq. 4.30| (m, rad)
  double reach_time =
      -1;  ///< s after t_release from which y_opt stays within join_tolerance of y_rtn (−1: never)
  double final_gap = 0;  ///< m: |y_opt − y_rtn| at the last sample
};

/// The nominal path: the pose DMP's rollout at the control period, in scenario time (the path
/// starts after lead_time; before it the start, after it the goal, both at rest). Real-time safe.
class NominalPath {
 public:
  NominalPath(motion::PoseTrajectory traj, double lead, double dt)
      : traj_(std::move(traj)), lead_(lead), dt_(dt) {}
  interaction::CoachingReference at(double t) const noexcept;
  Pose pose(double t) const noexcept { return at(t).pose; }
  double end_time() const noexcept { return lead_ + dt_ * static_cast<double>(traj_.size() - 1); }
  const motion::PoseTrajectory& trajectory() const noexcept { return traj_; }

 private:
  motion::PoseTrajectory traj_;
  double lead_, dt_;
};

/// A joined path as a reference: samples `dt` apart from t0, velocities and accelerations by
/// central differences, linear in between. Construction allocates; at() is real-time safe.
class JoinedReference {
 public:
  JoinedReference(std::vector<Pose> poses, double t0, double dt);
  double end_time() const noexcept { return t0_ + dt_ * static_cast<double>(p_.size() - 1); }
  interaction::CoachingReference at(double t) const noexcept;

 private:
  std::vector<Pose> p_;
  std::vector<Vec6> v_, a_;
  double t0_, dt_;
};

/// Eq. 4.30 at a release at time t: from the release point `release` with the step from
/// `release_prev` (the set-point join_period earlier), to the old path from the corresponding
/// point on, join_period apart, up to the nominal path's end plus tail_time − 0.2 s; with its
/// constraint residual, reach time and final gap. Empty when released at the very end (fewer
/// than 3 samples: the old path's goal is the reference). Allocates.
std::optional<CoachingJoin> join_at_release(const NominalPath& nominal, const CoachingScenario& c,
                                            double t, const Pose& release,
                                            const Pose& release_prev);

}  // namespace tandem::app
