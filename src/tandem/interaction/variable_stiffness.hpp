#pragma once
/// Passive stiffness variation of an admittance with an energy tank (thesis sec. 4.2-4.3,
/// eq. 4.7-4.12 and 4.18-4.27): the stiffness K_d(t) = diag(k_1 ... k_6) of
/// M x̃̈ + D x̃̇ + K_d(t) x̃ = F drops to a compliant value when the operator grasps (free: it
/// releases energy, stored in the tank, γ = φ of eq. 4.9) and is raised back to its nominal
/// value after the release, paid from the tank.
///
/// Tank (the ch. 3 EnergyTank, eq. 4.11-4.12): Ṫ = φ P_D − γ P_K with P_D = x̃̇ᵀ D x̃̇ the power
/// the damping dissipates (given by the caller) and P_K = ½ x̃ᵀ K̇_d x̃ (eq. 4.8).
///
/// Stiffening plan (eq. 4.27): at the start t_i of an interval of length t_f − t_i each
/// stiffness rises at k̇_i = min{(k_i,nominal − k_i) / (t_f − t_i), 2 (T(t_i) − δ) / (‖x̃‖_M² (t_f − t_i))},
/// ‖x̃‖_M the largest error the robot can have (eq. 4.24, a parameter). If that does not reach
/// the nominal value, the interval ends with the largest increase the energy allowed and the next
/// one is planned once T − δ is at least `min_available` ("raise in steps and wait for more
/// energy", sec. 4.3) — or at once, at the nominal rate, if the rest of the increase at the
/// present error, ½ Σ (k_i,nominal − k_i) x̃_i², costs at most half of the T − δ there is (the
/// robot back on its path: waiting would gain nothing, as a robot at rest dissipates nothing).
///
/// Passivity by construction, not only by the plan: every period the energy the increase puts
/// into the spring, ½ Σ Δk_i x̃_i² (the discrete P_K dt at the actual error), is drawn from the
/// tank first, and if the tank grants less (it never goes below δ) the increase of that period
/// is scaled down to what was paid for. So T ≥ δ always and no energy is created even if the
/// error exceeds ‖x̃‖_M.

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/interaction/energy_tank.hpp"

namespace tandem::interaction {

struct VariableStiffnessParams {
  Vec6 nominal{200, 200, 200, 20, 20, 20};  ///< K_d while tracking, N/m, N·m/rad (thesis sec. 4.6)
  Vec6 compliant{0, 0, 0, 0, 0, 0};         ///< K_d while correcting (thesis: zero), ≤ nominal
  /// ‖x̃‖_M of eq. 4.24: the largest norm of the 6-D error [m; rad] the robot can have while the
  /// stiffness rises (the thesis mixes units in one norm, as here).
  double max_error = 0.1;
  double interval = 1.0;        ///< t_f − t_i, s: length of one stiffening interval (design parameter)
  double min_available = 0.02;  ///< J: T − δ needed before the next interval is planned
  EnergyTankParams tank;        ///< δ, T̄, z(0) (ch. 3 defaults)

  template <class V>
  void visit(V& v) {
    v("nominal", nominal, Range::closed(0.0, 1e7), "N/m, N·m/rad");
    v("compliant", compliant, Range::closed(0.0, 1e7), "N/m, N·m/rad");
    v("max_error", max_error, Range::positive(), "m, rad");
    v("interval", interval, Range::closed(1e-3, 60.0), "s");
    v("min_available", min_available, Range::positive(), "J");
    v.section("tank", tank);
  }
};

struct StiffnessOutput {
  Vec6 stiffness{Vec6::Zero()};  ///< K_d for the next period
  Vec6 rate{Vec6::Zero()};       ///< planned k̇_i of the current interval (0 outside one)
  double rate_bound = 0.0;       ///< right-hand side of eq. 4.27 at the interval's t_i (0 outside)
  double tank_energy = 0.0;      ///< T, J (≥ δ)
  double stored = 0.0;           ///< J stored this period (dissipation + released spring energy)
  double drawn = 0.0;            ///< J drawn this period for the stiffness increase
  bool stiffening = false;       ///< restoring the nominal stiffness (in an interval or waiting)
  bool waiting = false;          ///< stiffening, but waiting for T − δ ≥ min_available
  int intervals = 0;             ///< stiffening intervals started since the last soften()
};

class VariableStiffness {
 public:
  /// Validates (compliant ≤ nominal per DOF, tank bounds); throws ConfigError.
  explicit VariableStiffness(const VariableStiffnessParams& p);
  /// Nominal stiffness, full tank (T(0)), not stiffening.
  void reset() noexcept;
  /// The operator grasped: K_d drops to the compliant value at once. The spring energy this
  /// releases at the error `error` [m; rad], ½ Σ (k_i − k_i,c) x̃_i², is stored (γ = φ when
  /// K̇_d ≤ 0, eq. 4.9). Stops a stiffening in progress. invalid_input for a non-finite error
  /// (K_d still drops; nothing is stored).
  Status soften(const Vec6& error) noexcept;
  /// The operator released: start restoring the nominal stiffness (eq. 4.27 intervals).
  void begin_stiffening() noexcept;
  /// One period of dt (s): stores `dissipated_power` (W, P_D ≥ 0) for dt, then, while
  /// stiffening, raises K_d along the plan, paying ½ Σ Δk_i x̃_i² at the current `error`.
  /// ok; limited (the tank paid less than the plan asked); invalid_input (NaN/Inf or negative
  /// input, bad dt: nothing changes, out describes the current state).
  Status update(const Vec6& error, double dissipated_power, double dt, StiffnessOutput& out) noexcept;

  const Vec6& stiffness() const noexcept { return k_; }
  bool at_nominal() const noexcept { return (k_.array() >= p_.nominal.array()).all(); }
  bool stiffening() const noexcept { return stiffening_; }
  const EnergyTank& tank() const noexcept { return tank_; }
  const VariableStiffnessParams& params() const noexcept { return p_; }
  /// Right-hand side of eq. 4.27 for the available energy `available` = T(t_i) − δ (J):
  /// the largest k̇_i (N/m/s) an interval may plan.
  double rate_bound(double available) const noexcept;
  /// The current state without a new period (stored/drawn: those of the last period).
  void current(StiffnessOutput& out) const noexcept;
  /// current(), for a caller that reports the state again within the period, after soften():
  /// the energy soften() stored is reported now (in `stored` and the tank level alike) and not
  /// again by the next update(), so that each period's books close (T − T_prev = stored − drawn).
  void report_now(StiffnessOutput& out) noexcept;

 private:
  VariableStiffnessParams p_;
  EnergyTank tank_;
  Vec6 k_{Vec6::Zero()};
  Vec6 rate_{Vec6::Zero()};  // k̇ of the current interval
  Vec6 target_{Vec6::Zero()};  // k at the end of the current interval
  double bound_ = 0.0;       // eq. 4.27 at t_i
  double left_ = 0.0;        // s left in the current interval
  bool stiffening_ = false, in_interval_ = false;
  int intervals_ = 0;
  double stored_ = 0.0, drawn_ = 0.0;  // this period
  double pending_ = 0.0;               // stored by soften() since the last update()
};

}  // namespace tandem::interaction
