#pragma once
/// Parameters of a `type: coaching` scenario (thesis ch. 4, robot coaching): the taught path,
/// the operator's manual corrections, the controller, the path join (eq. 4.30), the
/// segmentation / replanning (sec. 4.5.1) and the repulsive baseline (sec. 4.6.4).

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/interaction/coaching_controller.hpp"
#include "tandem/motion/dmp_obstacle_coupling.hpp"
#include "tandem/motion/path_join.hpp"
#include "tandem/motion/trajectory_record.hpp"

namespace tandem::app {

/// The demonstration the robot was taught (by walk-through programming, ch. 2; here a smooth
/// curve), relative to the TCP at the robot's home pose, world frame:
///   p(s) = p_home + goal_offset·s + wave·sin(2π waves s),  s = 10σ³ − 15σ⁴ + 6σ⁵, σ = t / duration
///   q(s) = exp(s · [0, 0, yaw]) q_home.
/// It is encoded as one pose DMP (motion/quaternion_dmp.hpp); its rollout is the nominal path.
struct CoachingPathParams {
  Vec3 goal_offset{0.0, 0.30, 0.0};   ///< m, goal − start
  Vec3 wave{0.04, 0.0, 0.0};          ///< m, amplitude of the lateral wave per axis
  double waves = 1.0;                 ///< periods of the wave along the path
  double yaw = 0.3;                   ///< rad, rotation about world z from start to goal
  double duration = 6.0;              ///< s
  double demo_rate = 100.0;           ///< Hz, samples of the demonstration
  double lead_time = 0.3;             ///< s at rest before the path starts (the estimator settles)
  double tail_time = 1.5;             ///< s at the goal after the path

  template <class V>
  void visit(V& v) {
    v("goal_offset", goal_offset, Range::closed(-1.0, 1.0), "m");
    v("wave", wave, Range::closed(-0.3, 0.3), "m");
    v("waves", waves, Range::closed(0.0, 10.0));
    v("yaw", yaw, Range::closed(-1.5, 1.5), "rad");
    v("duration", duration, Range::closed(1.0, 120.0), "s");
    v("demo_rate", demo_rate, Range::closed(10.0, 1000.0), "Hz");
    v("lead_time", lead_time, Range::closed(0.05, 10.0), "s");
    v("tail_time", tail_time, Range::closed(0.5, 30.0), "s");
  }
};

/// One manual correction: the operator grasps at `start`, moves the handle away from where the
/// path would take it by `offset`·p(τ) (τ = (t − start)/(end − start); p rises smoothly to 1
/// over `rise_fraction`, holds, and comes back to `release_fraction` at τ = 1) and lets go at
/// `end`. The intent moves along with the nominal path (the person corrects while the robot
/// goes on).
struct CoachingCorrection {
  double start = 1.0;              ///< s (scenario time), grasp
  double end = 2.5;                ///< s, release (the hand lets go)
  Vec3 offset{0.0, 0.0, 0.08};     ///< m, world frame
  double rise_fraction = 0.35;     ///< of the correction time
  double release_fraction = 0.3;   ///< of the offset still applied when the hand lets go

  template <class V>
  void visit(V& v) {
    v("start", start, Range::non_negative(), "s");
    v("end", end, Range::positive(), "s");
    v("offset", offset, Range::closed(-0.5, 0.5), "m");
    v("rise_fraction", rise_fraction, Range::closed(0.05, 0.9));
    v("release_fraction", release_fraction, Range::closed(0.0, 1.0));
  }
};

/// Start and goal moved after the corrections (sec. 4.6.3, fig. 4.8).
struct CoachingReplanParams {
  Vec3 shift{0.0, 0.0, 0.0};  ///< m added to start and goal; zero: no replanning comparison
  double max_fixed_deviation_mm = 1.0;  ///< check: segmented replan, correction segment deviation
  double min_single_fraction = 0.5;     ///< check: single re-encoding moves it ≥ this × |shift|

