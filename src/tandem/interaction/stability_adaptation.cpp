#include "tandem/interaction/stability_adaptation.hpp"

#include <cmath>

namespace tandem::interaction {

StabilityMethod StabilityParams::parsed_method() const {
  if (method == "none") return StabilityMethod::none;
  if (method == "passive") return StabilityMethod::passive;
  if (method == "vibration_index") return StabilityMethod::vibration_index;
  if (method == "fft_index") return StabilityMethod::fft_index;
  throw ConfigError("StabilityParams", "method", method, "none, passive, vibration_index or fft_index");
}

namespace {
InertiaAdaptationParams with_initial(InertiaAdaptationParams a, const Vec6& M0, const Vec6& D0, double eps) {
  a.inertia = M0;
  a.damping = D0;
  a.threshold = eps;
  return a;
}
}  // namespace

StabilityAdaptation::StabilityAdaptation(const StabilityParams& p, const Vec6& inertia0, const Vec6& damping0)
    : p_(p),
      method_(p.parsed_method()),
      inertia0_(inertia0),
      damping0_(damping0),
      index_(p.index),
      adaptation_(with_initial(p.adaptation, inertia0, damping0, p.index.threshold)),
      vibration_(p.vibration),
      fft_(p.fft),
      inertia_(inertia0),
      damping_(damping0) {
  validate_params(p_, "StabilityParams");
}

void StabilityAdaptation::reset() noexcept {
  index_.reset();
  adaptation_.reset();
  vibration_.reset();
  fft_.reset();
  inertia_ = inertia0_;
  damping_ = damping0_;
  baseline_raises_ = 0;
  raised_ = false;
}

long StabilityAdaptation::adaptations() const noexcept {
  return method_ == StabilityMethod::passive ? adaptation_.detections() : baseline_raises_;
}

Status StabilityAdaptation::charge(double energy, StabilityOutput& out) noexcept {
  if (!std::isfinite(energy) || energy < 0.0) return Status::invalid_input;
  if (method_ != StabilityMethod::passive) return energy > 0.0 ? Status::limited : Status::ok;
  double drawn = 0.0;
  const Status s = adaptation_.charge(energy, drawn);
  out.tank_drawn += drawn;
  out.tank_limited = out.tank_limited || s == Status::limited;
  out.tank_energy = adaptation_.tank().energy();
  return s;
}

void StabilityAdaptation::current(StabilityOutput& out) const noexcept {
  out = StabilityOutput{};
  out.inertia = inertia_;
  out.damping = damping_;
  out.detected = index_.detected();
  out.tank_energy = method_ == StabilityMethod::passive ? adaptation_.tank().energy() : 0.0;
}

Status StabilityAdaptation::update(const StabilityInput& in, StabilityOutput& out) noexcept {
  current(out);
  const bool finite = in.setpoint_velocity.allFinite() && in.setpoint_acceleration.allFinite() &&
                      in.measured_velocity.allFinite() && in.measured_acceleration.allFinite() &&
                      in.velocity_bound.allFinite() && in.acceleration_bound.allFinite() &&
                      in.contact_wrench.allFinite() && in.axes_enabled.allFinite() &&
                      std::isfinite(in.dt) && in.dt > 0.0;
  if (!finite) return Status::invalid_input;

  OscillationIndexInput oi;
  oi.setpoint_velocity = in.setpoint_velocity;
  oi.setpoint_acceleration = in.setpoint_acceleration;
  oi.measured_velocity = in.measured_velocity;
  oi.measured_acceleration = in.measured_acceleration;
  oi.velocity_bound = in.velocity_bound;
  oi.acceleration_bound = in.acceleration_bound;
  oi.inertia = inertia_;
  oi.damping = damping_;
  index_.update(oi, out.psi, out.detected);
  {
    OscillationIndexInput part = oi;
    part.setpoint_acceleration = part.measured_acceleration;
    out.psi_velocity = oscillation_index(part, p_.index.min_bound);
    part = oi;
    part.setpoint_velocity = part.measured_velocity;
    out.psi_acceleration = oscillation_index(part, p_.index.min_bound);
  }

  const Vec6 ratio = damping0_.cwiseQuotient(inertia0_);  // R_d(0), kept constant (eq. 3.39)
  switch (method_) {
    case StabilityMethod::none:
      break;
    case StabilityMethod::passive: {
      // Algorithm 1 reacts to the debounced flag: feed it ψ only while the flag is up.
      const double psi_for_law = out.detected ? out.psi : 0.0;
      InertiaAdaptationOutput a;
      adaptation_.update(psi_for_law, in.setpoint_velocity.cwiseProduct(in.axes_enabled), in.dt, a);
      inertia_ = a.inertia;
      damping_ = a.damping;
      out.adapted = a.adapted;
      out.tank_energy = a.tank_energy;
      out.tank_stored = a.stored;
      out.tank_drawn = a.drawn;
      out.tank_limited = a.draw_limited;
      out.step_scaled = a.scaled;
      break;
    }
    case StabilityMethod::vibration_index: {
      Vec6 index, scale;
      vibration_.update(in.measured_velocity, index, scale);
      for (int j = 0; j < 6; ++j) {
        const double s = j < p_.vibration.channels ? scale[j] : 1.0;
        inertia_[j] = s * inertia0_[j];
        damping_[j] = s * damping0_[j];
      }
      out.baseline_index = index.head(p_.vibration.channels).maxCoeff();
      const bool raised = (scale.head(p_.vibration.channels).array() > 1.0).any();
      if (raised && !raised_) ++baseline_raises_;
      raised_ = raised;
      break;
    }
    case StabilityMethod::fft_index: {
      Vec6 index, added;
      fft_.update(in.contact_wrench, index, added);
      for (int j = 0; j < 6; ++j) {
        const double dm = j < p_.fft.channels ? added[j] : 0.0;
        inertia_[j] = inertia0_[j] + dm;
        damping_[j] = ratio[j] * inertia_[j];
      }
      out.baseline_index = index.head(p_.fft.channels).maxCoeff();
      const bool raised = (added.head(p_.fft.channels).array() > 0.0).any();
      if (raised && !raised_) ++baseline_raises_;
      raised_ = raised;
      break;
    }
  }
  out.inertia = inertia_;
  out.damping = damping_;
  return Status::ok;
}

}  // namespace tandem::interaction
