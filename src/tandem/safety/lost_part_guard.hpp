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

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("max_human_speed", max_human_speed, Range::open_closed(0.0, 10.0), "m/s");
    v("stale_age", stale_age, Range::closed(0.0, 10.0), "s");
    v("max_growth", max_growth, Range::open_closed(0.0, 10.0), "m");
    v("settle_time", settle_time, Range::closed(0.0, 10.0), "s");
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
  std::array<bool, model::kBodyParts> has_anchor_{};
  std::array<bool, model::kBodyParts> was_lost_{};        ///< unusable since it was last fresh
  std::array<double, model::kBodyParts> settle_until_{};  ///< s, end of a re-acquired settle
  int guarded_ = 0;
  double growth_ = 0.0;
};

}  // namespace tandem::safety
