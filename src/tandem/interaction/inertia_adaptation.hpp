#pragma once
/// Passivity-preserving adaptation of the admittance inertia and damping, thesis Algorithm 1
/// (eq. 3.33-3.39): when oscillations are detected (ψ > ε), the inertia of each DOF grows by
/// s_j = min{2 α_j (T − δ) / X̄_j², m̄_j} (line 9: X̄ only *sizes* the step so that the tank
/// cannot be emptied), paid for from the energy tank; every increase then fades with the
/// forgetting factor β, M(t) = M(0) + Σ_p S_p β^((t − (ζ_p + Δt)) / t_unit), and the damping
/// follows at the constant ratio D = R_d(0) M.
///
/// The tank (eq. 3.14/3.19, Ṫ = φ P_D − γ P_M) is charged, with `tank_draw: actual` (default),
/// the energy the inertia change really injects into the admittance, P_M = ½ ẋᵀ Ṁ ẋ (eq. 3.15).
/// In discrete time (docs/energy-tank-and-index.md, "Discrete passivity"): with the semi-implicit
/// admittance step the storage H = ½ ẋᵀ M ẋ jumps by exactly ½ ẋ_kᵀ S ẋ_k when M steps by S
/// between two admittance steps at velocity ẋ_k, and the step itself dissipates at least
/// ẋ_{k+1}ᵀ D ẋ_{k+1} Δt, which is what the tank stores (P_D). An inertia decrease (forgetting)
/// returns ½ ẋ_kᵀ |ΔM| ẋ_k to the tank while φ allows (eq. 3.18). If |ẋ_j| > X̄_j (X̄ is a bound
/// of eq. 3.1 and may be exceeded) the step is scaled so that its cost fits T − δ, and counted.
/// `tank_draw: worst_case` is the former bookkeeping, kept for comparison: every increase costs
/// ½ Σ s_j X̄_j² (or the actual cost, if larger), and decreases return nothing.
///
/// Time base of the exponent (the thesis does not say; thesis-notes ch. 3): `forgetting_time_unit`
/// (s). Default 0.1 s: with β = 0.98 an increase halves in 3.4 s, so the light nominal
/// behaviour returns a few seconds after the operator relaxes (the thesis's plots, fig. 3.10,
/// show inertia decaying over seconds). With 1 s it would take half a minute; with Δt (4.5 ms)
/// a fraction of a second, too fast to hold stability while the arm is still stiff.
///
/// The sum over all past detections is kept as one decaying accumulator, exactly equal to it
/// (tested against the explicit sum), so update() is O(1) and allocation-free.

#include <string>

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
  std::string tank_draw = "actual";  ///< actual (½ ẋᵀ S ẋ, eq. 3.15) | worst_case (½ Σ s_j X̄_j²)
  EnergyTankParams tank;

  template <class V>
  void visit(V& v) {
    v("forgetting", forgetting, Range::open_closed(0.0, 1.0));
    v("forgetting_time_unit", forgetting_time_unit, Range::positive(), "s");
    v("interval", interval, Range::open_closed(0.0, 1.0), "s");
    v("max_increase", max_increase, Range::non_negative(), "kg, kg·m²");
    v("weights", weights, Range::closed(0.0, 1.0));
    v("velocity_bounds", velocity_bounds, Range::positive(), "m/s, rad/s");
    v("tank_draw", tank_draw, {"actual", "worst_case"});
    v.section("tank", tank);
  }
};

struct InertiaAdaptationOutput {
  Vec6 inertia{Vec6::Zero()};   ///< M(t)
  Vec6 damping{Vec6::Zero()};   ///< D(t) = R_d(0) M(t)
  bool adapted = false;         ///< an increase was applied in this call
  double tank_energy = 0;       ///< T, J, after this call
  double stored = 0;            ///< J put into the tank in this call (P_D of the last step + refunds)
  double drawn = 0;             ///< J granted by the tank in this call (the increase's cost)
  bool draw_limited = false;    ///< the tank could not pay the planned draw in full (never by design)
  bool scaled = false;          ///< the increase was scaled down because |ẋ_j| > X̄_j made it too dear
};

class InertiaAdaptation {
 public:
  /// Validates (weights must sum to 1 within 1e-9); throws ConfigError.
  explicit InertiaAdaptation(const InertiaAdaptationParams& p);
  void reset() noexcept;
  /// One control period of length dt, called *between* two admittance steps: `velocity` is the
  /// admittance velocity ẋ_k (world frame, [m/s; rad/s]) produced by the last step, which ran for
  /// the previous call's dt with the previous call's D. Stores that step's dissipation
  /// ẋ_kᵀ D ẋ_k Δt (φ-gated), applies the forgetting, and at each adaptation interval Algorithm 1
  /// with the detection index ψ; the M, D returned are for the next admittance step.
  /// invalid_input for NaN/Inf or dt ≤ 0 (nothing changes).
  Status update(double psi, const Vec6& velocity, double dt, InertiaAdaptationOutput& out) noexcept;
  /// Draws `energy` (J) that the loop injected outside the port (the controller's sync of the
  /// admittance to what the robot could follow, docs "Discrete passivity"). `drawn` is what the
  /// tank gave; limited (counted in limited_draws()) if it could not pay it all; invalid_input
  /// for NaN/negative energy (nothing drawn).
  Status charge(double energy, double& drawn) noexcept;
  const EnergyTank& tank() const noexcept { return tank_; }
  /// Adaptation decisions (intervals with ψ > ε) so far.
  long detections() const noexcept { return detections_; }
  /// Increases scaled down because the velocity exceeded X̄ (see the class comment).
  long scaled_steps() const noexcept { return scaled_steps_; }
  /// Draws the tank returned `limited` (the plan could not be paid; 0 unless rounding bites).
  long limited_draws() const noexcept { return limited_draws_; }
  bool actual_draw() const noexcept { return actual_; }

 private:
  InertiaAdaptationParams p_;
  EnergyTank tank_;
  Vec6 extra_{Vec6::Zero()};  // Σ_p S_p β^(...) at the current time
  double clock_ = 0.0;        // time since the last adaptation decision
  double last_dt_ = 0.0;      // length of the admittance step that produced the velocity given
  double decay_dt_ = -1.0;    // dt for which decay_ = β^(dt / unit) was computed (saves a pow)
  double decay_ = 1.0;
  long detections_ = 0;
  long scaled_steps_ = 0;
  long limited_draws_ = 0;
  bool pending_ = false;      // ψ > ε seen during the current interval
  bool actual_ = true;        // tank_draw == actual
};

}  // namespace tandem::interaction
