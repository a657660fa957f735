#pragma once
/// The simulated robot cell on MuJoCo: a position-controlled arm (from the robot description),
/// a tool behind a 6-axis F/T sensor, and optionally the operator's hand.
///
/// What a controller may use is what a real position-controlled robot offers: it sends joint
/// position set-points (command_joint_positions) and reads joint positions (read_joint_state)
/// and the F/T sensor (read_ft). Everything else (true_*) is ground truth for logs and tests.
///
/// Time is fixed-step and deterministic for a seed. Each CellController ticks at its own
/// period, an integer multiple of the physics step, before the physics step at that time.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/model/tool_description.hpp"
#include "tandem/sim/ft_sensor.hpp"
#include "tandem/sim/operator_hand.hpp"
#include "tandem/sim/position_servo.hpp"

struct mjModel_;
struct mjData_;

namespace tandem::sim {

struct CellParams {
  double physics_dt = 0.0005;       ///< s, MuJoCo step
  double encoder_resolution = 0.0;  ///< rad, quantisation of measured joint positions (0: exact)
  int seed = 1;                     ///< seeds every random process of the cell
  ServoParams servo;
  FtSensorParams ft;
  HandParams hand;

  template <class V>
  void visit(V& v) {
    v("physics_dt", physics_dt, Range::closed(1e-5, 0.005), "s");
    v("encoder_resolution", encoder_resolution, Range::closed(0.0, 0.01), "rad");
    v("seed", seed, Range::closed(0, 2147483647));
    v.section("servo", servo);
    v.section("ft_sensor", ft);
    v.section("hand", hand);
  }
};

/// Measured state of the arm, as a real controller reports it.
struct RobotState {
  double time = 0.0;  ///< s
  JointVec q;         ///< rad (m for prismatic joints)
};

class Cell;

/// A component stepped by the cell at its own period.
class CellController {
 public:
  virtual ~CellController() = default;
  /// Period in s; must be a whole multiple of the physics step.
  virtual double period() const = 0;
  /// Called at t = k * period, before the physics step at that time.
  virtual void tick(Cell& cell) = 0;
};

class Cell {
 public:
  /// Builds the MuJoCo model from the description; throws ConfigError for bad parameters and
  /// std::runtime_error if MuJoCo rejects the generated model. `with_hand` adds the operator.
  Cell(const model::RobotDescription& robot, const std::optional<model::ToolDescription>& tool,
       const CellParams& params, bool with_hand = false, HandBehaviour hand = {});
  ~Cell();
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  /// Puts the arm at rest at q0 with the servo holding q0, the hand at the handle, t = 0.
  void reset(const JointVec& q0);

  // -------- the driver interface (what a real robot offers)
  void command_joint_positions(const JointVec& q_set) noexcept;
  RobotState read_joint_state() const noexcept;
  /// Latest F/T sample in the sensor frame (convention in ft_sensor.hpp).
  const Wrench& read_ft() const noexcept { return ft_.reading(); }

  // -------- the operator
  bool has_hand() const noexcept { return hand_ != nullptr; }
  /// Hand-intent point and velocity (world frame); ignored without a hand.
  void set_hand_intent(const Vec3& p, const Vec3& v) noexcept;
  OperatorHand* hand() noexcept { return hand_.get(); }
  const OperatorHand* hand() const noexcept { return hand_.get(); }

  // -------- stepping
  /// The controller is not owned and must outlive the cell's use of it.
  void add_controller(CellController& c);
  /// One physics step (ticking the controllers due now first). The cell's own work is
  /// real-time safe; an exception thrown by a controller's tick() propagates.
  void step();
  /// Steps until time() has advanced by `seconds` (rounded to whole steps).
  void run_for(double seconds);
  double time() const noexcept;
  double physics_dt() const noexcept { return params_.physics_dt; }
  /// s: how often the drive samples a set-point (servo.command_period).
  double servo_command_period() const noexcept { return params_.servo.command_period; }
  long steps() const noexcept { return step_count_; }

  // -------- ground truth (for logs, plots and tests; a real robot would not offer these).
  // Poses are those of the current time inside a controller tick; after step() returns,
  // MuJoCo's kinematics still describe the state before the integration.
  JointVec true_q() const noexcept;
  JointVec true_qd() const noexcept;
  JointVec applied_torque() const noexcept;
  bool servo_saturated() const noexcept { return saturated_; }
  const JointVec& servo_setpoint() const noexcept { return servo_->active_setpoint(); }
  /// Noise-free wrench through the sensor (same convention as read_ft).
  const Wrench& true_ft() const noexcept { return true_ft_; }
  Pose tcp_pose() const noexcept;        ///< world frame
  Pose flange_pose() const noexcept;     ///< world frame (the sensor body frame)
  Pose ft_sensor_pose() const noexcept;  ///< world frame
  Vec3 handle_position() const noexcept;
  /// True motion of the F/T sensor frame, in its own axes, at the instant of the latest F/T
  /// sample (the state before the last integration): linear acceleration of its origin (m/s²,
  /// without gravity), angular velocity and acceleration, and gravity. Call after step().
  void true_sensor_motion(Vec3& acceleration_S, Vec3& angular_velocity_S, Vec3& angular_acceleration_S,
                          Vec3& gravity_S) const noexcept;
  Vec3 hand_position() const noexcept;  ///< zero without a hand
  Vec3 hand_force_on_handle() const noexcept { return last_hand_.on_handle; }
  bool grasping() const noexcept { return last_hand_.grasping; }

  const model::RobotDescription& robot() const noexcept { return robot_; }
  const std::string& mjcf() const noexcept { return mjcf_; }
  const mjModel_* mj_model() const noexcept { return m_; }
  mjData_* mj_data() noexcept { return d_; }

 private:
  struct Tick {
    CellController* c;
    long every;  // physics steps
  };
  void read_true_ft() noexcept;

  model::RobotDescription robot_;
  CellParams params_;
  std::string mjcf_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  int n_ = 0;
  std::unique_ptr<PositionServo> servo_;
  FtSensor ft_;
  std::unique_ptr<OperatorHand> hand_;
  std::vector<Tick> controllers_;
  long step_count_ = 0;
  bool saturated_ = false;
  Wrench true_ft_;
  HandForces last_hand_;
  int ft_force_adr_ = 0, ft_torque_adr_ = 0;
  int tool_body_ = 0, hand_body_ = -1, sensor_site_ = 0, tcp_site_ = 0, handle_site_ = 0,
      flange_body_ = 0;
  int hand_qpos_ = 0, hand_dof_ = 0;
  std::vector<int> qpos_adr_, dof_adr_;
  JointVec torque_buf_;
};

}  // namespace tandem::sim
