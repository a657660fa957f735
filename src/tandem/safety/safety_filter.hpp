#pragma once
/// Whole-body safety filter of thesis sec. 6.3.5: the QP of eq. (6.17) over the joint
/// accelerations, one control barrier row per robot capsule (eq. 6.14-6.16), joint
/// acceleration and velocity bounds, and the fallback of sec. 6.4.5.
///
///   min_q̈  ‖W^½ (ẍ_des − J̇ q̇ − J q̈)‖² + λ ‖q̈ − q̈₀‖²,   q̈₀ = −k_null (I − J⁺J) q̇
///   s.t.   S_i q̈ ≤ γ/B_i − b_B,i − R_i q̇      (every barrier row, eq. 6.14)
///          |q̈_j| ≤ α_j,   |q̇_j + q̈_j Δt| ≤ β_j
///          −√(2 (α_j/2)(q_j − q_min,j)) ≤ q̇_j + q̈_j Δt ≤ √(2 (α_j/2)(q_max,j − q_j))
///
/// J, J̇q̇ are the tip's, over its 3 position rows (default) or all 6 (W = diag(1, 1, 1, w², w²,
/// w²), w = orientation_weight). With 6 joints and 3 rows JᵀJ is singular (thesis-notes): the
/// λ term makes the QP strictly convex, and its target q̈₀ damps the self-motion that the task
/// leaves free (k_null; projected on the task's null space so that it does not brake the task).
/// With λ = 1e-4 m²/rad² the task acceleration differs from the exact least-squares one by
/// about λ/σ² relative (σ the task Jacobian's singular values; under 1 % on the UR5 away from
/// singularities, the tests bound it).
///
/// α_j = min(α, robot acceleration limit_j), β_j = min(β, robot velocity limit_j): table 6.1's
/// β = 8 rad/s is above the UR5's 3.14 rad/s, so the robot's own limit binds. If |q̇_j| > β_j
/// already (a bad start), its velocity row is replaced by a deceleration of at least α_j/2.
/// The range rows (the robot description's joint limits, when given) keep each joint able to
/// brake at α_j/2 before its limit; the command is clamped to the range as a last guard (the
/// fallback and the stop do not see it).
///
/// Each update gives q̈ and the command of a position-controlled arm, integrated over Δt:
/// q̇_cmd = q̇ + q̈ Δt, q_cmd = q + q̇ Δt + ½ q̈ Δt². Modes:
///  - nominal (Status ok): no barrier row active (the output is the nominal motion, within the
///    bounds: the filter is minimally invasive);
///  - constrained (limited): at least one barrier row active;
///  - fallback (infeasible): the QP has no solution (or its result failed the checks): the last
///    commanded velocity is scaled by fallback_scale per fallback_period (thesis: 0.8 per 0.04
///    s cycle, i.e. 20 % per cycle; at Δt = 1 ms the same rate in time, 0.8^(1/40) per cycle),
///    until it is below stop_velocity, then zero; the QP is tried again every cycle and the
///    filter resumes as soon as it is feasible;
///  - stopping (invalid_input): the human is unknown (the caller's flag, no usable capsule,
///    non-finite human data) or the robot input is non-finite: a stop along the current path
///    (all joints scaled alike) at stop_deceleration, from the input state or, when that is
///    not finite, from the last command.
/// The output is always finite.

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/safety/barrier.hpp"
#include "tandem/safety/qp_solver.hpp"
#include "tandem/safety/robot_body.hpp"

