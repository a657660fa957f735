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
/// Speeds: ISO/TS 15066:2016 (and ISO 13855) use 1.6 m/s for the hand–arm approach speed in
/// speed and separation monitoring when nothing better is known; that is the default.
///
/// A part is "fresh" when usable with data no older than `stale_age`: its capsule passes through
/// and becomes its new anchor. Older data (the fusion extrapolates a joint for up to its
/// joint_timeout before declaring it lost; a hand that stops mid-reach would be extrapolated
/// past its stop) is replaced by the grown anchor as well. A part never seen fresh has no anchor
/// and stays unusable, as before (nothing was tracked; e.g. legs hidden by the table).

#include <array>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/model/human_body.hpp"

namespace tandem::safety {

struct LostPartParams {
  /// false: the old behaviour, lost parts are dropped (for comparisons only).
  bool enabled = true;
  /// v_max, m/s: worst-case speed of a lost part (ISO/TS 15066 hand–arm speed).
  double max_human_speed = 1.6;
  /// s: data older than this is not used as tracked; the part is guarded by its grown anchor.
  /// 0.1 s is three frames of a 30 Hz camera: two cameras deliver a joint every ~17 ms, so
  /// only a real loss (occlusion, repeated rejections) gets this old.
  double stale_age = 0.1;
  /// m: largest growth; beyond it the person counts as unknown (stop). 1.2 m (0.75 s at
  /// 1.6 m/s) is about a UR5-class arm's reach (0.85 m) plus the 0.3-0.4 m from the shared
  /// workspace at the table to its base: a hand capsule grown that far covers everywhere the
  /// robot can go, so the barrier has no way left to give and a stop says so honestly. Until
  /// then the growing capsule pushes the robot away from where the hand was; a smaller limit
  /// stops it near the hand instead, and the hidden hand may reach the stopped arm
  /// (safety-lost-hand, docs/safety-barriers.md: 74.9 mm with 0.8 m, 144.1 mm with 1.2 m).
  double max_growth = 1.2;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("max_human_speed", max_human_speed, Range::open_closed(0.0, 10.0), "m/s");
    v("stale_age", stale_age, Range::closed(0.0, 10.0), "s");
    v("max_growth", max_growth, Range::open_closed(0.0, 10.0), "m");
  }
};

/// Per-part state of the guard (see the file comment). Real-time safe.
class LostPartGuard {
 public:
  /// Validates `p`; throws ConfigError.
  explicit LostPartGuard(const LostPartParams& p = {});

  /// Forgets every anchor (a new person).
  void reset() noexcept;

  /// From the body the safety layer sees at time `t` (s; seen.stamp is ignored), the body it
  /// must use: fresh parts as they are, lost or stale parts with an anchor as grown capsules
  /// (guarded = true), parts never seen fresh unusable. Returns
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
  std::array<bool, model::kBodyParts> has_anchor_{};
  int guarded_ = 0;
  double growth_ = 0.0;
};

}  // namespace tandem::safety
