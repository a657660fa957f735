#include "tandem/interaction/inertia_adaptation.hpp"

#include <cmath>

#include <fmt/format.h>

namespace tandem::interaction {

InertiaAdaptation::InertiaAdaptation(const InertiaAdaptationParams& p) : p_(p), tank_(p.tank) {
  validate_params(p_, "InertiaAdaptationParams");
  const auto positive = [](const Vec6& x) { return x.allFinite() && (x.array() > 0.0).all(); };
  if (!positive(p_.inertia))
    throw ConfigError("InertiaAdaptationParams", "inertia", "non-positive", "M(0) > 0 on every DOF");
  if (!p_.damping.allFinite() || (p_.damping.array() < 0.0).any())
    throw ConfigError("InertiaAdaptationParams", "damping", "negative", "D(0) >= 0 on every DOF");
  if (!(std::isfinite(p_.threshold) && p_.threshold > 0.0))
    throw ConfigError("InertiaAdaptationParams", "threshold", fmt::format("{:g}", p_.threshold), "epsilon > 0");
  if (std::abs(p_.weights.sum() - 1.0) > 1e-9)
    throw ConfigError("InertiaAdaptationParams", "weights", fmt::format("sum {:g}", p_.weights.sum()),
                      "weights that sum to 1 (eq. 3.30)");
  if (p_.tank_draw != "actual" && p_.tank_draw != "worst_case")
    throw ConfigError("InertiaAdaptationParams", "tank_draw", p_.tank_draw, "actual or worst_case");
  actual_ = p_.tank_draw == "actual";
}

void InertiaAdaptation::reset() noexcept {
  tank_.reset();
  extra_.setZero();
  clock_ = 0.0;
  last_dt_ = 0.0;
  detections_ = 0;
  scaled_steps_ = 0;
  limited_draws_ = 0;
  pending_ = false;
}

Status InertiaAdaptation::charge(double energy, double& drawn) noexcept {
  drawn = 0.0;
  if (!std::isfinite(energy) || energy < 0.0) return Status::invalid_input;
  if (energy == 0.0) return Status::ok;
  const Status s = tank_.draw(energy, drawn);
  if (s == Status::limited) ++limited_draws_;
  return s;
}

Status InertiaAdaptation::update(double psi, const Vec6& v, double dt, InertiaAdaptationOutput& out) noexcept {
  const auto publish = [&] {
    out.inertia = p_.inertia + extra_;
    out.damping = p_.damping.cwiseQuotient(p_.inertia).cwiseProduct(out.inertia);  // eq. (3.39)
    out.tank_energy = tank_.energy();
  };
  out.adapted = false;
  out.stored = out.drawn = 0.0;
  out.draw_limited = out.scaled = false;
  if (!std::isfinite(psi) || !v.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) {
    publish();
    return Status::invalid_input;
  }
  const Vec6 v2 = v.cwiseProduct(v);
  // P_D of the step that produced v: it ran with the D published by the last call, for last_dt_.
  const Vec6 D = p_.damping.cwiseQuotient(p_.inertia).cwiseProduct(p_.inertia + extra_);
  double energy_in = v2.dot(D) * last_dt_;
  last_dt_ = dt;
  // Forgetting, continuously: every past increase decays as β^(elapsed / unit). The decrease
  // ΔM < 0 takes ½ vᵀ|ΔM|v out of H: with the actual draw it goes back to the tank (φ-gated).
  if (dt != decay_dt_) {
    decay_ = std::pow(p_.forgetting, dt / p_.forgetting_time_unit);
    decay_dt_ = dt;
  }
  if (actual_) energy_in += 0.5 * (1.0 - decay_) * v2.dot(extra_);
  extra_ *= decay_;
  // Energies, not powers: store(E, 1 s) stores E.
  tank_.store(energy_in, 1.0, out.stored);
  if (psi > p_.threshold) pending_ = true;
  clock_ += dt;
  if (clock_ + 1e-12 >= p_.interval) {
    clock_ -= p_.interval;
    if (pending_) {
      // Algorithm 1, line 9: s_j = min{2 α_j (T − δ) / X̄_j², m̄_j}: X̄ sizes the step so that
      // ½ Σ s_j X̄_j² ≤ T − δ (eq. 3.33).
      const double available = tank_.available();
      Vec6 s;
      double worst = 0;
      for (int j = 0; j < 6; ++j) {
        const double X2 = p_.velocity_bounds[j] * p_.velocity_bounds[j];
        s[j] = std::min(2.0 * p_.weights[j] * available / X2, p_.max_increase[j]);
        worst += 0.5 * s[j] * X2;
      }
      // What the step injects into H = ½ vᵀ M v at this velocity (eq. 3.15, discrete: exact).
      const double actual = 0.5 * s.dot(v2);
      double cost = actual_ ? actual : std::max(worst, actual);
      if (cost > available) {  // only if some |v_j| > X̄_j: scale the step to what the tank has
        s *= available / cost;
        cost = available;
        out.scaled = true;
        ++scaled_steps_;
      }
      if (cost > 0.0 && tank_.draw(cost, out.drawn) != Status::ok) {
        out.draw_limited = true;
        ++limited_draws_;
        s *= out.drawn / cost;  // never spend energy the tank lacks
      }
      extra_ += s;
      ++detections_;
      out.adapted = s.maxCoeff() > 0.0;
      pending_ = false;
    }
  }
  publish();
  return Status::ok;
}

}  // namespace tandem::interaction
