#pragma once
/// Optimal joining of a manual correction to the retained path, thesis eq. (4.30) (after
/// the thesis's ref. [60]), per DOF:
///
///   minimise   ‖y_rtn − y_opt‖² + ε ‖Δ² y_opt‖²,   (Δ² y)[i] = y[i] − 2 y[i+1] + y[i+2]
///   subject to y_opt[1] = y_cr[N]                      (start at the release point)
///              y_cr[N−1] − y_cr[N] = y_opt[1] − y_opt[2]   (with the release direction)
///
/// y_rtn: N samples of the old (DMP) path from the corresponding point to the end; y_cr[N] the
/// release point, y_cr[N−1] the correction sample one spacing before it. Equality constraints
/// only, so the KKT system
///
///   [ 2(I + ε DᵀD)  Aᵀ ] [ y ]   [ 2 y_rtn ]        A = [ e1ᵀ ; e1ᵀ − e2ᵀ ]
///   [ A             0  ] [ λ ] = [ b       ],       b = [ y_cr[N] ; y_cr[N−1] − y_cr[N] ]
///
/// is solved exactly: the constraints fix y[1] and y[2]; the remaining rows are the SPD
/// pentadiagonal system (I + ε DᵀD)_ff y_f = y_rtn_f − (I + ε DᵀD)_fc y_c, solved by a banded
/// Cholesky factorisation in O(N) (bandwidth 2), and λ follows from the first two rows. The
/// tests compare with a dense solve of the full KKT matrix (dense_join_kkt).
///
/// ε acts per sample: the join shortens (in samples) as ε falls; the error to y_rtn decays by
/// about 0.6 per sample for ε = 2. The thesis uses ε = 2 with its recording period of 0.3 s
/// (sec. 4.6): sample y_rtn (and pick y_cr[N−1]) at that spacing, or keep the continuous shape
/// at a finer spacing with equivalent_epsilon(). The spacing of y_cr[N−1] → y_cr[N] must be
/// that of y_rtn for the second constraint to carry the release velocity, not just its direction.

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::motion {

struct PathJoinParams {
  double epsilon = 2.0;  ///< ε, 1 (per sample): curvature weight, thesis sec. 4.6: ε = 2

  template <class V>
  void visit(V& v) {
    v("epsilon", epsilon, Range::positive());
  }
};

/// ε that keeps the joined shape (in time) of ε_ref at sample spacing `period_ref` when sampling
/// at `period` instead: ε_ref · (period_ref / period)⁴ (Δ² scales as spacing², the sums as
/// 1/spacing). E.g. the thesis's ε = 2 at 0.3 s.
double equivalent_epsilon(double epsilon_ref, double period_ref, double period) noexcept;

/// Reusable solver with buffers sized at construction: solve() is allocation-free.
class PathJoiner {
 public:
  /// Up to `max_samples` (≥ 3) samples of `dof` (≥ 1) DOFs; throws ConfigError otherwise or for
  /// params out of range.
  PathJoiner(const PathJoinParams& p, int max_samples, int dof);

  /// y_opt (N × dof, preallocated by the caller) from y_rtn (N × dof, 3 ≤ N ≤ max_samples) and
  /// the last two correction samples. No allocation. invalid_input (y_opt untouched) for wrong
  /// sizes or non-finite input; fault if the factorisation fails (cannot for ε > 0).
  Status solve(const Eigen::Ref<const MatX>& y_rtn, const Eigen::Ref<const VecX>& release_prev,
               const Eigen::Ref<const VecX>& release, Eigen::Ref<MatX> y_opt) noexcept;

  /// Lagrange multipliers λ (2 × dof) of the last solve, for the KKT check.
  const MatX& multipliers() const noexcept { return lambda_; }
  const PathJoinParams& params() const noexcept { return p_; }
  int max_samples() const noexcept { return max_n_; }
  int dof() const noexcept { return dof_; }

 private:
  PathJoinParams p_;
  int max_n_ = 0, dof_ = 0;
  MatX band_;  // factorised band (4 × max_n): diagonal, sub-diagonals 1 and 2, 1/diagonal
  VecX rhs_;
  MatX lambda_;
  int factored_n_ = -1;
};

/// Convenience: allocates a PathJoiner and solves; y_rtn is N × d, the release samples d.
/// Throws ConfigError for bad sizes or non-finite input.
MatX join_path(const MatX& y_rtn, const VecX& release_prev, const VecX& release,
               const PathJoinParams& p = {});

/// Eq. (4.30) the slow, direct way, as the reference that PathJoiner is checked against (its
/// tests, the coaching runner's check): the full dense KKT system above, [2H Aᵀ; A 0][y; λ] =
/// [2 y_rtn; b] with H = I + ε DᵀD, built as it stands and solved by LU with full pivoting,
/// O(N³) (PathJoiner eliminates the constraints and factorises the band instead). y_rtn N × d
/// (N ≥ 3), the release samples d entries; returns y_opt (N × d) and, if `lambda` is given, the
/// multipliers (2 × d). Allocates; throws ConfigError for bad sizes.
MatX dense_join_kkt(const MatX& y_rtn, const VecX& release_prev, const VecX& release,
                    double epsilon, MatX* lambda = nullptr);

/// Eq. (4.30) for poses (y ∈ R⁶ as in the thesis): positions per axis; orientations as
/// rotation vectors log(q q̄_release) in the chart centred at the release orientation (valid
/// for rotations below π from it), joined, and mapped back with exp.
std::vector<Pose> join_pose_path(const std::vector<Pose>& y_rtn, const Pose& release_prev,
                                 const Pose& release, const PathJoinParams& p = {});

}  // namespace tandem::motion
