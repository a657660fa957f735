#pragma once
/// Safety barrier functions between robot links and the human body (thesis sec. 6.3.3-6.3.4,
/// eq. 6.8-6.16).
///
/// For a robot point x_c (on link i) and a human point x_h (on the axis of the nearest human
/// capsule), with r = x_c - x_h, rho = |r|, n = r / rho, v = ẋ_c - ẋ_h:
///
///   h    = rho - r_robot - r_human - D_s                               (eq. 6.8-6.9, see below)
///   ḣ    = nᵀ v
///   B    = -ln(h / (1 + h)) + a_E b_E ḣ² / (1 + b_E ḣ²)                (eq. 6.10)
///   Ḃ    = a_B ẍ_c + b_B                                               (eq. 6.11)
///   a_B  = 2 a_E b_E ḣ / (1 + b_E ḣ²)² nᵀ                              (eq. 6.12)
///   b_B  = -ḣ / (h (1 + h)) + 2 a_E b_E ḣ / (1 + b_E ḣ²)²
///          (-nᵀ ẍ_h + (|v|² - ḣ²) / rho)                                (eq. 6.13)
///
/// and the admissible inputs a_B ẍ_c <= γ / B - b_B (eq. 6.11). With ẍ_c = J_p,i q̈ + J̇_p,i q̇
/// (eq. 6.7) this is the QP row S_i q̈ <= γ/B_i - b_B,i - R_i q̇ with S_i = a_B J_p,i and
/// R_i q̇ = a_B J̇_p,i q̇ (eq. 6.14-6.16).
///
/// A human capsule whose radius grows at a rate ṙ (a lost part guarded by its grown last state,
/// safety::LostPartGuard) adds -ṙ to ḣ: ḣ = nᵀv - ṙ, and -r̈ to ḧ (zero for the speed-only
/// growth, linear in time): ḧ = nᵀ(ẍ_c - ẍ_h) - r̈ + (|v|² - (nᵀv)²) / rho.
///
/// Inside the margin (h < min_h, where B is undefined: a person stepped in faster than the
/// robot can give way) the row is replaced by a recovery row, ḧ >= k_r (v_r - ḣ): move apart
/// at v_r. The thesis has no such row (a CBF cannot leave an unsafe state); without it the
/// robot would creep further in between fallback cycles.
///
/// Consistent distance (thesis-notes, ch. 6): eq. 6.8 subtracts the robot radius while eq.
/// 6.12-6.13 are written with |x_c - x_h| - D_s; here h subtracts both radii and every
/// derivative is of that h. x_c and x_h are material points: x_c is fixed on the link and x_h
/// on the human capsule's axis at the closest-point parameter, moving with the interpolated
/// end-point velocity and acceleration (eq. 6.22 for a rigid bone). The derivatives are exact
/// for these points (tested against finite differences); the closest pair of the next cycle
/// slides, which changes ḧ only at second order and is recomputed every cycle.
///
/// Which point on the robot (an extension of eq. 6.8, selectable): `closest` (default) takes
/// x_c as the point of the link capsule's axis closest to the human capsule, so h is the true
/// capsule-capsule clearance minus D_s and the whole link is protected; `midpoint` is the
/// thesis's x_c,i, the middle of the link, with the human point closest to it.

#include <array>
#include <string>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/safety/robot_body.hpp"

namespace tandem::safety {

/// Barrier shape and margin (defaults: thesis table 6.1).
struct BarrierParams {
  double gamma = 30.0;            ///< γ of eq. (6.11), 1/s: growth-rate bound Ḃ <= γ / B
  double a_e = 2.0;               ///< a_E of eq. (6.10), dimensionless
  double b_e = 1.0;               ///< b_E of eq. (6.10), s²/m²
  double safety_distance = 0.10;  ///< D_s of eq. (6.9), m
  /// B is undefined for h <= 0: the state has left the safe set (the person stepped into the
  /// margin), which a CBF cannot repair. Below this h (m) the row becomes a recovery row
  /// instead: ḧ >= k_r (v_r - ḣ), i.e. stop approaching (and separate at v_r) at rate k_r
  /// (B and b_B are still reported, evaluated at h = min_h).
  double min_h = 0.01;
  /// v_r, m/s. 0 (default): inside the margin the approach speed decays to zero, which q̈ = 0
  /// satisfies whenever robot and person are at rest, so the QP stays feasible there; v_r > 0
  /// backs the robot out actively, but with several links inside the margin it can make the
  /// QP infeasible and the robot stays in the fallback until the person leaves.
  double recovery_speed = 0.0;
  double recovery_gain = 10.0;  ///< k_r, 1/s

