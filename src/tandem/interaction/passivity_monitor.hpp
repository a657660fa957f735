#pragma once
/// Independent passivity check of an admittance port with an energy tank, thesis eq. (3.24):
/// the energy that came in through the port bounds the energy stored in the admittance and
/// the tank,
///
///     E_in(t) = Σ_k F_kᵀ ẋ_k Δt_k  ≥  H(t) − H(0) + T(t) − T(0),   H = ½ ẋᵀ M ẋ,
///
/// at every sample. It is computed only from the port signals a run logs (the wrench F given
/// to the admittance, its velocity ẋ over the step, the inertia M of that step, the tank
/// energy T after it), never from the tank's own books, so a tank whose bookkeeping is wrong
/// (a wrong sign, a draw that is not charged) makes it fail.
///
/// Discrete port: the admittance's set-point moves by ẋ_k Δt_k in step k, so the port energy
/// of the step is F_kᵀ ẋ_k Δt_k (docs/energy-tank-and-index.md, "Discrete passivity").
///
/// Tolerance (rounding only): a sample violates when the margin E_in − ΔH − ΔT is below
/// −(absolute + relative · W), W = Σ |F_kᵀ ẋ_k Δt_k| + H(t) + H(0) + T(t) + T(0) the energy
/// turned over. Every term carries a relative rounding error of a few 1e-16, and a sum of
/// N ≤ 1e6 of them at most N·1e-16 of W: the defaults (1e-12 J, 1e-9) leave a factor 10 over
/// that, and are a million times below the millijoules a wrong tank moves.

#include "tandem/core/types.hpp"

namespace tandem::interaction {

struct PassivityMonitorParams {
  double absolute_tolerance = 1e-12;  ///< J
  double relative_tolerance = 1e-9;   ///< of the energy turned over, W
};

class PassivityMonitor {
 public:
  explicit PassivityMonitor(const PassivityMonitorParams& p = {});
  /// Starts the books at the state before the first step: velocity ẋ(0) [m/s; rad/s], inertia
  /// M(0) [kg; kg·m²], tank energy T(0) [J] (0 for an admittance without a tank).
  void reset(const Vec6& velocity, const Vec6& inertia, double tank) noexcept;
  /// One step of dt (s): wrench F [N; N·m] applied during the step, velocity ẋ after it, the
  /// inertia M of the step, the tank energy T after it. Returns true if eq. (3.24) holds at this
  /// sample within the tolerance. Non-finite input counts as a violation (the books stop
  /// changing for that sample).
  bool add(const Vec6& wrench, const Vec6& velocity, const Vec6& inertia, double tank, double dt) noexcept;

  /// E_in − (H − H(0)) − (T − T(0)) at the last sample (J); ≥ −tolerance() when it holds.
  double margin() const noexcept { return margin_; }
  /// The smallest margin over all samples (J); +inf before the first.
  double worst_margin() const noexcept { return worst_margin_; }
  /// The tolerance at the last sample (J).
  double tolerance() const noexcept { return tolerance_; }
  /// Samples at which eq. (3.24) failed (beyond the tolerance, or non-finite input).
  long violations() const noexcept { return violations_; }
  long samples() const noexcept { return samples_; }
  /// Index (0-based) of the first failing sample, −1 if none.
  long first_violation() const noexcept { return first_violation_; }
  double port_energy() const noexcept { return port_energy_; }  ///< E_in, J
  double storage() const noexcept { return storage_; }          ///< H at the last sample, J
  const PassivityMonitorParams& params() const noexcept { return p_; }

 private:
  PassivityMonitorParams p_;
  double storage0_ = 0, tank0_ = 0, storage_ = 0, tank_ = 0;
  double port_energy_ = 0, turnover_ = 0;
  double margin_ = 0, worst_margin_ = 0, tolerance_ = 0;
  long violations_ = 0, samples_ = 0, first_violation_ = -1;
};

}  // namespace tandem::interaction
