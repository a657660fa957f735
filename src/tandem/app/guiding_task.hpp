#pragma once
/// What the simulated operator is trying to do while guiding the robot by hand (thesis ch. 3
/// experiments): the hand-intent trajectory, paced by the person.
///
/// Tasks (world frame; the paths are those of the TCP, relative to its start position; the hand
/// intent is the TCP target plus the constant TCP-to-handle offset, as guidance here keeps the
/// tool's orientation):
///  - `push`: back and forth along one axis, A sin(2π f t) (sec. 3.5.3's one-DOF tests);
///  - `brushing`: fast strokes back and forth (world y, ±L/2 around the start) on a horizontal
///    plane, stepping towards the robot (−x) after each stroke (sec. 3.5.2, the brushing task);
///  - `laser_tracking`: bring the handle from its start to a path drawn on a sphere as fast as
///    possible, then follow the path to its end and back (sec. 3.5.1). The path is a circular
///    arc on the sphere; the operator holds the TCP `standoff` outside the surface.
///
/// Pacing: the person does not walk away from the robot. The task clock τ runs at
/// dτ/dt = 1 / (1 + (e / pacing_lag)²), e the distance of the handle from the intent, so a
/// sluggish or oscillating robot slows the person down, which is what completion time
/// measures. `push` is not paced (a fixed rhythm, as an experimenter imposes).

#include <string>

#include "tandem/app/intent_wander.hpp"
#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"

namespace tandem::app {

struct GuidingTaskParams {
  std::string task = "push";  ///< push | brushing | laser_tracking
  double start_time = 0.5;    ///< s: the hand starts moving (grasping from 0.2 s)
  double pacing_lag = 0.03;   ///< m: lag at which the person slows to half pace
  /// m: the person's own imprecision, a slow wander of the intent (intent_wander.hpp: 0.2-1.1 Hz,
  /// random phases from `wander_seed`) of this amplitude on each axis, from start_time on.
  double intent_wander = 0.0;
  int wander_seed = 1;
  // push
  Vec3 push_axis{1, 0, 0};      ///< world direction, normalised on use
  double push_amplitude = 0.08; ///< m
  double push_frequency = 0.5;  ///< Hz
  // brushing
  double stroke_length = 0.30;  ///< m along world y
  double stroke_time = 0.6;     ///< s per stroke (minimum jerk: peak speed 1.875 L / T)
  double stroke_step = 0.04;    ///< m towards the robot (−x) between strokes
  int strokes = 8;
  // laser tracking
  Vec3 sphere_offset{0.25, 0.0, -0.25};  ///< m: sphere centre from the start TCP position
  double sphere_radius = 0.15;           ///< m
  double standoff = 0.03;                ///< m: TCP held outside the surface
  double arc_angle = 1.2;                ///< rad: angle the drawn arc spans on the sphere
  double approach_time = 0.8;            ///< s to bring the handle to the path start
  double path_time = 3.0;                ///< s for the path one way (minimum jerk)

  template <class V>
  void visit(V& v) {
    v("task", task, {"push", "brushing", "laser_tracking"});
    v("start_time", start_time, Range::closed(0.0, 60.0), "s");
    v("pacing_lag", pacing_lag, Range::positive(), "m");
    v("intent_wander", intent_wander, Range::closed(0.0, 0.1), "m");
    v("wander_seed", wander_seed, Range::closed(0, 2147483647));
    v("push_axis", push_axis, Range::closed(-1.0, 1.0));
    v("push_amplitude", push_amplitude, Range::closed(0.0, 1.0), "m");
    v("push_frequency", push_frequency, Range::closed(0.01, 5.0), "Hz");
    v("stroke_length", stroke_length, Range::closed(0.01, 2.0), "m");
    v("stroke_time", stroke_time, Range::closed(0.1, 10.0), "s");
    v("stroke_step", stroke_step, Range::closed(0.0, 0.5), "m");
    v("strokes", strokes, Range::closed(1, 200));
    v("sphere_offset", sphere_offset, Range::closed(-2.0, 2.0), "m");
    v("sphere_radius", sphere_radius, Range::closed(0.02, 1.0), "m");
    v("standoff", standoff, Range::closed(0.0, 0.5), "m");
    v("arc_angle", arc_angle, Range::closed(0.05, 3.0), "rad");
    v("approach_time", approach_time, Range::closed(0.1, 10.0), "s");
    v("path_time", path_time, Range::closed(0.2, 60.0), "s");
  }
};

/// The intent trajectory of one task, as a function of the task clock τ (s).
class GuidingTask {
 public:
  /// `tcp_start`, `handle_start`: TCP and handle positions at t = 0 (world). Validates (a zero
  /// push axis → ConfigError).
  GuidingTask(const GuidingTaskParams& p, const Vec3& tcp_start, const Vec3& handle_start);
  /// Hand intent (world, m) and its rate d/dτ (m per task second) at task time τ ≥ 0.
  Vec3 position(double tau) const noexcept {
    return tcp_target(tau) + handle_offset_ + wander_.at(tau - p_.start_time);
  }
  Vec3 rate(double tau) const noexcept;
  /// Where the task wants the TCP at task time τ (world, m).
  Vec3 tcp_target(double tau) const noexcept;
  /// Nominal task duration (τ at which the task is done); push: infinite.
  double duration() const noexcept;
  /// Advances the task clock by dt for a handle at distance `lag` (m) from the intent.
  double advance(double tau, double lag, double dt) const noexcept;
  bool paced() const noexcept { return p_.task != "push"; }
  /// laser_tracking: the drawn path on the sphere surface (world), `n` points; else empty.
  std::vector<Vec3> drawn_path(int n) const;
  /// laser_tracking: the sphere centre (world) and radius.
  Vec3 sphere_centre() const noexcept { return start_ + p_.sphere_offset; }
  Vec3 handle_offset() const noexcept { return handle_offset_; }
  double path_start_tau() const noexcept;  ///< laser_tracking: τ at which the path begins
  const GuidingTaskParams& params() const noexcept { return p_; }

 private:
  Vec3 arc_point(double u, double radius) const noexcept;  // u in [0, 1] along the arc

  GuidingTaskParams p_;
  IntentWander wander_;
  Vec3 start_;          // TCP at t = 0
  Vec3 handle_offset_;  // handle - TCP
  Vec3 axis_;
  Vec3 arc_u_, arc_v_;  // orthonormal basis of the arc's plane through the centre
};

}  // namespace tandem::app
