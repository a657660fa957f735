// OE-DTW: the incremental column equals a full recomputation at every step; no allocation;
// exact prefixes match exactly; time-warped executions give good remaining-time estimates.
#include "tandem/scheduling/oe_dtw.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::scheduling {
namespace {

/// Full open-end DTW of query[0..n) against ref, from scratch (the whole n x m matrix).
struct FullResult {
  std::vector<double> last_row;
  int match;
};
FullResult full_oe_dtw(const std::vector<Vec3>& q, std::size_t n, const std::vector<Vec3>& r) {
  const std::size_t m = r.size();
  std::vector<std::vector<double>> g(n, std::vector<double>(m, 0.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      const double d = (q[i] - r[j]).norm();
      if (i == 0 && j == 0)
        g[i][j] = 2.0 * d;
      else if (i == 0)
        g[i][j] = g[i][j - 1] + d;
      else if (j == 0)
        g[i][j] = g[i - 1][j] + d;
      else
        g[i][j] = std::min({g[i - 1][j] + d, g[i - 1][j - 1] + 2.0 * d, g[i][j - 1] + d});
    }
  int best = 0;
  double bc = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < m; ++j) {
    const double c = g[n - 1][j] / static_cast<double>(n + j + 1);
    if (c < bc) bc = c, best = static_cast<int>(j);
  }
  return {g[n - 1], best};
}

std::vector<Vec3> random_walk(std::mt19937& rng, std::size_t n, double step) {
  std::normal_distribution<double> g(0.0, step);
  std::vector<Vec3> out(n);
  Vec3 p = Vec3::Zero();
  for (auto& s : out) {
    p += Vec3(g(rng), g(rng), g(rng));
    s = p;
  }
  return out;
}

std::vector<double> stamps(std::size_t n, double dt) {
  std::vector<double> t(n);
  for (std::size_t j = 0; j < n; ++j) t[j] = static_cast<double>(j) * dt;
  return t;
}

TEST(OeDtw, IncrementalEqualsFullRecomputationAtEveryStep) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 6; ++trial) {
    const std::size_t m = 20 + static_cast<std::size_t>(trial) * 7;
    const auto ref = random_walk(rng, m, 0.02);
    // Query: the reference warped and noisy for odd trials, an unrelated walk for even ones.
    std::vector<Vec3> q;
    std::normal_distribution<double> noise(0.0, 0.005);
    if (trial % 2) {
      for (double s = 0; s < static_cast<double>(m) - 1; s += 0.7)
        q.push_back(ref[static_cast<std::size_t>(s)] + Vec3(noise(rng), noise(rng), noise(rng)));
    } else {
      q = random_walk(rng, m, 0.02);
    }
    OeDtw dtw(ref, stamps(m, 0.1));
    OeDtwEstimate e;
    for (std::size_t n = 1; n <= q.size(); ++n) {
      ASSERT_EQ(dtw.update(q[n - 1], 0.1 * static_cast<double>(n), e), Status::ok);
      const FullResult f = full_oe_dtw(q, n, ref);
      ASSERT_EQ(e.match, f.match) << "trial " << trial << " step " << n;
      for (std::size_t j = 0; j < m; ++j)
        ASSERT_EQ(dtw.column()[j], f.last_row[j]) << "trial " << trial << " step " << n;
    }
  }
}

TEST(OeDtw, ExactPrefixMatchesItsLastSample) {
  std::mt19937 rng(1);
  const auto ref = random_walk(rng, 50, 0.05);
  OeDtw dtw(ref, stamps(50, 0.2));
  OeDtwEstimate e;
  for (int n = 1; n <= 50; ++n) {
    dtw.update(ref[static_cast<std::size_t>(n - 1)], 0.2 * (n - 1), e);
    EXPECT_EQ(e.match, n - 1);
    EXPECT_NEAR(e.progress, (n - 1) / 49.0, 1e-12);
    EXPECT_NEAR(e.remaining_nominal, 0.2 * (50 - n), 1e-9);
    EXPECT_NEAR(e.cost, 0.0, 1e-15);
  }
}

TEST(OeDtw, SlowerExecutionScalesTheRemainingTime) {
  // A smooth 10 s reference at 10 Hz; the person does it 1.5 times slower (15 s), with noise.
  auto path = [](double s) -> Vec3 {
    return Vec3(0.3 * std::sin(2.0 * s), 0.2 * std::cos(3.0 * s), 0.1 * s);
  };
  std::vector<Vec3> ref;
  for (int j = 0; j <= 100; ++j) ref.push_back(path(0.1 * j));
  OeDtw dtw(ref, stamps(101, 0.1));
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.003);
  OeDtwEstimate e;
  double worst = 0.0;
  for (int k = 0; k <= 150; ++k) {
    const double t = 0.1 * k;  // wall time of the slower execution
    dtw.update(path(t / 1.5) + Vec3(noise(rng), noise(rng), noise(rng)), t, e);
    const double truth = 15.0 - t;
    if (t >= 3.0 && t <= 12.0) worst = std::max(worst, std::abs(e.remaining - truth));
  }
  EXPECT_LT(worst, 1.0);  // s, over 20-80 % of the task
  EXPECT_GT(e.progress, 0.95);
}

TEST(OeDtw, UpdateDoesNotAllocateAndSkipsNaN) {
  std::mt19937 rng(3);
  const auto ref = random_walk(rng, 1000, 0.01);
  OeDtw dtw(ref, stamps(1000, 0.01));
  OeDtwEstimate e;
  long count = 0;
  {
    MallocGuard g;
    for (int k = 0; k < 200; ++k) dtw.update(ref[static_cast<std::size_t>(k * 3)], 0.03 * k, e);
    count = g.count();
  }
  EXPECT_EQ(count, 0);
  const OeDtwEstimate before = e;
  EXPECT_EQ(dtw.update(Vec3(std::nan(""), 0, 0), 3.0, e), Status::invalid_input);
  EXPECT_EQ(e.match, before.match);
  EXPECT_EQ(dtw.query_size(), 200);
  dtw.reset();
  EXPECT_EQ(dtw.query_size(), 0);
}

TEST(OeDtw, RejectsBadReferences) {
  EXPECT_THROW(OeDtw({}, {}), ConfigError);
  EXPECT_THROW(OeDtw({Vec3::Zero(), Vec3::Ones()}, {0.0, 0.0}), ConfigError);
  EXPECT_THROW(OeDtw({Vec3::Zero()}, {0.0, 1.0}), ConfigError);
}

}  // namespace
}  // namespace tandem::scheduling
