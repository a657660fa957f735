#pragma once
/// Ground truth of the simulated cell, for metrics, plots and simulated people only: what no
/// real robot reports (true TCP pose and speed, the hand's force on the handle, servo
/// saturation, the sensor's true motion). Controllers get the robot through RobotDriver
/// (SimDriver) and never through this. Read-only; SimPerson is the people's one input.
///
/// Values are those of the current period when called from a stage (MuJoCo's kinematics of the
/// current time, before the physics step). World frame unless stated.

#include "tandem/core/types.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::runtime {

class SimProbe {
 public:
  explicit SimProbe(const sim::Cell& cell) noexcept : cell_(cell) {}
  double time() const noexcept { return cell_.time(); }  ///< s, the cell's clock
  Pose tcp_pose() const noexcept { return cell_.tcp_pose(); }
  /// rad, the joints' true positions (no encoder quantisation).
  JointVec true_q() const noexcept { return cell_.true_q(); }
  Vec3 handle_position() const noexcept { return cell_.handle_position(); }
  Vec3 hand_position() const noexcept { return cell_.hand_position(); }
  /// N, the operator's hand on the handle (of the last physics step).
  Vec3 hand_force_on_handle() const noexcept { return cell_.hand_force_on_handle(); }
  bool grasping() const noexcept { return cell_.grasping(); }
  bool has_hand() const noexcept { return cell_.has_hand(); }
  /// The operator's scripted behaviour (grasps, arm stiffness over time); has_hand() first.
  const sim::HandBehaviour& hand_behaviour() const noexcept { return cell_.hand()->behaviour(); }
  bool servo_saturated() const noexcept { return cell_.servo_saturated(); }
  const Wrench& true_ft() const noexcept { return cell_.true_ft(); }
  /// Sensor frame: linear acceleration (m/s², without gravity), angular velocity (rad/s) and
  /// acceleration (rad/s²), gravity (m/s²), at the latest F/T sample.
  void true_sensor_motion(Vec3& a_S, Vec3& w_S, Vec3& alpha_S, Vec3& g_S) const noexcept {
    cell_.true_sensor_motion(a_S, w_S, alpha_S, g_S);
  }
  const sim::Cell& cell() const noexcept { return cell_; }

 private:
  const sim::Cell& cell_;
};

/// True TCP speed, m/s: the finite difference of the true TCP position over one control
/// period, 0 on the first call. Call once per period.
class TcpSpeedMeter {
 public:
  TcpSpeedMeter(const SimProbe& probe, double period) noexcept : probe_(probe), period_(period) {}
  double update() noexcept {
    const Vec3 x = probe_.tcp_pose().position;
    const double v = have_last_ ? (x - last_).norm() / period_ : 0.0;
    last_ = x;
    have_last_ = true;
    return v;
  }

 private:
  const SimProbe& probe_;
  double period_;
  Vec3 last_{Vec3::Zero()};
  bool have_last_ = false;
};

/// A simulated person's one way into the cell: where the operator's hand wants to be.
class SimPerson {
 public:
  explicit SimPerson(sim::Cell& cell) noexcept : cell_(cell) {}
  /// Hand-intent point (m) and velocity (m/s), world frame; ignored without a hand.
  void set_hand_intent(const Vec3& p, const Vec3& v) noexcept { cell_.set_hand_intent(p, v); }

 private:
  sim::Cell& cell_;
};

}  // namespace tandem::runtime