  template <class V>
  void visit(V& v) {
    v("shift", shift, Range::closed(-0.5, 0.5), "m");
    v("max_fixed_deviation_mm", max_fixed_deviation_mm, Range::positive(), "mm");
    v("min_single_fraction", min_single_fraction, Range::closed(0.0, 1.0));
  }
};

/// A spherical obstacle and the repulsive DMP coupling term around it (sec. 4.6.4, fig. 4.9).
struct CoachingObstacleParams {
  bool enabled = false;
  Vec3 position{0.0, 0.0, 0.0};  ///< m, relative to the TCP at home (world axes)
  double radius = 0.03;           ///< m
  motion::ObstacleCouplingParams coupling;
  double changed_threshold = 0.005;  ///< m: a sample farther than this from the nominal path is "changed"

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("position", position, Range::closed(-1.0, 1.0), "m");
    v("radius", radius, Range::closed(0.0, 0.5), "m");
    v.section("coupling", coupling);
    v("changed_threshold", changed_threshold, Range::closed(1e-4, 0.1), "m");
  }
};

struct CoachingScenario {
  CoachingPathParams path;
  std::vector<CoachingCorrection> corrections;  ///< in time order, not overlapping
  /// m per axis: the operator's own imprecision while correcting (intent_wander.hpp), its phases
  /// from cell.seed and the correction's index: no two corrections, nor seeds, the same.
  double intent_wander = 0.003;
  interaction::CoachingControllerParams controller;
  motion::PathJoinParams join;      ///< ε of eq. 4.30 at the thesis's 0.3 s recording period
  double join_period_ref = 0.3;     ///< s: the sample spacing ε refers to (thesis: 0.3 s)
  double join_period = 0.01;        ///< s: spacing the join is computed at (ε rescaled, path_join.hpp)
  /// m: the joined path is "on the retained path" once it stays this close to it. Eq. 4.30 smooths
  /// the retained path itself (ε weighs the curvature of y_opt, not of its deviation), so on a
  /// curved path y_opt keeps a small offset (about ε Δ⁴ y⁗: 1-2 mm on the scenarios' S-bend).
  double join_tolerance = 2e-3;
  /// check: the joined path's last sample to the retained path (mm). At the end the retained path
  /// has been at rest for tail_time − 0.2 s, and what is left of the join decays by about 0.6
  /// per 0.3 s there (path_join.hpp): far below join_tolerance.
  double max_join_final_gap_mm = 2.0;
  double record_rate = 100.0;       ///< Hz, trajectory record for the segmentation
  motion::SegmentationParams segmentation;
  CoachingReplanParams replan;
  CoachingObstacleParams obstacle;
  /// Set by a caller instead of path's curve (cell_assembly: the walk-through's taught path),
  /// not read from a file: the demonstration's times (s, from 0; path.duration its last) and
  /// TCP poses (world). Empty: the curve of `path`.
  std::vector<double> demo_times;
  std::vector<Pose> demo_poses;

  CoachingScenario() {
    // The hand pushes at the handle: translation only; the orientation follows the taught one.
    controller.coaching.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
  }
  template <class V>
  void visit(V& v) {
    v.section("path", path);
    v("intent_wander", intent_wander, Range::closed(0.0, 0.05), "m");
    v.section("controller", controller);
    v.section("join", join);
    v("join_period_ref", join_period_ref, Range::closed(1e-3, 5.0), "s");
    v("join_period", join_period, Range::closed(1e-3, 1.0), "s");
    v("join_tolerance", join_tolerance, Range::closed(1e-7, 0.01), "m");
    v("max_join_final_gap_mm", max_join_final_gap_mm, Range::positive(), "mm");
    v("record_rate", record_rate, Range::closed(10.0, 1000.0), "Hz");
    v.section("segmentation", segmentation);
    v.section("replan", replan);
    v.section("obstacle", obstacle);
  }
};

/// Fills `c` from the scenario's `coaching:` map (every field optional; `corrections` a list of
/// maps). Throws ConfigError for unknown values, overlapping or unordered corrections, or a
/// correction outside the run.
void read_coaching_scenario(const ConfigNode& node, CoachingScenario& c);
/// The resolved parameters, for the run folder's config.yaml.
YAML::Node coaching_to_yaml(const CoachingScenario& c);
/// Length of the run: lead time + path duration + tail time (s).
double coaching_duration(const CoachingScenario& c) noexcept;

}  // namespace tandem::app