  template <class V>
  void visit(V& v) {
    v("gamma", gamma, Range::positive(), "1/s");
    v("a_e", a_e, Range::non_negative(), "");
    v("b_e", b_e, Range::positive(), "s^2/m^2");
    v("safety_distance", safety_distance, Range::non_negative(), "m");
    v("min_h", min_h, Range::open_closed(0.0, 0.1), "m");
    v("recovery_speed", recovery_speed, Range::non_negative(), "m/s");
    v("recovery_gain", recovery_gain, Range::positive(), "1/s");
  }
};

/// A robot point and a human point, base frame.
struct BarrierPoints {
  Vec3 x_c{Vec3::Zero()};   ///< robot point (m)
  Vec3 v_c{Vec3::Zero()};   ///< its velocity (m/s)
  Vec3 x_h{Vec3::Zero()};   ///< human point (m)
  Vec3 v_h{Vec3::Zero()};   ///< its velocity (m/s)
  Vec3 a_h{Vec3::Zero()};   ///< its acceleration (m/s²)
  double radius_sum = 0.0;  ///< r_robot + r_human (m)
  /// d(radius_sum)/dt (m/s): a human capsule grown at the worst-case human speed
  /// (BodyCapsule::radius_rate). ḣ = nᵀv - radius_rate.
  double radius_rate = 0.0;
  /// d(radius_rate)/dt (m/s², BodyCapsule::radius_acceleration): ḧ gets −radius_acceleration.
  double radius_acceleration = 0.0;
  /// Direction used when x_c = x_h (axes touching), e.g. CapsuleDistance::normal.
  Vec3 fallback_normal{Vec3::UnitZ()};
};

/// Barrier quantities of eq. (6.8)-(6.13) for one pair of points.
struct BarrierValue {
  double rho = 0.0;            ///< |x_c - x_h| (m)
  double h = 0.0;              ///< eq. (6.9), consistent form (m); the true value, not floored
  double h_dot = 0.0;          ///< ḣ (m/s)
  double B = 0.0;              ///< eq. (6.10), evaluated at max(h, min_h)
  Vec3 normal{Vec3::UnitZ()};  ///< n = (x_c - x_h) / rho
  Vec3 a_B{Vec3::Zero()};      ///< eq. (6.12), the row vector as a column (s/m)
  double b_B = 0.0;            ///< eq. (6.13), 1/s
  double rhs = 0.0;            ///< γ / B - b_B, 1/s
  bool floored = false;        ///< h < min_h: B, b_B evaluated at min_h; recovery row below
  /// The row on the robot point's acceleration, row_a ẍ_c <= row_rhs: eq. (6.11) (row_a = a_B,
  /// row_rhs = γ/B - b_B) when h >= min_h; the recovery row ḧ >= k_r (v_r - ḣ) otherwise
  /// (row_a = -nᵀ, row_rhs = -nᵀẍ_h + (|v|² - ḣ²)/rho - k_r (v_r - ḣ), m/s²).
  Vec3 row_a{Vec3::Zero()};
  double row_rhs = 0.0;
};

/// B(h, ḣ) of eq. (6.10) (h > 0).
double barrier_function(const BarrierParams& p, double h, double h_dot) noexcept;

/// Evaluates eq. (6.8)-(6.13) for one pair. Non-finite input gives a non-finite result (the
/// caller checks); real-time safe.
BarrierValue evaluate_barrier(const BarrierParams& p, const BarrierPoints& pts) noexcept;

/// How the barrier rows are chosen.
struct BarrierSetParams {
  BarrierParams barrier;
  /// "closest": x_c is the point of the robot capsule's axis nearest the human capsule
  /// (the capsule-capsule clearance); "midpoint": x_c,i of eq. (6.8), the link capsule's middle.
  std::string robot_point = "closest";
  /// Rows per robot capsule: the k nearest human capsules (the thesis uses 1, eq. 6.8).
  int capsules_per_link = 1;
  /// Only the 8 capsules above the pelvis (the thesis's reduction for a robot on a table).
  bool upper_body_only = false;
  /// Robot capsules on links before this one get no row (the thesis skips the first link,
  /// whose base cannot move away, sec. 6.4.5: use 1).
  int first_link = 0;
  /// false: distances and clearances only, no barrier row (the QP keeps its bounds and task:
  /// the baselines' joint mapping of the nominal motion).
  bool rows = true;
  /// false (default): a row takes the human point's estimated motion towards the robot point
  /// (nᵀv_h > 0, nᵀa_h > 0) but not away from it: the retreating normal components of v_h and
  /// a_h are set to 0 (the tangential ones kept), so the robot never follows an estimated
  /// retreat. A fused skeleton's velocity and acceleration lag and overshoot when a hand stops
  /// (measured on safety-lost-hand, seed 13: a hand holding still next to the arm, estimated
  /// retreating at 0.1-0.3 m/s and 1.3-2 m/s² along n; the robot followed it in at 0.14 m/s for
  /// 0.4 s, through the whole margin). true: eq. 6.11-6.13 with the estimate as it is (the
  /// derivatives are then exact for the estimated motion; the finite-difference tests use it).
  bool credit_human_retreat = false;

