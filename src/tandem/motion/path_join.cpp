#include "tandem/motion/path_join.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/LU>

#include "tandem/core/so3.hpp"

namespace tandem::motion {

namespace {

// Entry (i, i − off) of H = I + ε DᵀD (N × N, D the (N − 2) × N second difference), off = 0, 1, 2.
double h_entry(int n, double eps, int i, int off) noexcept {
  // Row r of D has [1, −2, 1] at columns r, r+1, r+2 (r = 0..n−3). (DᵀD)_{i,i−off} =
  // Σ_r D_{r,i} D_{r,i−off}.
  const double coef[3] = {1.0, -2.0, 1.0};
  double s = 0.0;
  const int j = i - off;
  for (int r = std::max(0, i - 2); r <= std::min(n - 3, j); ++r) {
    const int a = i - r;
    const int b = j - r;
    if (a >= 0 && a <= 2 && b >= 0 && b <= 2) s += coef[a] * coef[b];
  }
  return (off == 0 ? 1.0 : 0.0) + eps * s;
}

}  // namespace

double equivalent_epsilon(double epsilon_ref, double period_ref, double period) noexcept {
  const double r = period_ref / period;
  return epsilon_ref * r * r * r * r;
}

PathJoiner::PathJoiner(const PathJoinParams& p, int max_samples, int dof)
    : p_(p), max_n_(max_samples), dof_(dof) {
  validate_params(p_, "PathJoinParams");
  if (max_samples < 3)
    throw ConfigError("PathJoiner", "max_samples", std::to_string(max_samples),
                      "at least 3 samples");
  if (dof < 1) throw ConfigError("PathJoiner", "dof", std::to_string(dof), "at least 1 DOF");
  band_ = MatX::Zero(4, max_n_);
  rhs_ = VecX::Zero(max_n_);
  lambda_ = MatX::Zero(2, dof_);
}

Status PathJoiner::solve(const Eigen::Ref<const MatX>& y_rtn,
                         const Eigen::Ref<const VecX>& release_prev,
                         const Eigen::Ref<const VecX>& release, Eigen::Ref<MatX> y_opt) noexcept {
  const int n = static_cast<int>(y_rtn.rows());
  if (n < 3 || n > max_n_ || y_rtn.cols() != dof_ || release_prev.size() != dof_ ||
      release.size() != dof_ || y_opt.rows() != n || y_opt.cols() != dof_)
    return Status::invalid_input;
  if (!y_rtn.allFinite() || !release_prev.allFinite() || !release.allFinite())
    return Status::invalid_input;
  const double eps = p_.epsilon;
  const int nf = n - 2;  // free unknowns y[2..n−1] (0-based)
  if (factored_n_ != n) {
    // Banded Cholesky of H_ff = H[2.., 2..]: L with diagonal l0, sub-diagonals l1, l2.
    for (int i = 0; i < nf; ++i) {
      const int gi = i + 2;
      const double a2 = i >= 2 ? h_entry(n, eps, gi, 2) : 0.0;
      const double a1 = i >= 1 ? h_entry(n, eps, gi, 1) : 0.0;
      const double a0 = h_entry(n, eps, gi, 0);
      const double l2 = i >= 2 ? a2 / band_(0, i - 2) : 0.0;
      const double l1 =
          i >= 1 ? (a1 - (i >= 2 ? l2 * band_(1, i - 1) : 0.0)) / band_(0, i - 1) : 0.0;
      const double d = a0 - l1 * l1 - l2 * l2;
      if (!(d > 0.0) || !std::isfinite(d)) {
        factored_n_ = -1;
        return Status::fault;
      }
      band_(0, i) = std::sqrt(d);
      band_(1, i) = l1;                 // L(i, i−1)
      band_(2, i) = l2;                 // L(i, i−2)
      band_(3, i) = 1.0 / band_(0, i);  // substitutions multiply instead of divide
    }
    factored_n_ = n;
  }
  // Entries of H coupling the free rows to the fixed y[0], y[1].
  const double h20 = h_entry(n, eps, 2, 2);
  const double h21 = h_entry(n, eps, 2, 1);
  const double h31 = n > 3 ? h_entry(n, eps, 3, 2) : 0.0;
  for (int c = 0; c < dof_; ++c) {
    // Constraints: y[0] = y_cr[N]; y[0] − y[1] = y_cr[N−1] − y_cr[N].
    const double y0 = release[c];
    const double y1 = 2.0 * release[c] - release_prev[c];
    for (int i = 0; i < nf; ++i) rhs_[i] = y_rtn(i + 2, c);
    rhs_[0] -= h20 * y0 + h21 * y1;
    if (nf > 1) rhs_[1] -= h31 * y1;
    // Forward substitution L z = rhs.
    for (int i = 0; i < nf; ++i) {
      double s = rhs_[i];
      if (i >= 1) s -= band_(1, i) * rhs_[i - 1];
      if (i >= 2) s -= band_(2, i) * rhs_[i - 2];
      rhs_[i] = s * band_(3, i);
    }
    // Back substitution Lᵀ y = z.
    for (int i = nf - 1; i >= 0; --i) {
      double s = rhs_[i];
      if (i + 1 < nf) s -= band_(1, i + 1) * rhs_[i + 1];
      if (i + 2 < nf) s -= band_(2, i + 2) * rhs_[i + 2];
      rhs_[i] = s * band_(3, i);
    }
    y_opt(0, c) = y0;
    y_opt(1, c) = y1;
    for (int i = 0; i < nf; ++i) y_opt(i + 2, c) = rhs_[i];
    // Multipliers from the first two KKT rows: Aᵀλ = 2 (y_rtn − H y), rows 0 and 1.
    // (H y)_0 and (H y)_1 with the band (rows 0, 1 touch columns 0..3).
    auto hy = [&](int row) -> double {
      double s = 0.0;
      for (int col = std::max(0, row - 2); col <= std::min(n - 1, row + 2); ++col) {
        const int hi = std::max(row, col);
        const int off = std::abs(row - col);
        s += h_entry(n, eps, hi, off) * y_opt(col, c);
      }
      return s;
    };
    const double g0 = 2.0 * (y_rtn(0, c) - hy(0));
    const double g1 = 2.0 * (y_rtn(1, c) - hy(1));
    // Aᵀ rows: row 0 = [1, 1], row 1 = [0, −1]  (λ1 for y0 = a, λ2 for y0 − y1 = b).
    lambda_(1, c) = -g1;
    lambda_(0, c) = g0 - lambda_(1, c);
  }
  return Status::ok;
}

MatX join_path(const MatX& y_rtn, const VecX& release_prev, const VecX& release,
               const PathJoinParams& p) {
  if (y_rtn.rows() < 3)
    throw ConfigError("join_path", "y_rtn", fmt::format("{} samples", y_rtn.rows()),
                      "at least 3 samples of the retained path");
  if (release_prev.size() != y_rtn.cols() || release.size() != y_rtn.cols())
    throw ConfigError("join_path", "release",
                      fmt::format("{}/{} entries", release_prev.size(), release.size()),
                      fmt::format("{} entries (the DOFs of y_rtn)", y_rtn.cols()));
  if (!y_rtn.allFinite() || !release_prev.allFinite() || !release.allFinite())
    throw ConfigError("join_path", "y_rtn/release", "NaN/Inf", "finite values");
  PathJoiner joiner(p, static_cast<int>(y_rtn.rows()), static_cast<int>(y_rtn.cols()));
  MatX y_opt(y_rtn.rows(), y_rtn.cols());
  if (joiner.solve(y_rtn, release_prev, release, y_opt) != Status::ok)
    throw ConfigError("join_path", "epsilon", fmt::format("{}", p.epsilon),
                      "a value for which the KKT system can be factorised");
  return y_opt;
}

MatX dense_join_kkt(const MatX& y_rtn, const VecX& release_prev, const VecX& release,
                    double epsilon, MatX* lambda) {
  const auto n = y_rtn.rows(), d = y_rtn.cols();
  if (n < 3 || release_prev.size() != d || release.size() != d)
    throw ConfigError(
        "dense_join_kkt", "y_rtn/release",
        fmt::format("{} x {}, {}/{} entries", n, d, release_prev.size(), release.size()),
        "at least 3 samples and the release samples with the DOFs of y_rtn");
  MatX D = MatX::Zero(n - 2, n);  // second difference
  for (Eigen::Index i = 0; i + 2 < n; ++i) {
    D(i, i) = 1.0;
    D(i, i + 1) = -2.0;
    D(i, i + 2) = 1.0;
  }
  MatX K = MatX::Zero(n + 2, n + 2);
  K.topLeftCorner(n, n) = 2.0 * (MatX::Identity(n, n) + epsilon * D.transpose() * D);
  K(n, 0) = 1.0;      // y[0] = y_cr[N]
  K(n + 1, 0) = 1.0;  // y[0] − y[1] = y_cr[N−1] − y_cr[N]
  K(n + 1, 1) = -1.0;
  K.topRightCorner(n, 2) = K.bottomLeftCorner(2, n).transpose();
  MatX rhs(n + 2, d);
  rhs.topRows(n) = 2.0 * y_rtn;
  rhs.row(n) = release.transpose();
  rhs.row(n + 1) = (release_prev - release).transpose();
  const MatX sol = K.fullPivLu().solve(rhs);
  if (lambda) *lambda = sol.bottomRows(2);
  return sol.topRows(n);
}

std::vector<Pose> join_pose_path(const std::vector<Pose>& y_rtn, const Pose& release_prev,
                                 const Pose& release, const PathJoinParams& p) {
  const auto n = static_cast<Eigen::Index>(y_rtn.size());
  MatX y(n, 6);
  const Quat q_ref_inv = release.orientation.normalized().conjugate();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Pose& X = y_rtn[static_cast<std::size_t>(k)];
    y.block<1, 3>(k, 0) = X.position.transpose();
    y.block<1, 3>(k, 3) = quat_log(X.orientation * q_ref_inv).transpose();
  }
  VecX prev(6), last(6);
  prev << release_prev.position, quat_log(release_prev.orientation * q_ref_inv);
  last << release.position, Vec3::Zero();
  const MatX y_opt = join_path(y, prev, last, p);
  std::vector<Pose> out(y_rtn.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    Pose& X = out[static_cast<std::size_t>(k)];
    X.position = y_opt.block<1, 3>(k, 0).transpose();
    X.orientation =
        (quat_exp(y_opt.block<1, 3>(k, 3).transpose()) * release.orientation).normalized();
  }
  return out;
}

}  // namespace tandem::motion
