#include "tandem/interaction/variable_stiffness.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tandem::interaction {

VariableStiffness::VariableStiffness(const VariableStiffnessParams& p) : p_(p), tank_(p.tank) {
  validate_params(p_, "VariableStiffnessParams");
  for (int i = 0; i < 6; ++i)
    if (p_.compliant[i] > p_.nominal[i])
      throw ConfigError("VariableStiffnessParams", "compliant", std::to_string(p_.compliant[i]),
                        "at most nominal[" + std::to_string(i) + "] = " +
                            std::to_string(p_.nominal[i]) + " on every DOF");
  reset();
}

void VariableStiffness::reset() noexcept {
  tank_.reset();
  k_ = p_.nominal;
  rate_.setZero();
  bound_ = 0.0;
  left_ = 0.0;
  stiffening_ = in_interval_ = false;
  intervals_ = 0;
  stored_ = drawn_ = pending_ = 0.0;
}

double VariableStiffness::rate_bound(double available) const noexcept {
  // Eq. 4.27: k̇_i ≤ 2 (T(t_i) − δ) / (‖x̃‖_M² (t_f − t_i)).
  return 2.0 * std::max(0.0, available) / (p_.max_error * p_.max_error * p_.interval);
}

Status VariableStiffness::soften(const Vec6& error) noexcept {
  stiffening_ = in_interval_ = false;
  rate_.setZero();
  bound_ = 0.0;
  intervals_ = 0;
  const Vec6 dk = (k_ - p_.compliant).cwiseMax(0.0);
  k_ = k_.cwiseMin(p_.compliant);
  if (!error.allFinite()) return Status::invalid_input;
  // K̇ ≤ 0: the spring gives back ½ Σ Δk x̃² (eq. 4.8 with γ = φ, eq. 4.9).
  const double released = 0.5 * dk.dot(error.cwiseAbs2());
  double stored = 0.0;
  tank_.store(released, 1.0, stored);
  stored_ += stored;
  pending_ += stored;
  return Status::ok;
}

void VariableStiffness::begin_stiffening() noexcept {
  if (at_nominal()) return;
  stiffening_ = true;
  in_interval_ = false;
}

void VariableStiffness::current(StiffnessOutput& out) const noexcept {
  out.stiffness = k_;
  out.rate = in_interval_ ? rate_ : Vec6::Zero();
  out.rate_bound = in_interval_ ? bound_ : 0.0;
  out.tank_energy = tank_.energy();
  out.stored = stored_;
  out.drawn = drawn_;
  out.stiffening = stiffening_;
  out.waiting = stiffening_ && !in_interval_;
  out.intervals = intervals_;
}

void VariableStiffness::report_now(StiffnessOutput& out) noexcept {
  pending_ = 0.0;
  current(out);
}

Status VariableStiffness::update(const Vec6& error, double dissipated_power, double dt,
                                 StiffnessOutput& out) noexcept {
  stored_ = pending_;  // energy soften() stored since the last update counts in this period
  pending_ = 0.0;
  drawn_ = 0.0;
  if (!error.allFinite() || !std::isfinite(dissipated_power) || dissipated_power < 0.0 ||
      !std::isfinite(dt) || !(dt > 0.0)) {
    current(out);
    return Status::invalid_input;
  }
  double stored = 0.0;
  tank_.store(dissipated_power, dt, stored);  // φ P_D dt (eq. 4.10, 4.12)
  stored_ += stored;
  Status s = Status::ok;
  if (stiffening_ && !in_interval_) {
    if (at_nominal()) {
      stiffening_ = false;
    } else if (tank_.available() >= p_.min_available ||
               0.5 * (p_.nominal - k_).cwiseMax(0.0).dot(error.cwiseAbs2()) <=
                   0.5 * tank_.available()) {
      // A new interval [t_i, t_f]: the plan of eq. 4.27 with the energy available now; or, with
      // less than min_available, the rest of the increase at the present error costs at most
      // half of what there is (eq. 4.25 with the error of now): then nothing is gained by
      // waiting, and the remaining increase is planned at its nominal rate.
      const bool small_error = tank_.available() < p_.min_available;
      bound_ = small_error ? ((p_.nominal - k_).cwiseMax(0.0) / p_.interval).maxCoeff()
                           : rate_bound(tank_.available());
      for (int i = 0; i < 6; ++i) {
        const double remaining = std::max(0.0, p_.nominal[i] - k_[i]);
        const double wanted = remaining / p_.interval;
        rate_[i] = std::min(wanted, bound_);
        // Where this interval ends: nominal exactly unless the energy limits the rate.
        // (A bound short of the wanted rate by rounding only, 1e-9, still counts as enough.)
        target_[i] = wanted <= bound_ * (1.0 + 1e-9)
                         ? p_.nominal[i]
                         : std::min(p_.nominal[i], k_[i] + rate_[i] * p_.interval);
      }
      left_ = p_.interval;
      in_interval_ = true;
      ++intervals_;
    }
  }
  if (in_interval_) {
    const bool last = left_ <= 1.5 * dt;  // the last period of the interval lands on the target
    Vec6 dk = Vec6::Zero();
    bool reach[6] = {false, false, false, false, false, false};
    for (int i = 0; i < 6; ++i) {
      const double remaining = std::max(0.0, target_[i] - k_[i]);
      reach[i] = last || rate_[i] * dt >= remaining;
      dk[i] = reach[i] ? remaining : rate_[i] * dt;
    }
    // P_K dt at the actual error: what this period's increase puts into the spring.
    const double need = 0.5 * dk.dot(error.cwiseAbs2());
    double scale = 1.0;
    if (need > 0.0) {
      double granted = 0.0;
      // ok: granted in full (a request below the last bit of T rounds `granted` to 0 but is
      // still covered); limited: the tank gave what it had down to δ.
      const Status d = tank_.draw(need, granted);
      drawn_ = granted;
      if (d != Status::ok) {
        scale = granted / need;  // only what the tank paid for (T stays >= delta)
        s = Status::limited;
      }
    }
    for (int i = 0; i < 6; ++i) {
      if (reach[i] && scale == 1.0)
        k_[i] = std::max(k_[i], target_[i]);  // exactly on the target, not one rounding off
      else
        k_[i] = std::min(p_.nominal[i], k_[i] + scale * dk[i]);
    }
    left_ -= dt;
    if (at_nominal()) {
      in_interval_ = false;
      stiffening_ = false;
    } else if (last) {
      in_interval_ = false;  // the next interval is planned when there is energy again
    }
  }
  current(out);
  return s;
}

}  // namespace tandem::interaction