  template <class V>
  void visit(V& v) {
    v.section("barrier", barrier);
    v("robot_point", robot_point, {"closest", "midpoint"});
    v("capsules_per_link", capsules_per_link, Range::closed(1, model::kBodyParts));
    v("upper_body_only", upper_body_only);
    v("first_link", first_link, Range::closed(0, kMaxJoints - 1));
    v("rows", rows);
    v("credit_human_retreat", credit_human_retreat);
  }
};

/// One barrier row: a robot capsule against one human capsule.
struct BarrierRow {
  int body = -1;            ///< robot capsule index (RobotBody::capsule)
  int link = -1;            ///< its link
  int human_part = -1;      ///< model::BodyPart index
  double clearance = 0.0;   ///< capsule-capsule surface distance of this pair (m)
  double t_human = 0.0;     ///< closest-point parameter on the human capsule's axis
  BarrierPoints points;     ///< x_c, x_h and their motion
  BarrierValue value;       ///< eq. (6.9)-(6.13)
  Jacobian3 Jp;             ///< J_p,i at x_c (3 x dof)
  Vec3 bias{Vec3::Zero()};  ///< J̇_p,i q̇ at x_c (m/s²)
  JointVec S;               ///< S_i of eq. (6.16) as a column (dof): J_p,iᵀ row_a
  double bound = 0.0;       ///< γ/B - b_B - R_i q̇ of eq. (6.17) (row_rhs - row_a J̇_p,i q̇)
};

/// Per robot capsule, its nearest human capsule(s) and the barrier rows (eq. 6.8-6.16).
class BarrierSet {
 public:
  /// Sizes the rows for `robot_capsules` robot capsules on a `dof`-joint robot. Validates the
  /// params; throws ConfigError.
  BarrierSet(const BarrierSetParams& p, int robot_capsules, int dof);

  /// Recomputes the rows from the robot (already updated at q, q̇) and a human body in the
  /// robot base frame. Unusable human capsules are skipped. ok: rows computed;
  /// invalid_input: no usable human capsule or a non-finite quantity (no rows). Real-time safe.
  Status update(const RobotBody& robot, const model::HumanBody& human) noexcept;

  /// No rows, clearances +inf (no human).
  void clear() noexcept;

  /// D_s per human part (m), in place of BarrierParams::safety_distance, for the next updates:
  /// a hand-over lets the hand come to the gripper (a small D_s, or kNoRow: no row at all,
  /// the part still in the clearances) while the head and torso keep theirs. A negative or
  /// non-finite value is kNoRow. The rows go to the nearest parts by h (clearance − D_s).
  /// Real-time safe.
  static constexpr double kNoRow = -1.0;
  void set_part_safety_distances(const std::array<double, model::kBodyParts>& d) noexcept;
  /// Every part back to BarrierParams::safety_distance.
  void reset_part_safety_distances() noexcept;
  double part_safety_distance(int part) const noexcept {
    return part_distance_[static_cast<std::size_t>(part)];
  }

  int rows() const noexcept { return rows_; }
  const BarrierRow& row(int k) const noexcept { return rows_buf_[static_cast<std::size_t>(k)]; }
  /// Smallest capsule-capsule surface distance of robot capsule k to any usable human capsule
  /// (m; +inf when none), whatever the rows.
  double clearance(int k) const noexcept { return clearance_[static_cast<std::size_t>(k)]; }
  /// Human part nearest robot capsule k (-1 when none).
  int nearest_part(int k) const noexcept { return nearest_[static_cast<std::size_t>(k)]; }
  /// Smallest clearance over all robot capsules (m; +inf when none).
  double min_clearance() const noexcept { return min_clearance_; }
  const BarrierSetParams& params() const noexcept { return p_; }

 private:
  BarrierSetParams p_;
  bool midpoint_;
  int capsules_;
  int dof_;
  int rows_ = 0;
  double min_clearance_ = 0.0;
  std::vector<BarrierRow> rows_buf_;
  std::array<double, model::kBodyParts> part_distance_{};  // m; kNoRow: no row
  std::vector<double> clearance_;
  std::vector<int> nearest_;
};

}  // namespace tandem::safety
