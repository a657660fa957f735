#include "tandem/safety/lost_part_guard.hpp"

#include <cmath>

namespace tandem::safety {

LostPartGuard::LostPartGuard(const LostPartParams& p) : p_(p) {
  validate_params(p_, "LostPartParams");
  reset();
}

void LostPartGuard::reset() noexcept {
  anchor_.fill(model::BodyCapsule{});
  measured_at_.fill(0.0);
  has_anchor_.fill(false);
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
      o = s;
      o.guarded = false;
      o.radius_rate = 0.0;
      anchor_[i] = s;
      measured_at_[i] = t - s.age;
      has_anchor_[i] = true;
      ++usable;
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
