#pragma once
/// A lost body part stays guarded (issue 15): when a part's joints are lost (a hand hidden
/// behind the arm, in both cameras) or their data grows old, the part is not dropped from the
/// safety layer. It keeps its last fresh fused capsule, grown by the worst-case human speed
/// times the age of the data,
///
///   r(t) = r_last + v_max · age(t),    age(t) = t − t_meas,
///
/// where t_meas is when the older of its two joints was last measured (the fusion's joint age),
/// and r_last the radius the safety layer gives a tracked part (body radius + tracking margin).
/// A human point moving at most v_max cannot leave that capsule: each end point stays within
/// v_max · age of where it was, so every point of the segment between them does too (convexity).
/// The guarded capsule is static with radius_rate = v_max, so the barrier's ḣ sees its surface
/// approach at v_max (barrier.hpp). When the growth passes `max_growth` the guarded capsule no
/// longer says anything useful: the person counts as unknown (the safety layer stops the robot)
/// until the part is seen again.
///
/// Carried on, not left behind (`extrapolate`, off by default): a hand lost in the middle of a
/// reach keeps moving, and a capsule grown from where it was last seen soon contains the robot
/// and pushes it straight along the hand's path. Each end point p of the part is also in the
/// ball of its constant-velocity extrapolation,
///
///   |p(t) − (p_last + v̂ · (t − t_last))| <= e_v · age + ½ a_max · age²,
///
/// where v̂ is the part's last fused end-point velocity clamped to v_max (the true one is no
/// faster, and clamping to that ball brings v̂ no farther from it), t_last the anchor's time,
/// e_v the bound on the fused velocity's error (`velocity_error`) and a_max the bound on the
/// part's acceleration (`max_human_acceleration`). The point is in both balls, the speed one
/// and this one; the guarded end point is the smallest ball holding their intersection (a
/// lens; closest_ball_of_lens), and the capsule's radius grows by the larger end-point ball
/// (convexity again). Early on that ball is the small extrapolated one riding with the hand;
/// after about 2 (v_max − e_v) / a_max it becomes the speed ball; it is never larger than the
/// old guard and changes continuously. Its motion (the centres' velocity, the radius's first
/// and second rates) goes to the barrier (BodyCapsule::radius_rate, radius_acceleration).
///
/// A part whose anchor was taken while settling (its velocity the restarted filter's) is not
/// carried on: the speed ball only.
///
/// Assumption (what "conservative" rests on): while lost, the part's true end points move at
/// most v_max AND accelerate at most a_max, and the fused velocity at the anchor is within e_v
/// of the true one (the anchor's position error is in the tracking margin, as before). If the
/// hand can be anywhere within those bounds, it is inside the guarded capsule. A person who
/// can jerk a hand faster than a_max is guarded only by the speed ball: set `extrapolate: false`.
///
/// Speeds: ISO/TS 15066:2016 (and ISO 13855) use 1.6 m/s for the hand–arm approach speed in
/// speed and separation monitoring when nothing better is known; that is the default.
///
/// Held by the kinematic chain (`chain`, off by default; it needs the person's bone lengths):
/// a hidden joint cannot be farther from a joint still seen fresh than the bones between them
/// are long (a hidden hand is within forearm + hand length of the visible elbow). Each end
/// point's ball above is intersected with the ball around the nearest fresh joint up the
/// skeleton's tree (model::kBones), radius the sum of those bones plus `length_margin` per bone,
/// centre moving with that joint's fused motion (the lens again, closest_ball_of_lens); an end
/// point that is itself a fresh joint (the elbow of a forearm whose wrist is lost) is that
/// joint. That ball does not grow with age. Its assumption: the fused position of the fresh
/// joint is within the tracking margin of the truth (as for every tracked part) and the bones
/// are no longer than the person's measured lengths plus the margin.
///
/// A part is "fresh" when usable with data no older than `stale_age`: its capsule passes through
/// and becomes its new anchor. Older data (the fusion extrapolates a joint for up to its
/// joint_timeout before declaring it lost; a hand that stops mid-reach would be extrapolated
/// past its stop) is replaced by the grown anchor as well. A part never seen fresh has no anchor
/// and stays unusable, as before (nothing was tracked; e.g. legs hidden by the table).
///
/// Re-acquired parts settle: the fusion restarts a joint that comes back after being lost
/// (invalid) at its measurement with zero velocity, so for `settle_time` after a part whose
/// joints were lost is fresh again its velocity is not trusted (a part that was only stale keeps
/// its filter and is trusted at once): the part is its fresh capsule (grown by v_max × its small
/// data age), static, with radius_rate = v_max, i.e. the barrier assumes it approaches at the
/// worst-case speed (a hand that reappears mid-reach next to a robot that waited for it).