namespace tandem::safety {

/// Largest number of robot capsules a filter reports on (links plus tool shapes).
inline constexpr int kMaxRobotCapsules = 16;

enum class SafetyMode : std::uint8_t { nominal, constrained, fallback, stopping };
std::string_view to_string(SafetyMode m) noexcept;

/// Per-joint bound min(cap, robot limit); a robot limit of 0 means "not given" (cap alone).
JointVec capped_joint_limits(const JointVec& robot_limits, double cap);

/// Parameters (defaults: thesis table 6.1 where it gives them).
struct SafetyFilterParams {
  BarrierSetParams barriers;            ///< γ, a_E, b_E, D_s and the row selection
  double max_joint_acceleration = 1.4;  ///< α, rad/s² (table 6.1 writes rad/s)
  double max_joint_velocity = 8.0;      ///< β, rad/s
  double period = 0.001;                ///< Δt, s (1 kHz; the thesis runs at 0.04 s)
  int task_rows = 3;                    ///< 3: tip position rows; 6: position and orientation
  double orientation_weight = 0.3;      ///< w, m/rad: weight of the angular rows (task_rows 6)
  double regularization = 1e-4;         ///< λ, m²/rad²: joint-acceleration regularisation
  double null_space_damping = 2.0;      ///< k_null, 1/s: q̈₀ = −k_null (I − J⁺J) q̇
  double fallback_scale = 0.8;          ///< velocity factor per fallback_period (thesis 0.8)
  double fallback_period = 0.04;        ///< s, the period the factor refers to (thesis 0.04 s)
  double stop_deceleration = 5.0;       ///< rad/s², when the human is unknown (estimate)
  double stop_velocity = 1e-3;          ///< rad/s: below this on every joint, the command is 0
  int qp_max_iterations = 200;          ///< active-set changes per QP solve
  /// 0 (default): the thesis's fallback when the QP is infeasible (velocity scaling). > 0: the
  /// QP is solved again with one slack s ≥ 0 subtracted from every barrier row's bound and w s²
  /// added to the objective (w = this, in the objective's units per row unit²): the motion that
  /// violates the barriers least within the joint bounds, instead of braking along the path.
  /// The cycle still counts as infeasible (mode fallback).
  double relaxation_weight = 0.0;

  template <class V>
  void visit(V& v) {
    v.section("barriers", barriers);
    v("max_joint_acceleration", max_joint_acceleration, Range::positive(), "rad/s^2");
    v("max_joint_velocity", max_joint_velocity, Range::positive(), "rad/s");
    v("period", period, Range::open_closed(0.0, 1.0), "s");
    v("task_rows", task_rows, Range::closed(3, 6), "");
    v("orientation_weight", orientation_weight, Range::non_negative(), "m/rad");
    v("regularization", regularization, Range::positive(), "m^2/rad^2");
    v("null_space_damping", null_space_damping, Range::non_negative(), "1/s");
    v("fallback_scale", fallback_scale, Range::closed_open(0.0, 1.0), "");
    v("fallback_period", fallback_period, Range::positive(), "s");
    v("stop_deceleration", stop_deceleration, Range::positive(), "rad/s^2");
    v("stop_velocity", stop_velocity, Range::non_negative(), "rad/s");
    v("qp_max_iterations", qp_max_iterations, Range::closed(1, 100000), "");
    v("relaxation_weight", relaxation_weight, Range::non_negative(), "");
  }
};

/// One cycle's input, robot base frame.
struct SafetyFilterInput {
  JointVec q;                  ///< joint state the command continues from (rad)
  JointVec qd;                 ///< rad/s (for a position-controlled arm: the last command)
  Vec6 xdd_des{Vec6::Zero()};  ///< nominal tip acceleration [a; alpha] (eq. 6.21)
  const model::HumanBody* human = nullptr;  ///< capsules in the base frame, with their motion
  /// The caller's verdict on the tracking: false when the skeleton is stale, lost or jumped.
  bool human_known = true;
};

/// Per robot capsule.
struct CapsuleReport {
  int link = -1;
  int human_part = -1;  ///< nearest model::BodyPart (-1: none)
  double clearance = std::numeric_limits<double>::infinity();  ///< surface distance (m)
  double h = std::numeric_limits<double>::infinity();          ///< smallest h of its rows (m)
  bool active = false;  ///< one of its barrier rows is active
};

struct SafetyFilterOutput {
  JointVec qdd;     ///< commanded joint accelerations (rad/s²)
  JointVec qd_cmd;  ///< q̇ + q̈ Δt (rad/s)
  JointVec q_cmd;   ///< q + q̇ Δt + ½ q̈ Δt² (rad)
  SafetyMode mode = SafetyMode::stopping;
  Status status = Status::invalid_input;
  int rows = 0;             ///< barrier rows in the QP
  int active_barriers = 0;  ///< of which active at the solution
  int active_bounds = 0;    ///< active acceleration/velocity bound rows
  int qp_iterations = 0;
  Status qp_status = Status::invalid_input;  ///< the QP's own status (not solved: invalid_input)
  int consecutive_infeasible = 0;            ///< fallback cycles in a row
  /// Smallest robot-human surface distance (m; +inf without a human).
  double min_clearance = std::numeric_limits<double>::infinity();
  /// ‖W^½(J q̈ + J̇ q̇ − ẍ_des)‖ over the task rows: how far the executed tip acceleration is
  /// from the nominal one (m/s²).
  double task_deviation = 0.0;
  int capsules = 0;
  std::array<CapsuleReport, kMaxRobotCapsules> capsule{};
};

/// The objective of eq. (6.17) with the regularisation, as ½ q̈ᵀ H q̈ + gᵀ q̈ (see the file
/// comment), from a RobotBody updated at (q, q̇). H is dof x dof, g dof. Real-time safe.
/// `task_error_offset` receives ẍ_des − J̇ q̇ (the task acceleration the objective asks J q̈ for).
void task_objective(const RobotBody& body, const Vec6& xdd_des, const JointVec& qd, int task_rows,
                    double orientation_weight, double regularization, double null_space_damping,
                    Eigen::MatrixXd& H, Eigen::VectorXd& g, Vec6& task_error_offset) noexcept;

class SafetyFilter {
 public:
  /// Builds the robot capsules (from the description, plus `extra`), the barrier rows and the QP
  /// workspace. Keeps a reference to `kin` (must outlive the filter, one thread). The command
  /// state starts at the robot's home at rest. Throws ConfigError.
  SafetyFilter(const SafetyFilterParams& p, const model::Kinematics& kin,
               const std::vector<RobotCapsuleSpec>& extra = {});

