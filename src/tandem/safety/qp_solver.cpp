#include "tandem/safety/qp_solver.hpp"
#include "tandem/core/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tandem::safety {

namespace {

// Cholesky pivots below this fraction of the largest diagonal entry of H mean "not positive
// definite" (condition numbers beyond ~1e14 leave no correct digit in the solution).
constexpr double kPivotTolerance = 1e-14;
// Relative size of a row's component outside the span of the active normals below which the
// warm start does not take it (see solve()).
constexpr double kWarmDependence = 1e-6;

template <class M>
bool all_finite(const M& a) noexcept {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (!std::isfinite(a(i, j))) return false;
  return true;
}

}  // namespace

QpSolver::QpSolver(const QpSolverParams& p) : p_(p) {
  validate_params(p_, "QpSolverParams");
  const int n = p_.max_variables;
  const int m = p_.max_constraints;
  J_ = Eigen::MatrixXd::Zero(n, n);
  R_ = Eigen::MatrixXd::Zero(n, n);
  N_ = Eigen::MatrixXd::Zero(n, std::max(m, 1));
  b_ = Eigen::VectorXd::Zero(std::max(m, 1));
  norm_ = Eigen::VectorXd::Zero(std::max(m, 1));
  x_ = Eigen::VectorXd::Zero(n);
  x0_ = Eigen::VectorXd::Zero(n);
  z_ = Eigen::VectorXd::Zero(n);
  dv_ = Eigen::VectorXd::Zero(n);
  r_ = Eigen::VectorXd::Zero(n);
  u_ = Eigen::VectorXd::Zero(n);
  w_ = Eigen::VectorXd::Zero(n);
  active_.assign(static_cast<std::size_t>(n), -1);
  is_active_.assign(static_cast<std::size_t>(std::max(m, 1)), 0);
  active_set_.reserve(static_cast<std::size_t>(n));
  lambda_by_m_.resize(static_cast<std::size_t>(m) + 1);
  for (int k = 0; k <= m; ++k) lambda_by_m_[static_cast<std::size_t>(k)] = Eigen::VectorXd::Zero(k);
}

const Eigen::VectorXd& QpSolver::multipliers() const noexcept {
  return lambda_by_m_[static_cast<std::size_t>(lambda_m_)];
}

void QpSolver::reset() noexcept {
  active_set_.clear();
  lambda_m_ = 0;
}

// d_ = Jᵀ nₚ; z_ = J₂ d₂ (primal step direction, in the null space of the active normals);
// r_ = R⁻¹ d₁ (change of the active multipliers per unit step).
void QpSolver::compute_step(int n, int p) noexcept {
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += J_(i, j) * N_(i, p);
    dv_(j) = s;
  }
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = q_; j < n; ++j) s += J_(i, j) * dv_(j);
    z_(i) = s;
  }
  for (int k = q_ - 1; k >= 0; --k) {
    double s = dv_(k);
    for (int j = k + 1; j < q_; ++j) s -= R_(k, j) * r_(j);
    r_(k) = s / R_(k, k);
  }
}

// Appends the constraint whose dv_ = Jᵀnₚ was computed last: Givens rotations from the
// bottom zero dv_(q+1..n−1) (applied to the columns of J), then dv_(0..q) is column q of R.
bool QpSolver::add_constraint(int n, double dependence) noexcept {
  double d1 = 0.0, d2 = 0.0;
  for (int j = 0; j < n; ++j) (j < q_ ? d1 : d2) += dv_(j) * dv_(j);
  if (q_ >= n || !(std::sqrt(d2) > dependence * std::sqrt(d1 + d2))) return false;
  for (int j = n - 1; j > q_; --j) {
    const double a = dv_(j - 1), b = dv_(j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h, s = b / h;
    dv_(j - 1) = h;
    dv_(j) = 0.0;
    for (int i = 0; i < n; ++i) {
      const double ja = J_(i, j - 1), jb = J_(i, j);
      J_(i, j - 1) = c * ja + s * jb;
      J_(i, j) = -s * ja + c * jb;
    }
  }
  for (int i = 0; i <= q_; ++i) R_(i, q_) = dv_(i);
  ++q_;
  return true;
}

// Removes active position k: shift the columns of R left and rotate the Hessenberg result
// back to triangular, applying the same rotations to the columns of J. u_ shifts with it.
void QpSolver::delete_constraint(int n, int k) noexcept {
  is_active_[static_cast<std::size_t>(active_[static_cast<std::size_t>(k)])] = 0;
  for (int j = k; j < q_ - 1; ++j) {
    active_[static_cast<std::size_t>(j)] = active_[static_cast<std::size_t>(j) + 1];
    u_(j) = u_(j + 1);
    for (int i = 0; i <= j + 1; ++i) R_(i, j) = R_(i, j + 1);
  }
  --q_;
  for (int j = k; j < q_; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h, s = b / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q_; ++col) {
      const double ra = R_(j, col), rb = R_(j + 1, col);
      R_(j, col) = c * ra + s * rb;
      R_(j + 1, col) = -s * ra + c * rb;
    }
    for (int i = 0; i < n; ++i) {
      const double ja = J_(i, j), jb = J_(i, j + 1);
      J_(i, j) = c * ja + s * jb;
      J_(i, j + 1) = -s * ja + c * jb;
    }
  }
  for (int i = 0; i < n; ++i) R_(i, q_) = 0.0;
}

