#include "tandem/safety/lost_part_guard.hpp"

#include <cmath>

#include "tandem/core/numbers.hpp"

namespace tandem::safety {

LostPartGuard::LostPartGuard(const LostPartParams& p) : p_(p) {
  validate_params(p_, "LostPartParams");
  reset();
}

void LostPartGuard::reset() noexcept {
  anchor_.fill(model::BodyCapsule{});
  measured_at_.fill(0.0);
  has_anchor_.fill(false);
  was_lost_.fill(false);
  settle_until_.fill(-kInf);
  guarded_ = 0;
  growth_ = 0.0;
}

Status LostPartGuard::update(const model::HumanBody& seen, double t,
                             model::HumanBody& out) noexcept {
  out.stamp = t;
  guarded_ = 0;
  growth_ = 0.0;
  if (!std::isfinite(t)) {
    for (auto& c : out.parts) c = model::BodyCapsule{};
    return Status::invalid_input;
  }
  if (!p_.enabled) {
    out = seen;
    out.stamp = t;
    const int n = out.usable_count();
    return n == 0 ? Status::invalid_input : n == model::kBodyParts ? Status::ok : Status::limited;
  }
  bool over = false;
  int usable = 0;
  for (std::size_t i = 0; i < seen.parts.size(); ++i) {
    const model::BodyCapsule& s = seen.parts[i];
    model::BodyCapsule& o = out.parts[i];
    if (s.usable && s.age <= p_.stale_age) {  // fresh (a NaN or +inf age is never fresh)
      // Re-acquired after its joints were lost: the fusion restarted them at rest.
      if (was_lost_[i]) settle_until_[i] = t + p_.settle_time;
      was_lost_[i] = false;
      o = s;
      o.guarded = false;
      o.radius_rate = 0.0;
      anchor_[i] = s;
      measured_at_[i] = t - s.age;
      has_anchor_[i] = true;
      ++usable;
      if (t < settle_until_[i]) {
        // Settling: where it is, but not how fast it moves (the filter restarted at rest).
        o.capsule.radius += p_.max_human_speed * s.age;
        o.velocity_a = o.velocity_b = o.acceleration_a = o.acceleration_b = Vec3::Zero();
        o.radius_rate = p_.max_human_speed;
        o.guarded = true;
        ++guarded_;
      }
      continue;
    }
    if (!has_anchor_[i]) {  // never tracked: nothing to grow from
      o = model::BodyCapsule{};
      o.capsule.radius = s.capsule.radius;
      o.age = s.age;
      continue;
    }
    // Guarded: the anchor, static, grown by v_max times the age of its data.
    const double age = std::max(0.0, t - measured_at_[i]);
    const double growth = p_.max_human_speed * age;
    o = anchor_[i];
    o.capsule.radius = anchor_[i].capsule.radius + growth;
    o.velocity_a = o.velocity_b = o.acceleration_a = o.acceleration_b = Vec3::Zero();
    o.radius_rate = p_.max_human_speed;
    o.age = age;
    o.guarded = true;
    o.usable = true;
    was_lost_[i] = was_lost_[i] || !s.usable;
    ++usable;
    ++guarded_;
    growth_ = std::max(growth_, growth);
    over = over || growth > p_.max_growth;
  }
  if (over) return Status::fault;
  if (usable == 0) return Status::invalid_input;
  return usable == model::kBodyParts && guarded_ == 0 ? Status::ok : Status::limited;
}

}  // namespace tandem::safety
