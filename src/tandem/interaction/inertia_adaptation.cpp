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
}

void InertiaAdaptation::reset() noexcept {
  tank_.reset();
  extra_.setZero();
  clock_ = 0.0;
  detections_ = 0;
  pending_ = false;
}

Status InertiaAdaptation::update(double psi, const Vec6& v, double dt, InertiaAdaptationOutput& out) noexcept {
  const auto publish = [&] {
    out.inertia = p_.inertia + extra_;
    out.damping = p_.damping.cwiseQuotient(p_.inertia).cwiseProduct(out.inertia);  // eq. (3.39)
    out.tank_energy = tank_.energy();
  };
  out.adapted = false;
  if (!std::isfinite(psi) || !v.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) {
    publish();
    return Status::invalid_input;
  }
  // The damping dissipates vᵀ D v; the tank stores it (φ-gated: nothing above T̄).
  const Vec6 D = p_.damping.cwiseQuotient(p_.inertia).cwiseProduct(p_.inertia + extra_);
  double stored = 0;
  tank_.store(v.dot(D.cwiseProduct(v)), dt, stored);
  if (psi > p_.threshold) pending_ = true;
  // Forgetting, continuously: every past increase decays as β^(elapsed / unit).
  extra_ *= std::pow(p_.forgetting, dt / p_.forgetting_time_unit);
  clock_ += dt;
  if (clock_ + 1e-12 >= p_.interval) {
    clock_ -= p_.interval;
    if (pending_) {
      // Algorithm 1, line 9: s_j = min{2 α_j (T − δ) / X̄_j², m̄_j}; the energy it may cost,
      // ½ s_j X̄_j² summed, is at most T − δ: drawn from the tank (passivity, eq. 3.33).
      const double available = tank_.available();
      Vec6 s;
      double cost = 0;
      for (int j = 0; j < 6; ++j) {
        const double X2 = p_.velocity_bounds[j] * p_.velocity_bounds[j];
        s[j] = std::min(2.0 * p_.weights[j] * available / X2, p_.max_increase[j]);
        cost += 0.5 * s[j] * X2;
      }
      double granted = 0;
      tank_.draw(cost, granted);
      if (cost > 0 && granted < cost) s *= granted / cost;  // never spend energy the tank lacks
      extra_ += s;
      ++detections_;
      out.adapted = granted > 0;
      pending_ = false;
    }
  }
  publish();
  return Status::ok;
}

}  // namespace tandem::interaction