// Minimum of the objective on {x : nᵢᵀx = bᵢ, i active}: with Jᵀ N_A = [R; 0],
// x = x₀ + J₁ R⁻ᵀ w, u = R⁻¹ R⁻ᵀ w, w = b_A − N_Aᵀ x₀ (x₀ = −H⁻¹g, u the multipliers of
// H x + g = N_A u).
void QpSolver::equality_point(int n) noexcept {
  for (int k = 0; k < q_; ++k) {
    const int row = active_[static_cast<std::size_t>(k)];
    double s = b_(row);
    for (int i = 0; i < n; ++i) s -= N_(i, row) * x0_(i);
    for (int j = 0; j < k; ++j) s -= R_(j, k) * w_(j);  // forward solve Rᵀ w = (b − Nᵀx₀)
    w_(k) = s / R_(k, k);
  }
  for (int i = 0; i < n; ++i) {
    double s = x0_(i);
    for (int k = 0; k < q_; ++k) s += J_(i, k) * w_(k);
    x_(i) = s;
  }
  for (int k = q_ - 1; k >= 0; --k) {
    double s = w_(k);
    for (int j = k + 1; j < q_; ++j) s -= R_(k, j) * u_(j);
    u_(k) = s / R_(k, k);
  }
}

QpResult QpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                         const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::MatrixXd>& C,
                         const Eigen::Ref<const Eigen::VectorXd>& d,
                         Eigen::Ref<Eigen::VectorXd> x) noexcept {
  QpResult res;
  const int n = static_cast<int>(H.rows());
  const int m = static_cast<int>(C.rows());
  // ---- Input checks: sizes, finiteness. Nothing of the solver's state changes before this.
  if (n < 1 || n > p_.max_variables || H.cols() != n || g.size() != n || x.size() != n ||
      m > p_.max_constraints || (m > 0 && C.cols() != n) || d.size() != m || !all_finite(H) ||
      !all_finite(g) || !all_finite(C) || !all_finite(d)) {
    res.status = Status::invalid_input;
    return res;
  }

  // ---- H = L Lᵀ (lower triangle of H), stored in R_ for now; then J = L⁻ᵀ (upper).
  double max_diag = 0.0;
  for (int i = 0; i < n; ++i) max_diag = std::max(max_diag, std::abs(H(i, i)));
  for (int j = 0; j < n; ++j) {
    double piv = H(j, j);
    for (int k = 0; k < j; ++k) piv -= R_(j, k) * R_(j, k);
    if (!(piv > kPivotTolerance * max_diag)) {
      res.status = Status::invalid_input;
      return res;
    }
    const double ljj = std::sqrt(piv);
    R_(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      double s = H(i, j);
      for (int k = 0; k < j; ++k) s -= R_(i, k) * R_(j, k);
      R_(i, j) = s / ljj;
    }
  }
  // L⁻¹ column by column (forward substitution on eᵢ), J = (L⁻¹)ᵀ: J(i, j) = L⁻¹(j, i).
  for (int c = 0; c < n; ++c) {
    for (int i = 0; i < n; ++i) {
      if (i < c) {
        J_(c, i) = 0.0;
        continue;
      }
      double s = (i == c) ? 1.0 : 0.0;
      for (int k = c; k < i; ++k) s -= R_(i, k) * J_(c, k);
      J_(c, i) = s / R_(i, i);
    }
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) R_(i, j) = 0.0;

  // ---- Normalised constraints nᵢᵀx ≥ bᵢ with nᵢ = −cᵢ/‖cᵢ‖, bᵢ = −dᵢ/‖cᵢ‖.
  for (int i = 0; i < m; ++i) {
    double s = 0.0;
    for (int j = 0; j < n; ++j) s += C(i, j) * C(i, j);
    const double nrm = std::sqrt(s);
    norm_(i) = nrm;
    is_active_[static_cast<std::size_t>(i)] = 0;
    if (nrm > 0.0) {
      for (int j = 0; j < n; ++j) N_(j, i) = -C(i, j) / nrm;
      b_(i) = -d(i) / nrm;
    } else if (d(i) < -p_.tolerance * (1.0 + std::abs(d(i)))) {
      res.status = Status::infeasible;  // 0 ≤ dᵢ < 0
      return res;
    }
  }

  // ---- Unconstrained minimum x₀ = −J Jᵀ g.
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int i = 0; i <= j; ++i) s += J_(i, j) * g(i);
    w_(j) = s;
  }
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = i; j < n; ++j) s += J_(i, j) * w_(j);
    x0_(i) = -s;
  }
  q_ = 0;

  // ---- Warm start: factorise the previous active set, take its equality-constrained
  // minimum, and drop rows until all multipliers are ≥ 0 (then x is optimal for the active
  // rows as inequalities: a valid starting point of the dual method).
  if (warm_start_) {
    for (const int row : active_set_) {
      if (row >= m || norm_(row) == 0.0 || is_active_[static_cast<std::size_t>(row)]) continue;
      compute_step(n, row);
      // Nearly dependent rows are left to the dual iterations (a stricter test than theirs,
      // so that the equality point below is computed from a well-conditioned R).
      if (!add_constraint(n, kWarmDependence)) continue;
      active_[static_cast<std::size_t>(q_ - 1)] = row;
      is_active_[static_cast<std::size_t>(row)] = 1;
    }
    while (q_ > 0) {
      equality_point(n);
      int worst = -1;
      double most_negative = 0.0;
      for (int k = 0; k < q_; ++k)
        if (u_(k) < most_negative) {
          most_negative = u_(k);
          worst = k;
        }
      if (worst < 0) break;
      delete_constraint(n, worst);
    }
    res.warm_start_constraints = q_;
  }
  if (q_ == 0) x_.head(n) = x0_.head(n);

  // ---- Dual iterations (Goldfarb–Idnani steps 1–3).
  for (;;) {
    // Step 1: the most violated row (beyond the tolerance), or done.
    double xmax = 0.0;
    for (int i = 0; i < n; ++i) xmax = std::max(xmax, std::abs(x_(i)));
    int p = -1;
    double worst_violation = 0.0;
    for (int i = 0; i < m; ++i) {
      if (is_active_[static_cast<std::size_t>(i)] || norm_(i) == 0.0) continue;
      double s = -b_(i);
      for (int j = 0; j < n; ++j) s += N_(j, i) * x_(j);
      const double violation = -s - p_.tolerance * (1.0 + std::abs(b_(i)) + xmax);
      if (violation > worst_violation) {
        worst_violation = violation;
        p = i;
      }
    }
    if (p < 0) break;  // all rows satisfied: optimal

    // Step 2: move towards making row p active; partial steps drop blocking rows.
    double u_plus = 0.0;  // multiplier of p
    for (;;) {
      if (res.iterations >= p_.max_iterations) {
        res.status = Status::not_converged;
        return res;
      }
      compute_step(n, p);
      double s_p = -b_(p);
      double ztn = 0.0, dnorm2 = 0.0;
      for (int j = 0; j < n; ++j) {
        s_p += N_(j, p) * x_(j);
        ztn += z_(j) * N_(j, p);
        dnorm2 += dv_(j) * dv_(j);
      }
      double d2 = 0.0;
      for (int j = q_; j < n; ++j) d2 += dv_(j) * dv_(j);
      // Full step t2 (primal), unless nₚ depends on the active normals (z = 0).
      const bool dependent = !(std::sqrt(d2) > p_.tolerance * std::sqrt(dnorm2));
      // (s_p < 0 here; the max() only guards against rounding making it ≥ 0.)
      const double t2 = dependent ? kInf : std::max(0.0, -s_p / ztn);
      // Partial step t1: the first active multiplier that reaches 0.
      double t1 = kInf;
      int l = -1;
      for (int k = 0; k < q_; ++k)
        if (r_(k) > 0.0) {
          const double ratio = u_(k) / r_(k);
          if (ratio < t1) {
            t1 = ratio;
            l = k;
          }
        }
      const double t = std::min(t1, t2);
      if (t == kInf) {  // the dual is unbounded in this direction
        res.status = Status::infeasible;
        return res;
      }
      for (int k = 0; k < q_; ++k) u_(k) -= t * r_(k);
      u_plus += t;
      ++res.iterations;
      if (!dependent)
        for (int j = 0; j < n; ++j) x_(j) += t * z_(j);
      if (t2 <= t1) {                            // full step: p becomes active
        if (!add_constraint(n, p_.tolerance)) {  // cannot fail after the test above
          res.status = Status::not_converged;
          return res;
        }
        active_[static_cast<std::size_t>(q_ - 1)] = p;
        is_active_[static_cast<std::size_t>(p)] = 1;
        u_(q_ - 1) = u_plus;
        break;
      }
      delete_constraint(n, l);  // partial step: row l leaves, p is tried again
    }
  }

  // ---- Success: publish x, the multipliers of the original rows and the active set.
  res.status = Status::ok;
  res.active_constraints = q_;
  x = x_.head(n);
  Eigen::VectorXd& lambda = lambda_by_m_[static_cast<std::size_t>(m)];
  lambda.setZero();
  active_set_.resize(static_cast<std::size_t>(q_));
  for (int k = 0; k < q_; ++k) {
    const int row = active_[static_cast<std::size_t>(k)];
    lambda(row) = std::max(0.0, u_(k)) / norm_(row);
    active_set_[static_cast<std::size_t>(k)] = row;
  }
  lambda_m_ = m;
  double obj = 0.0;
  for (int j = 0; j < n; ++j) {
    double hx = H(j, j) * x_(j);
    for (int i = j + 1; i < n; ++i) hx += 2.0 * H(i, j) * x_(i);  // lower triangle only
    obj += x_(j) * (0.5 * hx + g(j));
  }
  res.objective = obj;
  return res;
}

}  // namespace tandem::safety
