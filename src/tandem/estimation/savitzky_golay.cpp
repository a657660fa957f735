#include "tandem/estimation/savitzky_golay.hpp"

#include <cmath>
#include <string>

#include <Eigen/QR>

namespace tandem::estimation {

SavitzkyGolay::SavitzkyGolay(const SavitzkyGolayParams& p) : p_(p) {
  validate_params(p_, "SavitzkyGolayParams");
  const int n = p_.window;
  if (n < p_.order + 1)
    throw ConfigError("SavitzkyGolayParams", "window", std::to_string(n),
                      "at least order + 1 = " + std::to_string(p_.order + 1));
  if (p_.derivative > p_.order)
    throw ConfigError("SavitzkyGolayParams", "derivative", std::to_string(p_.derivative),
                      "at most order = " + std::to_string(p_.order));
  if (p_.lag >= n)
    throw ConfigError("SavitzkyGolayParams", "lag", std::to_string(p_.lag),
                      "-1 (centre) or 0.." + std::to_string(n - 1));
  lag_ = p_.lag < 0 ? (n - 1) / 2 : p_.lag;

  // Sample i (0 = oldest) sits at z_i = i − (n − 1 − lag) samples from the evaluation point.
  // Positions are scaled by h = max|z| so the Vandermonde matrix stays well conditioned.
  const int m = p_.order + 1;
  double h = 1.0;
  for (int i = 0; i < n; ++i) h = std::max(h, std::abs(double(i - (n - 1 - lag_))));
  MatX A(n, m);
  for (int i = 0; i < n; ++i) {
    const double z = (i - (n - 1 - lag_)) / h;
    double pw = 1.0;
    for (int j = 0; j < m; ++j, pw *= z) A(i, j) = pw;
  }
  // Row d of the pseudo-inverse: the d-th polynomial coefficient as a function of the samples.
  const MatX pinv = A.colPivHouseholderQr().solve(MatX::Identity(n, n));
  double fact = 1.0;
  for (int k = 2; k <= p_.derivative; ++k) fact *= k;
  const double scale = fact / std::pow(h * p_.sample_period, p_.derivative);
  c_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) c_[static_cast<std::size_t>(i)] = scale * pinv(p_.derivative, i);
}

double SavitzkyGolay::apply(const double* x) const noexcept {
  double y = 0.0;
  for (std::size_t i = 0; i < c_.size(); ++i) y += c_[i] * x[i];
  return y;
}

Vec3 SavitzkyGolay::apply(const Vec3* x) const noexcept {
  Vec3 y = Vec3::Zero();
  for (std::size_t i = 0; i < c_.size(); ++i) y += c_[i] * x[i];
  return y;
}

SavitzkyGolayStream3::SavitzkyGolayStream3(const SavitzkyGolayParams& p)
    : filter_(p),
      ring_(static_cast<std::size_t>(filter_.window()), Vec3::Zero()),
      ordered_(static_cast<std::size_t>(filter_.window()), Vec3::Zero()) {}

bool SavitzkyGolayStream3::push(const Vec3& x) noexcept {
  const int n = filter_.window();
  ring_[static_cast<std::size_t>(head_)] = x;
  head_ = (head_ + 1) % n;
  if (count_ < n) ++count_;
  if (count_ < n) return false;
  for (int i = 0; i < n; ++i)
    ordered_[static_cast<std::size_t>(i)] = ring_[static_cast<std::size_t>((head_ + i) % n)];
  value_ = filter_.apply(ordered_.data());
  return true;
}

void SavitzkyGolayStream3::reset() noexcept {
  head_ = 0;
  count_ = 0;
  value_.setZero();
}

}  // namespace tandem::estimation
