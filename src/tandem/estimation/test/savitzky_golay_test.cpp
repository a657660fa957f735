#include "tandem/estimation/savitzky_golay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::estimation {
namespace {

SavitzkyGolay make(int window, int order, int derivative, double dt = 1.0, int lag = -1) {
  SavitzkyGolayParams p;
  p.window = window;
  p.order = order;
  p.derivative = derivative;
  p.sample_period = dt;
  p.lag = lag;
  return SavitzkyGolay(p);
}

void expect_coefficients(const SavitzkyGolay& f, const std::vector<double>& num, double den) {
  ASSERT_EQ(f.coefficients().size(), num.size());
  for (std::size_t i = 0; i < num.size(); ++i)
    EXPECT_NEAR(f.coefficients()[i], num[i] / den, 1e-12) << "coefficient " << i;
}

// Closed-form tables of Savitzky & Golay (1964), also in Press et al., Numerical Recipes §14.8.
TEST(SavitzkyGolay, MatchesTheClassicTables) {
  expect_coefficients(make(5, 2, 0), {-3, 12, 17, 12, -3}, 35);
  expect_coefficients(make(7, 2, 0), {-2, 3, 6, 7, 6, 3, -2}, 21);
  expect_coefficients(make(9, 2, 0), {-21, 14, 39, 54, 59, 54, 39, 14, -21}, 231);
  expect_coefficients(make(5, 2, 1), {-2, -1, 0, 1, 2}, 10);
  expect_coefficients(make(7, 2, 1), {-3, -2, -1, 0, 1, 2, 3}, 28);
  expect_coefficients(make(5, 2, 2), {2, -1, -2, -1, 2}, 7);
  expect_coefficients(make(7, 3, 1), {22, -67, -58, 0, 58, 67, -22}, 252);
  expect_coefficients(make(7, 4, 0), {5, -30, 75, 131, 75, -30, 5}, 231);
  // Cubic smoothing equals quadratic smoothing at the centre (odd terms vanish by symmetry).
  expect_coefficients(make(5, 3, 0), {-3, 12, 17, 12, -3}, 35);
}

TEST(SavitzkyGolay, EndPointFirstDerivativeIsTheBackwardFormula) {
  // Quadratic through 3 points evaluated at the newest: (x0 − 4 x1 + 3 x2) / 2T.
  expect_coefficients(make(3, 2, 1, 1.0, 0), {1, -4, 3}, 2);
  // Line through 2 points: the backward difference.
  expect_coefficients(make(2, 1, 1, 0.5, 0), {-1, 1}, 0.5);
}

TEST(SavitzkyGolay, DerivativesOfPolynomialsAreExact) {
  // Independent truth: the analytic derivatives of a random polynomial of degree ≤ order,
  // for every lag, derivative and sample period.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int order = 0; order <= 5; ++order) {
    for (int window : {order + 1, order + 4, 2 * order + 7}) {
      const double dt = 1.0 / 30.0;
      std::vector<double> a(static_cast<std::size_t>(order + 1));
      for (double& ai : a) ai = u(rng);
      auto poly_deriv = [&](double t, int d) {
        double s = 0.0;
        for (int j = d; j <= order; ++j) {
          double f = 1.0;
          for (int k = 0; k < d; ++k) f *= j - k;
          s += a[static_cast<std::size_t>(j)] * f * std::pow(t, j - d);
        }
        return s;
      };
      for (int d = 0; d <= order; ++d) {
        for (int lag = 0; lag < window; ++lag) {
          const auto f = make(window, order, d, dt, lag);
          const double t0 = 0.3;  // time of the oldest sample
          std::vector<double> x(static_cast<std::size_t>(window));
          for (int i = 0; i < window; ++i)
            x[static_cast<std::size_t>(i)] = poly_deriv(t0 + i * dt, 0);
          const double t_eval = t0 + (window - 1 - lag) * dt;
          const double truth = poly_deriv(t_eval, d);
          EXPECT_NEAR(f.apply(x.data()), truth, 1e-7 * (1.0 + std::abs(truth)))
              << "order " << order << " window " << window << " d " << d << " lag " << lag;
        }
      }
    }
  }
}

TEST(SavitzkyGolay, CentredLagIsHalfTheWindow) {
  EXPECT_EQ(make(9, 2, 1).delay(), 4);
  EXPECT_EQ(make(11, 2, 1).delay(), 5);
  EXPECT_NEAR(make(9, 2, 1, 1.0 / 30.0).delay_seconds(), 4.0 / 30.0, 1e-15);
  EXPECT_EQ(make(9, 2, 1, 1.0, 0).delay(), 0);
}

TEST(SavitzkyGolay, RejectsImpossibleShapes) {
  EXPECT_THROW(make(2, 2, 0), ConfigError);          // window < order + 1
  EXPECT_THROW(make(5, 2, 3), ConfigError);          // derivative > order
  EXPECT_THROW(make(5, 2, 1, 1.0, 5), ConfigError);  // lag ≥ window
  EXPECT_THROW(make(5, 2, 1, 0.0), ConfigError);     // sample period
  EXPECT_THROW(make(5, 2, 1, std::nan("")), ConfigError);
}

TEST(SavitzkyGolay, StreamDifferentiatesALineAfterTheWindowFillsAndAllocatesNothing) {
  SavitzkyGolayParams p;  // 9-sample quadratic velocity at 30 Hz
  SavitzkyGolayStream3 s(p);
  const Vec3 v(0.3, -0.2, 0.1);
  int k = 0;
  {
    MallocGuard guard;
    for (; k < 8; ++k) EXPECT_FALSE(s.push(Vec3(1.0, 2.0, 3.0) + v * (k / 30.0)));
    for (; k < 40; ++k) {
      ASSERT_TRUE(s.push(Vec3(1.0, 2.0, 3.0) + v * (k / 30.0)));
      EXPECT_NEAR((s.value() - v).norm(), 0.0, 1e-12);
    }
    EXPECT_EQ(guard.count(), 0);
  }
  s.reset();
  EXPECT_FALSE(s.ready());
  EXPECT_FALSE(s.push(Vec3::Zero()));
}

TEST(SavitzkyGolay, StreamMatchesTheBatchFilterOnNoise) {
  SavitzkyGolayParams p;
  p.window = 7;
  p.order = 3;
  SavitzkyGolayStream3 s(p);
  SavitzkyGolay f(p);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec3> xs;
  for (int k = 0; k < 30; ++k) {
    xs.emplace_back(n(rng), n(rng), n(rng));
    const bool ready = s.push(xs.back());
    if (k >= 6) {
      ASSERT_TRUE(ready);
      const Vec3 batch = f.apply(&xs[static_cast<std::size_t>(k - 6)]);
      EXPECT_NEAR((s.value() - batch).norm(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace tandem::estimation
