#include "tandem/safety/lost_part_guard.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "tandem/core/numbers.hpp"

namespace tandem::safety {

Ball closest_ball_of_lens(const Vec3& c1, double r1, const Vec3& c2, double r2) noexcept {
  const Vec3 axis = c2 - c1;
  const double d = axis.norm();
  if (d <= 1e-12 * (1.0 + r1 + r2)) return r1 <= r2 ? Ball{c1, r1} : Ball{c2, r2};  // concentric
  if (d >= r1 + r2) return Ball{c1, r1};  // outside the precondition: the first ball
  // Plane of the circle where the spheres meet, at x from c1 along the axis.
  const double x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  if (x <= 0.0) return Ball{c1, r1};  // the lens holds ball 1's great circle
  if (x >= d) return Ball{c2, r2};    // ... or ball 2's
  // Both caps are lower than the circle's radius, so the circle's ball holds them.
  return Ball{c1 + (x / d) * axis, std::sqrt(std::max(0.0, r1 * r1 - x * x))};
}

namespace {

/// Where a lost end point can be `age` s after its last measurement and `since` s after its
/// anchor (position p, fused velocity v): the lens of the speed ball and the extrapolation's.
Ball reachable_ball(const LostPartParams& p, const Vec3& at, const Vec3& v, double age,
                    double since) noexcept {
  const double speed = v.norm();
  const Vec3 v_c = speed > p.max_human_speed ? Vec3(v * (p.max_human_speed / speed)) : v;
  return closest_ball_of_lens(at, p.max_human_speed * age, at + v_c * since,
                              p.velocity_error * age + 0.5 * p.max_human_acceleration * age * age);
}

/// The chain ball of a hidden end point (file comment): around the nearest fresh joint up the
/// tree from `joint`, `tau` s from now along that joint's fused motion, radius the bones between
/// (each with its margin). False when no joint up the tree is fresh.
bool chain_ball(int joint, const std::array<int, model::kSkeletonJoints>& parent,
                const std::array<double, model::kSkeletonJoints>& bone,
                const std::array<bool, model::kSkeletonJoints>& fresh,
                const std::array<Vec3, model::kSkeletonJoints>& p,
                const std::array<Vec3, model::kSkeletonJoints>& v,
                const std::array<Vec3, model::kSkeletonJoints>& a, double tau, Ball& out) noexcept {
  double length = 0.0;
  int j = joint;
  while (j >= 0 && !fresh[static_cast<std::size_t>(j)]) {
    length += bone[static_cast<std::size_t>(j)];
    j = parent[static_cast<std::size_t>(j)];
  }
  if (j < 0) return false;
  const auto k = static_cast<std::size_t>(j);
  out = Ball{p[k] + tau * v[k] + 0.5 * tau * tau * a[k], length};
  return true;
}

}  // namespace

void LostPartGuard::set_bone_lengths(const std::array<double, model::kBones.size()>& lengths) {
  parent_.fill(-1);
  bone_to_parent_.fill(0.0);
  for (std::size_t b = 0; b < model::kBones.size(); ++b) {
    if (!(std::isfinite(lengths[b]) && lengths[b] > 0.0)) {
      throw ConfigError("LostPartGuard", fmt::format("bone_lengths[{}]", b),
                        fmt::format("{}", lengths[b]), "a finite length > 0 m");
    }
    const auto to = static_cast<std::size_t>(model::index(model::kBones[b].to));
    parent_[to] = model::index(model::kBones[b].from);
    bone_to_parent_[to] = lengths[b] + p_.chain.length_margin;
  }
  has_bones_ = true;
}

LostPartGuard::LostPartGuard(const LostPartParams& p) : p_(p) {
  validate_params(p_, "LostPartParams");
  reset();
}

void LostPartGuard::reset() noexcept {
  anchor_.fill(model::BodyCapsule{});
  measured_at_.fill(0.0);
  anchored_at_.fill(0.0);
  velocity_trusted_.fill(false);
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
  // Carry lost parts on only while the person is otherwise tracked: with every part lost (the
  // cameras lost the person; the fusion will declare it unknown) the speed balls, which hold
  // the carried-on ones, do not push the robot along a stale motion before the stop.
  bool any_fresh = false;
  for (const auto& c : seen.parts) any_fresh = any_fresh || (c.usable && c.age <= p_.stale_age);
  // The joints seen fresh this update, where the chain bound starts.
  const bool chain = p_.chain.enabled && has_bones_ && any_fresh;
  if (chain) {
    joint_fresh_.fill(false);
    for (std::size_t i = 0; i < seen.parts.size(); ++i) {
      const model::BodyCapsule& s = seen.parts[i];
      if (!(s.usable && s.age <= p_.stale_age)) continue;
      const auto ja = static_cast<std::size_t>(model::index(model::kBodyPartJoints[i].from));
      const auto jb = static_cast<std::size_t>(model::index(model::kBodyPartJoints[i].to));
      joint_fresh_[ja] = joint_fresh_[jb] = true;
      joint_p_[ja] = s.capsule.a;
      joint_v_[ja] = s.velocity_a;
      joint_a_[ja] = s.acceleration_a;
      joint_p_[jb] = s.capsule.b;
      joint_v_[jb] = s.velocity_b;
      joint_a_[jb] = s.acceleration_b;
    }
  }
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
      o.radius_acceleration = 0.0;
      anchor_[i] = s;
      measured_at_[i] = t - s.age;
      anchored_at_[i] = t;
      // A settling part's velocity is the restarted filter's: not one to carry the part on.
      velocity_trusted_[i] = !(t < settle_until_[i]);
      has_anchor_[i] = true;
      ++usable;
      if (t < settle_until_[i]) {
        // Settling: where it is, but not how fast it moves (the filter restarted at rest).
        o.capsule.radius += p_.max_human_speed * s.age;
        o.velocity_a = o.velocity_b = o.acceleration_a = o.acceleration_b = Vec3::Zero();
        o.radius_rate = p_.max_human_speed;
        o.radius_acceleration = 0.0;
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
    const double age = std::max(0.0, t - measured_at_[i]);
    const model::BodyCapsule& an = anchor_[i];
    o = an;
    double growth = p_.max_human_speed * age;
    const bool carry = p_.extrapolate && velocity_trusted_[i] && any_fresh;
    const int ja = model::index(model::kBodyPartJoints[i].from);
    const int jb = model::index(model::kBodyPartJoints[i].to);
    Ball probe;
    const bool chained =
        chain && (chain_ball(ja, parent_, bone_to_parent_, joint_fresh_, joint_p_, joint_v_,
                             joint_a_, 0.0, probe) ||
                  chain_ball(jb, parent_, bone_to_parent_, joint_fresh_, joint_p_, joint_v_,
                             joint_a_, 0.0, probe));
    if (!carry && !chained) {
      // Guarded: the anchor, static, grown by v_max times the age of its data.
      o.capsule.radius = an.capsule.radius + growth;
      o.velocity_a = o.velocity_b = o.acceleration_a = o.acceleration_b = Vec3::Zero();
      o.radius_rate = p_.max_human_speed;
      o.radius_acceleration = 0.0;
    } else {
      // Guarded: the lens balls of the end points (file comment), their motion by forward
      // differences over 1 ms (the carried-on growth is convex in time: the rate errs high).
      // With the chain bound, each end point's ball is further cut by its chain ball (file
      // comment; the disjoint case, which the assumptions exclude, keeps the age ball).
      const double since = std::max(0.0, t - anchored_at_[i]);
      constexpr double dt = 1e-3;
      std::array<Ball, 3> a, b;
      auto end_ball = [&](int joint, const Vec3& at, const Vec3& v, int k) {
        const double tau = k * dt;
        const Ball aged = carry ? reachable_ball(p_, at, v, age + tau, since + tau)
                                : Ball{at, p_.max_human_speed * (age + tau)};
        Ball c;
        if (!chained || !chain_ball(joint, parent_, bone_to_parent_, joint_fresh_, joint_p_,
                                    joint_v_, joint_a_, tau, c))
          return aged;
        // An end point that is a joint seen fresh is where it is seen.
        if (joint_fresh_[static_cast<std::size_t>(joint)]) return c;
        return closest_ball_of_lens(aged.centre, aged.radius, c.centre, c.radius);
      };
      for (int k = 0; k < 3; ++k) {
        a[k] = end_ball(ja, an.capsule.a, an.velocity_a, k);
        b[k] = end_ball(jb, an.capsule.b, an.velocity_b, k);
      }
      const double g0 = std::max(a[0].radius, b[0].radius);
      const double g1 = std::max(a[1].radius, b[1].radius);
      const double g2 = std::max(a[2].radius, b[2].radius);
      growth = g0;
      o.capsule.a = a[0].centre;
      o.capsule.b = b[0].centre;
      o.capsule.radius = an.capsule.radius + g0;
      o.velocity_a = (a[1].centre - a[0].centre) / dt;
      o.velocity_b = (b[1].centre - b[0].centre) / dt;
      o.acceleration_a = (a[2].centre - 2.0 * a[1].centre + a[0].centre) / (dt * dt);
      o.acceleration_b = (b[2].centre - 2.0 * b[1].centre + b[0].centre) / (dt * dt);
      o.radius_rate = (g1 - g0) / dt;
      o.radius_acceleration = (g2 - 2.0 * g1 + g0) / (dt * dt);
    }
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