#include <array>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/model/human_body.hpp"

namespace tandem::safety {

/// The kinematic chain bound of a lost part (file comment).
struct LostPartChainParams {
  /// true: the chain bound. Off by default: its assumption (the fresh joint's fused position
  /// within the tracking margin) failed on the simulated people (a true hand 13 mm outside
  /// after a 10.1-10.6 s loss, person 7; up to 0.22 m in the walk-in), and with the speed ball
  /// it cut some mid-reach clearances (docs/safety-barriers.md). With `extrapolate: true` it
  /// is what keeps a hand hidden mid-reach guarded (scenarios/safety-lost-hand-mid-reach.yaml).
  bool enabled = false;
  /// m added per bone of the chain to the person's bone length (the reference lengths the
  /// fusion is given, sec. 6.4.3): the error of measuring a joint centre's distance on a person
  /// (estimate; the simulated people have exactly the reference lengths).
  double length_margin = 0.02;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("length_margin", length_margin, Range::closed(0.0, 0.5), "m");
  }
};

struct LostPartParams {
  /// false: the old behaviour, lost parts are dropped (for comparisons only).
  bool enabled = true;
  /// v_max, m/s: worst-case speed of a lost part (ISO/TS 15066 hand–arm speed).
  double max_human_speed = 1.6;
  /// s: data older than this is not used as tracked; the part is guarded by its grown anchor.
  /// 0.1 s is three frames of a 30 Hz camera: two cameras deliver a joint every ~17 ms, so
  /// only a real loss (occlusion, repeated rejections) gets this old.
  double stale_age = 0.1;
  /// m: largest growth; beyond it the person counts as unknown (stop). 3.5 m (2.2 s at
  /// 1.6 m/s) is about the size of the cell: a capsule grown that far says only "somewhere in
  /// the cell", and the stop is the last resort. Chosen on safety-lost-hand, and why not less:
  /// until the limit the growing capsule pushes the robot away from where the hand was; a stop
  /// leaves the robot where it is while the hidden hand goes on reaching. With 1.2 m (the UR5's
  /// reach plus the table to its base: the capsule then covers every place the robot can go)
  /// the hand of seed 14 came to 45.4 mm of the stopped arm; with 3.5 m the 0.5-2 s occlusions
  /// of the issue never reach the limit (docs/safety-barriers.md).
  double max_growth = 3.5;
  /// s after a lost part is fresh again during which its velocity is not trusted (see the
  /// file comment). 0.2 s: six frames of two 30 Hz cameras, the time the fusion's filter needs
  /// to pick up a 1 m/s hand after a restart at zero velocity (estimate).
  double settle_time = 0.2;
  /// true: the lost part is guarded by the lens of its speed ball and its constant-velocity
  /// extrapolation (file comment); false: the speed ball only (the static capsule grown at
  /// v_max from where it was last seen; for comparisons and for people whose acceleration is
  /// not bounded). Off by default: its assumption failed in the walk-in (the fused position
  /// lagged the truth by more than the tracking margin and the true part left the carried-on
  /// ball, docs/safety-barriers.md); the speed ball is the guard the issue specifies.
  bool extrapolate = false;
  /// a_max, m/s²: bound on a lost part's acceleration. Reaching hands: a minimum-jerk reach of
  /// distance D in T peaks at 5.77 D / T² (Flash & Hogan 1985), 3.5 m/s² for 0.6 m in 1 s; the
  /// simulated people of the safety scenarios (sim::HumanMotion) peak at 4.4 m/s² (any joint,
  /// from 8 s on, docs/safety-barriers.md). An assumption about the people, not a law: a real
  /// cell needs it measured on its people (or `extrapolate: false`).
  double max_human_acceleration = 5.0;
  /// e_v, m/s: bound on the error of the part's last fresh fused velocity (the fusion's Kalman
  /// filters lag a hand that accelerates): up to 0.51 m/s at the anchors of the simulated
  /// people (docs/safety-barriers.md), hence 0.6.
  double velocity_error = 0.6;
  /// The kinematic chain bound (file comment); needs LostPartGuard::set_bone_lengths().
  LostPartChainParams chain;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("max_human_speed", max_human_speed, Range::open_closed(0.0, 10.0), "m/s");
    v("stale_age", stale_age, Range::closed(0.0, 10.0), "s");
    v("max_growth", max_growth, Range::open_closed(0.0, 10.0), "m");
    v("settle_time", settle_time, Range::closed(0.0, 10.0), "s");
    v("extrapolate", extrapolate);
    v("max_human_acceleration", max_human_acceleration, Range::open_closed(0.0, 100.0), "m/s²");
    v("velocity_error", velocity_error, Range::closed(0.0, 10.0), "m/s");
    v.section("chain", chain);
  }
};

