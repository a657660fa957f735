#include "tandem/app/anova.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace tandem::app {
namespace {

// The sums of squares equal those of least-squares fits (a second method): SS_error is the
// residual of the additive model y = mu + a_r + b_c, SS_cols the residual increase when the
// column effects are dropped. The p-value for 2 column degrees of freedom has the closed form
// P(F > f) = (1 + 2 f / d2)^(-d2 / 2).
TEST(TwoWayAnova, MatchesLeastSquaresAndTheClosedFormFTail) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int R = 12, C = 3;
  std::vector<std::vector<double>> y(R, std::vector<double>(C));
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) y[r][c] = 0.3 * r + 0.8 * c + noise(rng);
  const TwoWayAnova a = two_way_anova(y);

  const auto residual = [&](bool with_cols) {
    const int p = 1 + (R - 1) + (with_cols ? C - 1 : 0);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(R * C, p);
    Eigen::VectorXd b(R * C);
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) {
        const int i = r * C + c;
        X(i, 0) = 1;
        if (r > 0) X(i, r) = 1;
        if (with_cols && c > 0) X(i, R - 1 + c) = 1;
        b[i] = y[r][c];
      }
    const Eigen::VectorXd beta = X.colPivHouseholderQr().solve(b);
    return (X * beta - b).squaredNorm();
  };
  const double ss_full = residual(true), ss_no_cols = residual(false);
  EXPECT_NEAR(a.ss_error, ss_full, 1e-9);
  EXPECT_NEAR(a.ss_cols, ss_no_cols - ss_full, 1e-9);
  EXPECT_EQ(a.df_error, (R - 1) * (C - 1));
  const double d2 = a.df_error;
  EXPECT_NEAR(a.p_cols, std::pow(1 + 2 * a.f_cols / d2, -d2 / 2), 1e-10);
  EXPECT_LT(a.p_cols, 0.05);  // the column effect is there
}

// Under "no effect" the p-values are uniform: about 5 % of them fall below 0.05.
TEST(TwoWayAnova, PValuesAreCalibratedUnderNoEffectAndBadInputThrows) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  int low_rows = 0, low_cols = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    std::vector<std::vector<double>> y(30, std::vector<double>(3));
    for (auto& row : y)
      for (double& v : row) v = noise(rng);
    const TwoWayAnova a = two_way_anova(y);
    low_rows += a.p_rows < 0.05;
    low_cols += a.p_cols < 0.05;
  }
  EXPECT_NEAR(low_rows / double(trials), 0.05, 0.015);
  EXPECT_NEAR(low_cols / double(trials), 0.05, 0.015);
  EXPECT_THROW(two_way_anova({{1, 2}}), std::invalid_argument);
  EXPECT_THROW(two_way_anova({{1, 2}, {3}}), std::invalid_argument);
  EXPECT_THROW(two_way_anova({{1, 2}, {3, NAN}}), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::app
