#include "tandem/safety/barrier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_distance.hpp"

namespace tandem::safety {

namespace {
/// Below this |x_c - x_h| (m) the normal is undefined and the curvature term 1/rho is capped.
constexpr double kMinRho = 1e-9;
}  // namespace

double barrier_function(const BarrierParams& p, double h, double h_dot) noexcept {
  const double s = p.b_e * h_dot * h_dot;
  return -std::log(h / (1.0 + h)) + p.a_e * s / (1.0 + s);
}

BarrierValue evaluate_barrier(const BarrierParams& p, const BarrierPoints& pts) noexcept {
  BarrierValue out;
  const Vec3 r = pts.x_c - pts.x_h;
  out.rho = r.norm();
  out.normal = out.rho > kMinRho ? Vec3(r / out.rho) : pts.fallback_normal;
  out.h = out.rho - pts.radius_sum - p.safety_distance;
  out.floored = !(out.h >= p.min_h);
  const double h = out.floored ? p.min_h : out.h;
  const Vec3 v = pts.v_c - pts.v_h;
  const double nv = out.normal.dot(v);
  const double hd = nv - pts.radius_rate;  // a growing human capsule approaches at its rate
  out.h_dot = hd;
  const double q = 1.0 + p.b_e * hd * hd;
  out.B = -std::log(h / (1.0 + h)) + p.a_e * p.b_e * hd * hd / q;
  // dB/dḣ = 2 a_E b_E ḣ / (1 + b_E ḣ²)²; ḧ = nᵀ(ẍ_c - ẍ_h) + (|v|² - (nᵀv)²) / rho.
  const double c = 2.0 * p.a_e * p.b_e * hd / (q * q);
  out.a_B = c * out.normal;
  const double rho = std::max(out.rho, kMinRho);
  const double curvature = (v.squaredNorm() - nv * nv) / rho;
  const double hdd_drift = -out.normal.dot(pts.a_h) - pts.radius_acceleration + curvature;
  out.b_B = -hd / (h * (1.0 + h)) + c * hdd_drift;
  out.rhs = p.gamma / out.B - out.b_B;
  if (!out.floored) {
    out.row_a = out.a_B;
    out.row_rhs = out.rhs;
  } else {
    // Recovery: ḧ = nᵀ(ẍ_c - ẍ_h) + (|v|² - (nᵀv)²)/rho >= k_r (v_r - ḣ).
    out.row_a = -out.normal;
    out.row_rhs = -out.normal.dot(pts.a_h) - pts.radius_acceleration + curvature -
                  p.recovery_gain * (p.recovery_speed - hd);
  }
  return out;
}

BarrierSet::BarrierSet(const BarrierSetParams& p, int robot_capsules, int dof)
    : p_(p), midpoint_(p.robot_point == "midpoint"), capsules_(robot_capsules), dof_(dof) {
  validate_params(p_, "BarrierSetParams");
  if (robot_capsules < 0)
    throw ConfigError("BarrierSet", "robot_capsules", std::to_string(robot_capsules), ">= 0");
  if (dof < 1 || dof > kMaxJoints)
    throw ConfigError("BarrierSet", "dof", std::to_string(dof),
                      "1 to " + std::to_string(kMaxJoints));
  const auto n = static_cast<std::size_t>(robot_capsules);
  rows_buf_.resize(n * static_cast<std::size_t>(p_.capsules_per_link));
  for (auto& r : rows_buf_) {
    r.Jp.setZero(3, dof);
    r.S.setZero(dof);
  }
  clearance_.assign(n, kInf);
  nearest_.assign(n, -1);
  min_clearance_ = kInf;
  reset_part_safety_distances();
}

void BarrierSet::set_part_safety_distances(const std::array<double, model::kBodyParts>& d) noexcept {
  for (std::size_t j = 0; j < d.size(); ++j)
    part_distance_[j] = std::isfinite(d[j]) && d[j] >= 0.0 ? d[j] : kNoRow;
}

void BarrierSet::reset_part_safety_distances() noexcept {
  part_distance_.fill(p_.barrier.safety_distance);
}

void BarrierSet::clear() noexcept {
  rows_ = 0;
  min_clearance_ = kInf;
  std::fill(clearance_.begin(), clearance_.end(), kInf);
  std::fill(nearest_.begin(), nearest_.end(), -1);
}

Status BarrierSet::update(const RobotBody& robot, const model::HumanBody& human) noexcept {
  clear();
  if (robot.size() != capsules_ || robot.dof() != dof_) return Status::invalid_input;
  std::array<bool, model::kBodyParts> considered{};
  int n_considered = 0;
  for (int j = 0; j < model::kBodyParts; ++j) {
    const auto& part = human.parts[static_cast<std::size_t>(j)];
    const bool use = part.usable &&
                     (!p_.upper_body_only || model::is_upper_body(static_cast<model::BodyPart>(j)));
    considered[static_cast<std::size_t>(j)] = use;
    n_considered += use ? 1 : 0;
  }
  if (n_considered == 0) return Status::invalid_input;

  std::array<model::CapsuleDistance, model::kBodyParts> cd{};
  std::array<model::PointSegmentClosest, model::kBodyParts> mid{};
  std::array<double, model::kBodyParts> measure{};
  bool finite = true;
  for (int k = 0; k < capsules_; ++k) {
    const RobotCapsule& rc = robot.capsule(k);
    const auto uk = static_cast<std::size_t>(k);
    for (int j = 0; j < model::kBodyParts; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      measure[uj] = kInf;
      if (!considered[uj]) continue;
      const model::BodyCapsule& part = human.parts[uj];
      cd[uj] = model::capsule_distance(rc.capsule, part.capsule);
      if (!std::isfinite(cd[uj].distance)) {
        finite = false;
        continue;
      }
      if (cd[uj].distance < clearance_[uk]) {
        clearance_[uk] = cd[uj].distance;
        nearest_[uk] = j;
      }
      if (part_distance_[uj] < 0.0) continue;  // no row for this part: clearance only
      if (midpoint_) {
        // Eq. (6.8) with both radii: |x_c,i - x_hj| - r_c,i - r_hj.
        mid[uj] = model::closest_point_on_segment(rc.midpoint, part.capsule.a, part.capsule.b);
        measure[uj] = mid[uj].distance - rc.capsule.radius - part.capsule.radius;
      } else {
        measure[uj] = cd[uj].distance;
      }
      // h: the nearest by its own margin (exactly the same order while every D_s is the default)
      measure[uj] -= part_distance_[uj] - p_.barrier.safety_distance;
    }
    min_clearance_ = std::min(min_clearance_, clearance_[uk]);
    if (!p_.rows || rc.link < p_.first_link) continue;
    // The k nearest human capsules by the chosen measure (k is small: repeated arg-min).
    for (int sel = 0; sel < p_.capsules_per_link; ++sel) {
      int best = -1;
      for (int j = 0; j < model::kBodyParts; ++j)
        if (measure[static_cast<std::size_t>(j)] < kInf &&
            (best < 0 ||
             measure[static_cast<std::size_t>(j)] < measure[static_cast<std::size_t>(best)]))
          best = j;
      if (best < 0) break;
      const auto ub = static_cast<std::size_t>(best);
      measure[ub] = kInf;
      const model::BodyCapsule& part = human.parts[ub];
      BarrierRow& row = rows_buf_[static_cast<std::size_t>(rows_)];
      row.body = k;
      row.link = rc.link;
      row.human_part = best;
      row.clearance = cd[ub].distance;
      BarrierPoints& pts = row.points;
      if (midpoint_) {
        pts.x_c = rc.midpoint;
        row.t_human = mid[ub].t;
      } else {
        pts.x_c = cd[ub].point_1;
        row.t_human = cd[ub].t;
      }
      pts.x_h = part.point(row.t_human);
      pts.v_h = part.velocity(row.t_human);
      pts.a_h = part.acceleration(row.t_human);
      pts.v_c = robot.point_velocity(rc.link, pts.x_c);
      pts.radius_sum = rc.capsule.radius + part.capsule.radius;
      pts.radius_rate = part.radius_rate;
      pts.radius_acceleration = part.radius_acceleration;
      pts.fallback_normal = cd[ub].normal;
      if (!p_.credit_human_retreat) {
        // Only the human's approach counts: drop the components of v_h, a_h away from x_c.
        const Vec3 r = pts.x_c - pts.x_h;
        const double rho = r.norm();
        const Vec3 n = rho > kMinRho ? Vec3(r / rho) : pts.fallback_normal;
        pts.v_h -= std::min(0.0, n.dot(pts.v_h)) * n;
        pts.a_h -= std::min(0.0, n.dot(pts.a_h)) * n;
      }
      robot.point_jacobian(rc.link, pts.x_c, row.Jp);
      row.bias = robot.point_bias_acceleration(rc.link, pts.x_c);
      BarrierParams bp = p_.barrier;
      bp.safety_distance = part_distance_[ub];
      row.value = evaluate_barrier(bp, pts);
      // Eq. (6.14)-(6.16): S = a_B J_p, bound = γ/B - b_B - a_B J̇_p q̇ (or the recovery row).
      row.S = row.Jp.transpose() * row.value.row_a;
      row.bound = row.value.row_rhs - row.value.row_a.dot(row.bias);
      if (!std::isfinite(row.bound) || !row.S.allFinite()) finite = false;
      ++rows_;
    }
  }
  if (!finite) {
    rows_ = 0;
    return Status::invalid_input;
  }
  return Status::ok;
}

}  // namespace tandem::safety