  /// Sets the command state (q at rest) and forgets the QP's warm start and the fallback.
  void reset(const JointVec& q);
  /// The same from a moving state (rad, rad/s): the filter taking over a robot in motion (e.g.
  /// at the end of hand guiding). A stop or fallback right after it then brakes from qd
  /// instead of commanding rest at once. ConfigError for a wrong size or a non-finite value.
  void reset(const JointVec& q, const JointVec& qd);

  /// One cycle (see the file comment). Real-time safe: no allocation, bounded time.
  Status update(const SafetyFilterInput& in, SafetyFilterOutput& out) noexcept;

  const RobotBody& robot_body() const noexcept { return body_; }
  const BarrierSet& barriers() const noexcept { return barriers_; }
  /// D_s per human part for the next cycles (BarrierSet::set_part_safety_distances; e.g. a
  /// hand-over). Real-time safe.
  void set_part_safety_distances(const std::array<double, model::kBodyParts>& d) noexcept {
    barriers_.set_part_safety_distances(d);
  }
  void reset_part_safety_distances() noexcept { barriers_.reset_part_safety_distances(); }
  const SafetyFilterParams& params() const noexcept { return p_; }
  /// Per-joint α_j and β_j in force (rad/s², rad/s).
  const JointVec& acceleration_bounds() const noexcept { return alpha_; }
  const JointVec& velocity_bounds() const noexcept { return beta_; }

 private:
  void command(const JointVec& q, const JointVec& qd, const JointVec& qdd,
               SafetyFilterOutput& out) noexcept;
  void stop(const JointVec& q, const JointVec& qd, SafetyFilterOutput& out) noexcept;
  void fallback(const JointVec& q, const JointVec& qd, SafetyFilterOutput& out) noexcept;
  void report(SafetyFilterOutput& out) const noexcept;
  bool relaxed_solve(int m, int first_bound) noexcept;

  SafetyFilterParams p_;
  int dof_;
  RobotBody body_;
  BarrierSet barriers_;
  QpSolver qp_;
  QpSolver qp_relaxed_;  // the same QP with one slack variable on the barrier rows
  Eigen::MatrixXd H2_, C2_;
  Eigen::VectorXd g2_, d2_, x2_;
  int max_rows_;
  Eigen::MatrixXd H_, C_;
  Eigen::VectorXd g_, d_, x_;
  JointVec alpha_, beta_, a_stop_;
  JointVec lower_, upper_;  ///< the robot's joint range (rad; equal: none given)
  JointVec last_q_, last_qd_;
  double fallback_factor_;
  int consecutive_infeasible_ = 0;
};

}  // namespace tandem::safety