/// The smallest ball holding the intersection of the balls (c1, r1) and (c2, r2), which must
/// intersect (|c1 − c2| <= r1 + r2): ball 1 or 2 when the lens holds a great circle of it,
/// otherwise the ball on the circle where the two spheres meet. Continuous in its inputs.
struct Ball {
  Vec3 centre{Vec3::Zero()};  ///< m
  double radius = 0.0;        ///< m
};
Ball closest_ball_of_lens(const Vec3& c1, double r1, const Vec3& c2, double r2) noexcept;

/// Per-part state of the guard (see the file comment). Real-time safe.
class LostPartGuard {
 public:
  /// Validates `p`; throws ConfigError.
  explicit LostPartGuard(const LostPartParams& p = {});

  /// The person's bone lengths (m, model::kBones order; HumanModel::bone_length, the reference
  /// lengths the fusion is given) for the chain bound; without them there is none. Throws
  /// ConfigError on a length that is not finite and positive.
  void set_bone_lengths(const std::array<double, model::kBones.size()>& lengths);

  /// Forgets every anchor (a new person).
  void reset() noexcept;

  /// From the body the safety layer sees at time `t` (s; seen.stamp is ignored), the body it
  /// must use: fresh parts as they are, lost or stale parts with an anchor as grown capsules
  /// (guarded = true), re-acquired parts settling (guarded = true, their fresh position, the
  /// worst-case approach rate), parts never seen fresh unusable. Returns
  ///  - ok: no part guarded and every part usable;
  ///  - limited: some part guarded or unusable (the person is still known);
  ///  - fault: a guarded part's growth exceeds max_growth, the person counts as unknown;
  ///  - invalid_input: t not finite, or no part usable.
  /// Disabled: `out` = `seen` and the status of build_human_body. `out` may not alias `seen`.
  Status update(const model::HumanBody& seen, double t, model::HumanBody& out) noexcept;

  /// Parts guarded by a grown capsule at the last update.
  int guarded_parts() const noexcept { return guarded_; }
  /// Largest growth (m) among the guarded parts at the last update (0 when none).
  double max_growth() const noexcept { return growth_; }
  const LostPartParams& params() const noexcept { return p_; }

 private:
  LostPartParams p_;
  std::array<model::BodyCapsule, model::kBodyParts> anchor_{};
  std::array<double, model::kBodyParts> measured_at_{};  ///< s, t_meas of each anchor
  std::array<double, model::kBodyParts> anchored_at_{};  ///< s, time of each anchor's state
  std::array<bool, model::kBodyParts> velocity_trusted_{};  ///< anchor taken after settling
  std::array<bool, model::kBodyParts> has_anchor_{};
  std::array<bool, model::kBodyParts> was_lost_{};        ///< unusable since it was last fresh
  std::array<double, model::kBodyParts> settle_until_{};  ///< s, end of a re-acquired settle
  bool has_bones_ = false;
  /// Per skeleton joint: its parent in model::kBones (-1 for the pelvis) and the bone's length
  /// plus the chain's length margin (m).
  std::array<int, model::kSkeletonJoints> parent_{};
  std::array<double, model::kSkeletonJoints> bone_to_parent_{};
  /// Per skeleton joint, this update: seen fresh, and its fused position, velocity and
  /// acceleration (m, m/s, m/s²).
  std::array<bool, model::kSkeletonJoints> joint_fresh_{};
  std::array<Vec3, model::kSkeletonJoints> joint_p_{}, joint_v_{}, joint_a_{};
  int guarded_ = 0;
  double growth_ = 0.0;
};

}  // namespace tandem::safety
