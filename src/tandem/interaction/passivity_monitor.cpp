#include "tandem/interaction/passivity_monitor.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "tandem/core/config.hpp"

namespace tandem::interaction {

PassivityMonitor::PassivityMonitor(const PassivityMonitorParams& p) : p_(p) {
  if (!(p_.absolute_tolerance >= 0.0) || !std::isfinite(p_.absolute_tolerance))
    throw ConfigError("PassivityMonitorParams", "absolute_tolerance", std::to_string(p_.absolute_tolerance),
                      "a finite value >= 0 (J)");
  if (!(p_.relative_tolerance >= 0.0) || !std::isfinite(p_.relative_tolerance))
    throw ConfigError("PassivityMonitorParams", "relative_tolerance", std::to_string(p_.relative_tolerance),
                      "a finite value >= 0");
  reset(Vec6::Zero(), Vec6::Ones(), 0.0);
}

void PassivityMonitor::reset(const Vec6& velocity, const Vec6& inertia, double tank) noexcept {
  const bool ok = velocity.allFinite() && inertia.allFinite() && std::isfinite(tank);
  storage0_ = ok ? 0.5 * velocity.dot(inertia.cwiseProduct(velocity)) : 0.0;
  tank0_ = ok ? tank : 0.0;
  storage_ = storage0_;
  tank_ = tank0_;
  port_energy_ = turnover_ = 0.0;
  margin_ = tolerance_ = 0.0;
  worst_margin_ = std::numeric_limits<double>::infinity();
  violations_ = samples_ = 0;
  first_violation_ = -1;
}

bool PassivityMonitor::add(const Vec6& wrench, const Vec6& velocity, const Vec6& inertia, double tank,
                           double dt) noexcept {
  const long k = samples_++;
  if (!wrench.allFinite() || !velocity.allFinite() || !inertia.allFinite() || !std::isfinite(tank) ||
      !std::isfinite(dt) || dt < 0.0) {
    ++violations_;
    if (first_violation_ < 0) first_violation_ = k;
    return false;
  }
  const double in = wrench.dot(velocity) * dt;
  port_energy_ += in;
  turnover_ += std::abs(in);
  storage_ = 0.5 * velocity.dot(inertia.cwiseProduct(velocity));
  tank_ = tank;
  margin_ = port_energy_ - (storage_ - storage0_) - (tank_ - tank0_);
  tolerance_ = p_.absolute_tolerance +
               p_.relative_tolerance * (turnover_ + storage_ + storage0_ + std::abs(tank_) + std::abs(tank0_));
  if (margin_ < worst_margin_) worst_margin_ = margin_;
  if (margin_ >= -tolerance_) return true;
  ++violations_;
  if (first_violation_ < 0) first_violation_ = k;
  return false;
}

}  // namespace tandem::interaction
