#include "tandem/motion/path_join.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/so3.hpp"

namespace tandem::motion {
namespace {

// A retained path: a smooth curve in 3-D, N samples.
MatX retained(int n) {
  MatX y(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    y(i, 0) = 0.4 + 0.3 * s;
    y(i, 1) = 0.1 * std::sin(2.0 * M_PI * s);
    y(i, 2) = 0.3 + 0.05 * std::cos(M_PI * s);
  }
  return y;
}

// The reference solve itself, on a case with a known optimum: a straight retained path released
// on it with its own step. Then y = y_rtn has Δ²y = 0 and meets both constraints, so it is the
// minimum (cost 0) and both multipliers are zero; a wrong sign or row in the KKT matrix moves it.
TEST(PathJoin, DenseKktSolveKeepsAStraightPathReleasedOnIt) {
  const int n = 30;
  MatX r(n, 2);
  for (int i = 0; i < n; ++i) r.row(i) << 0.1 + 0.01 * i, -0.2 + 0.003 * i;
  const VecX last = r.row(0).transpose();
  const VecX prev = (2.0 * r.row(0) - r.row(1)).transpose();  // one step before, on the line
  MatX lambda;
  const MatX y = dense_join_kkt(r, prev, last, equivalent_epsilon(2.0, 0.3, 0.01), &lambda);
  EXPECT_LT((y - r).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(lambda.cwiseAbs().maxCoeff(), 1e-6);
  // Released 1 cm off the line: the optimum starts there (first constraint), no longer y_rtn.
  VecX off = last;
  off[1] += 0.01;
  const MatX y_off = dense_join_kkt(r, prev + (off - last), off, 2.0);
  EXPECT_LT((y_off.row(0).transpose() - off).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((y_off - r).cwiseAbs().maxCoeff(), 0.005);
  EXPECT_THROW(dense_join_kkt(r.topRows(2), prev, last, 2.0), ConfigError);
}

TEST(PathJoin, MatchesADenseKktSolveOnSmallProblems) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 0.1);
  // ε up to 2·30⁴ = 1.6e6: the thesis's ε = 2 at 0.3 s carried over to a 10 ms spacing.
  for (int n : {3, 4, 5, 8, 17, 40, 120}) {
    for (double eps : {0.1, 2.0, 50.0, equivalent_epsilon(2.0, 0.3, 0.01)}) {
      MatX r(n, 2);
      for (int i = 0; i < r.size(); ++i) r(i) = g(rng);
      const VecX prev = (VecX(2) << g(rng), g(rng)).finished();
      const VecX last = (VecX(2) << g(rng), g(rng)).finished();
      PathJoiner joiner(PathJoinParams{eps}, n, 2);
      MatX y(n, 2);
      ASSERT_EQ(joiner.solve(r, prev, last, y), Status::ok);
      MatX lambda;
      const MatX ref = dense_join_kkt(r, prev, last, eps, &lambda);
      for (int c = 0; c < 2; ++c) {
        // κ(I + εDᵀD) ≤ 1 + 16ε: 2.6e7 for the largest ε, so both solves agree to ~1e-9 there.
        const double tol = eps > 1e3 ? 5e-9 : 1e-10;
        EXPECT_LT((y.col(c) - ref.col(c)).cwiseAbs().maxCoeff(), tol)
            << "n " << n << " eps " << eps;
        EXPECT_LT((joiner.multipliers().col(c) - lambda.col(c)).cwiseAbs().maxCoeff(),
                  1e-8 * (1.0 + lambda.col(c).cwiseAbs().maxCoeff()))
            << "n " << n << " eps " << eps;
        EXPECT_LT(std::abs(y(0, c) - last[c]), 1e-12);
        EXPECT_LT(std::abs((prev[c] - last[c]) - (y(0, c) - y(1, c))), 1e-12);
      }
    }
  }
}

TEST(PathJoin, MeetsTheConstraintsAndReachesTheRetainedPath) {
  const int n = 500;
  const MatX r = retained(n);
  // Released 3 cm off the old path, moving along −y (direction unlike the old path's).
  const VecX last = (VecX(3) << r(0, 0), r(0, 1) + 0.03, r(0, 2) - 0.01).finished();
  const VecX prev = last + (VecX(3) << -0.001, 0.004, 0.0).finished();
  const MatX y = join_path(r, prev, last);
  EXPECT_LT((y.row(0).transpose() - last).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(((prev - last) - (y.row(0) - y.row(1)).transpose()).cwiseAbs().maxCoeff(), 1e-9);
  // Tail: the retained path is reached. What remains is the ε-smoothing of its own curvature
  // (the same with no correction at all: release on the path with its direction).
  const VecX r0 = r.row(0).transpose();
  const VecX r_before = 2.0 * r.row(0).transpose() - r.row(1).transpose();
  const MatX smooth = join_path(r, r_before, r0);
  const double tail = (y.bottomRows(n / 2) - r.bottomRows(n / 2)).cwiseAbs().maxCoeff();
  const double tail_vs_smooth =
      (y.bottomRows(n / 2) - smooth.bottomRows(n / 2)).cwiseAbs().maxCoeff();
  const double start_gap = (y.row(0) - r.row(0)).norm();
  EXPECT_GT(start_gap, 0.03);
  EXPECT_LT(tail, 1e-5);             // ε-smoothing of y_rtn, ~2e-6 m here
  EXPECT_LT(tail_vs_smooth, 1e-12);  // the correction's effect has vanished
  // The gap has decayed to 0.1 % within 30 samples for ε = 2.
  const double gap_at_30 = (y.row(30) - smooth.row(30)).norm();
  EXPECT_LT(gap_at_30, 1e-3 * start_gap);
  RecordProperty("tail_error_m", std::to_string(tail));
}

TEST(PathJoin, LargerEpsilonJoinsLaterWithLessCurvature) {
  const int n = 200;
  const MatX r = retained(n);
  const VecX last = (VecX(3) << r(0, 0), r(0, 1) + 0.05, r(0, 2)).finished();
  const VecX prev = last;  // at rest
  // Join length: samples until the gap stays below 0.1 % of the initial 5 cm (the gap to the
  // solution without a correction, i.e. leaving out the ε-smoothing of y_rtn itself).
  const VecX r_before = 2.0 * r.row(0).transpose() - r.row(1).transpose();
  auto join_length = [&](double eps) {
    const MatX y = join_path(r, prev, last, PathJoinParams{eps});
    const MatX smooth = join_path(r, r_before, r.row(0).transpose(), PathJoinParams{eps});
    int len = n;
    for (int i = n - 1; i >= 0; --i) {
      if ((y.row(i) - smooth.row(i)).norm() > 5e-5) break;
      len = i;
    }
    return len;
  };
  const int l05 = join_length(0.5), l2 = join_length(2.0), l50 = join_length(50.0);
  EXPECT_LT(l05, l2);
  EXPECT_LT(l2, l50);
  EXPECT_LT(l50, n / 2);
  std::printf(
      "[ numbers  ] join length (samples to 0.1 %% of the gap): eps 0.5: %d, 2: %d, 50: %d\n", l05,
      l2, l50);
  // ε → 0: the optimum is y_rtn itself beyond the two fixed samples.
  const MatX y0 = join_path(r, prev, last, PathJoinParams{1e-9});
  EXPECT_LT((y0.bottomRows(n - 2) - r.bottomRows(n - 2)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(PathJoin, EquivalentEpsilonKeepsTheShapeAtAFinerSampling) {
  // Same continuous problem sampled at 0.3 s (ε = 2, the thesis) and at 0.1 s (ε scaled).
  const double T = 9.0;
  auto path = [](double t) -> double { return 0.2 * std::sin(0.5 * t); };
  auto solve = [&](double h, double eps) {
    const int n = static_cast<int>(std::lround(T / h)) + 1;
    MatX r(n, 1);
    for (int i = 0; i < n; ++i) r(i, 0) = path(i * h);
    const VecX last = (VecX(1) << 0.05).finished();
    const VecX prev = (VecX(1) << 0.05 - 0.02 * h).finished();  // release speed 0.02 m/s
    return join_path(r, prev, last, PathJoinParams{eps});
  };
  const MatX coarse = solve(0.3, 2.0);
  const MatX fine = solve(0.1, equivalent_epsilon(2.0, 0.3, 0.1));
  double e = 0.0;
  for (Eigen::Index i = 0; i < coarse.rows(); ++i)
    e = std::max(e, std::abs(coarse(i, 0) - fine(3 * i, 0)));
  EXPECT_LT(e, 0.1 * 0.05);  // within 10 % of the 5 cm initial gap
  EXPECT_DOUBLE_EQ(equivalent_epsilon(2.0, 0.3, 0.1), 2.0 * 81.0);
}

TEST(PathJoin, SolveIsAllocationFreeAndRejectsBadInput) {
  const int n = 300;
  const MatX r = retained(n);
  const VecX last = r.row(0).transpose() + Vec3(0.0, 0.02, 0.0);
  const VecX prev = last;
  PathJoiner joiner(PathJoinParams{}, 500, 3);
  MatX y(n, 3);
  MatX y_small(200, 3);
  const MatX r_small = r.topRows(200);
  VecX nan = last;
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  const MatX r_big = MatX::Zero(501, 3);
  MatX y_big(501, 3);
  {
    MallocGuard guard;
    EXPECT_EQ(joiner.solve(r, prev, last, y), Status::ok);
    EXPECT_EQ(joiner.solve(r_small, prev, last, y_small), Status::ok);  // refactorises, N changed
    EXPECT_EQ(joiner.solve(r, nan, last, y), Status::invalid_input);
    EXPECT_EQ(joiner.solve(r_big, prev, last, y_big), Status::invalid_input);  // > max_samples
    EXPECT_EQ(joiner.solve(r, prev, last, y_small), Status::invalid_input);    // wrong out size
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_THROW(join_path(r.topRows(2), prev, last), ConfigError);
  EXPECT_THROW(join_path(r, nan, last), ConfigError);
  EXPECT_THROW(PathJoiner(PathJoinParams{0.0}, 10, 1), ConfigError);
  EXPECT_THROW(PathJoiner(PathJoinParams{}, 2, 1), ConfigError);
}

TEST(PathJoin, PosePathStartsAtTheReleasePoseWithTheReleaseRotation) {
  const int n = 100;
  const MatX r = retained(n);
  std::vector<Pose> rtn(n);
  for (int i = 0; i < n; ++i) {
    rtn[i].position = r.row(i).transpose();
    rtn[i].orientation = quat_exp(Vec3(0.0, 0.0, 0.5 * i / (n - 1.0)));
  }
  Pose release;
  release.position = rtn[0].position + Vec3(0.0, 0.03, 0.0);
  release.orientation = quat_exp(Vec3(0.1, 0.0, 0.2));
  Pose prev;
  prev.position = release.position - Vec3(0.002, 0.0, 0.0);
  prev.orientation = quat_exp(Vec3(0.098, 0.0, 0.199));
  const std::vector<Pose> y = join_pose_path(rtn, prev, release);
  ASSERT_EQ(y.size(), rtn.size());
  EXPECT_LT((y[0].position - release.position).norm(), 1e-9);
  EXPECT_LT(quat_log(y[0].orientation * release.orientation.conjugate()).norm(), 1e-9);
  // Same rotation step as the release: y1 ∘ y0⁻¹ = y0 ∘ prev⁻¹ in the release chart.
  const Vec3 step_prev = quat_log(release.orientation * prev.orientation.conjugate());
  const Vec3 step_opt = quat_log(y[1].orientation * y[0].orientation.conjugate());
  EXPECT_LT((step_prev - step_opt).norm(), 1e-6);
  // Positions are exactly the per-axis join; orientations reach the retained ones.
  VecX pp(3), pl(3);
  pp = prev.position;
  pl = release.position;
  const MatX yp = join_path(r, pp, pl);
  for (int i = 0; i < n; ++i) EXPECT_LT((y[i].position - yp.row(i).transpose()).norm(), 1e-12);
  EXPECT_LT(quat_log(y.back().orientation * rtn.back().orientation.conjugate()).norm(), 1e-5);
}

}  // namespace
}  // namespace tandem::motion
