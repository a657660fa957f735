#pragma once
/// Passivity-preserving adaptation of the admittance inertia and damping, thesis Algorithm 1
/// (eq. 3.33-3.39): when oscillations are detected (ψ > ε), the inertia of each DOF grows by
/// s_j = min{2 α_j (T − δ) / X̄_j², m̄_j}, paid for from the energy tank; every increase then
/// fades with the forgetting factor β, M(t) = M(0) + Σ_p S_p β^((t − (ζ_p + Δt)) / t_unit),
/// and the damping follows at the constant ratio D = R_d(0) M.
///
/// Time base of the exponent (the thesis does not say; thesis-notes ch. 3): `forgetting_time_unit`
/// (s). Default 0.1 s: with β = 0.98 an increase halves in 3.4 s, so the light nominal
/// behaviour returns a few seconds after the operator relaxes (the thesis's plots, fig. 3.10,
/// show inertia decaying over seconds). With 1 s it would take half a minute; with Δt (4.5 ms)
/// a fraction of a second, too fast to hold stability while the arm is still stiff.
///
/// The sum over all past detections is kept as one decaying accumulator, exactly equal to it
/// (tested against the explicit sum), so update() is O(1) and allocation-free.

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/interaction/energy_tank.hpp"

namespace tandem::interaction {

/// M(0), D(0) and ε are not read from configuration files: a controller that owns an
/// adaptation takes them from its admittance and its oscillation index (one value, one place).
struct InertiaAdaptationParams {
  Vec6 inertia{1, 1, 1, 0.1, 0.1, 0.1};       ///< M(0), kg, kg·m² (thesis sec. 3.5)
  Vec6 damping{4, 4, 4, 0.4, 0.4, 0.4};       ///< D(0), N·s/m, N·m·s/rad
  double forgetting = 0.98;                   ///< β in (0, 1]
  double forgetting_time_unit = 0.1;          ///< s: the unit of time in the exponent of β
  double interval = 0.0045;                   ///< Δt, s: one adaptation decision per interval
  Vec6 max_increase{0.5, 0.5, 0.5, 0.005, 0.005, 0.005};  ///< ΔM = diag{m̄_j} per detection
  Vec6 weights{0.25, 0.25, 0.25, 0.1, 0.1, 0.05};          ///< A (Puma 260, sec. 3.5); sum 1
  Vec6 velocity_bounds{2.5, 2.5, 2.5, 24, 24, 24};         ///< X̄ (Puma 260), m/s, rad/s
  double threshold = 0.2;                                   ///< ε of eq. (3.8)
  EnergyTankParams tank;

  template <class V>
  void visit(V& v) {
    v("forgetting", forgetting, Range::open_closed(0.0, 1.0));
    v("forgetting_time_unit", forgetting_time_unit, Range::positive(), "s");
    v("interval", interval, Range::open_closed(0.0, 1.0), "s");
    v("max_increase", max_increase, Range::non_negative(), "kg, kg·m²");
    v("weights", weights, Range::closed(0.0, 1.0));
    v("velocity_bounds", velocity_bounds, Range::positive(), "m/s, rad/s");
    v.section("tank", tank);
  }
};

struct InertiaAdaptationOutput {
  Vec6 inertia{Vec6::Zero()};   ///< M(t)
  Vec6 damping{Vec6::Zero()};   ///< D(t) = R_d(0) M(t)
  bool adapted = false;         ///< an increase was applied in this call
  double tank_energy = 0;       ///< T, J
};

class InertiaAdaptation {
 public:
  /// Validates (weights must sum to 1 within 1e-9); throws ConfigError.
  explicit InertiaAdaptation(const InertiaAdaptationParams& p);
  void reset() noexcept;
  /// One control period of length dt: stores the damping's dissipated power vᵀ D v into the
  /// tank (v: admittance velocity, world frame), and at each adaptation interval applies
  /// Algorithm 1 with the detection index ψ. invalid_input for NaN (nothing changes).
  Status update(double psi, const Vec6& velocity, double dt, InertiaAdaptationOutput& out) noexcept;
  const EnergyTank& tank() const noexcept { return tank_; }
  long detections() const noexcept { return detections_; }

 private:
  InertiaAdaptationParams p_;
  EnergyTank tank_;
  Vec6 extra_{Vec6::Zero()};  // Σ_p S_p β^(...) at the current time
  double clock_ = 0.0;        // time since the last adaptation decision
  long detections_ = 0;
  bool pending_ = false;      // ψ > ε seen during the current interval
};

}  // namespace tandem::interaction
