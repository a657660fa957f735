// OE-DTW: the incremental column equals a full recomputation at every step; no allocation;
// exact prefixes match exactly; time-warped executions give good remaining-time estimates.
#include "tandem/scheduling/oe_dtw.hpp"

#include <cmath>
#include <cstdio>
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

// Known answers worked out by hand (points on the x axis, so d(i, j) = |q_i − r_j|; 1-based
// g(i, j) as in oe_dtw.hpp). Each comment lists the column after that sample and the open-end
// costs g(n, j) / (n + j).
Vec3 x(double v) { return Vec3(v, 0.0, 0.0); }
std::vector<Vec3> on_x(std::initializer_list<double> v) {
  std::vector<Vec3> out;
  for (double a : v) out.push_back(x(a));
  return out;
}

TEST(OeDtw, KnownAnswerForAQueryThatFollowsTheReference) {
  // r = 0 1 2 3, times 0 1 2 3 s.
  OeDtw dtw(on_x({0, 1, 2, 3}), {0.0, 1.0, 2.0, 3.0});
  OeDtwEstimate e;
  // q1 = 0: d = 0 1 2 3; g = 0, 0+1, 1+2, 3+3 = 0 1 3 6; /2 /3 /4 /5 -> j* = 1 (cost 0).
  ASSERT_EQ(dtw.update(x(0), 0.0, e), Status::ok);
  EXPECT_EQ(dtw.column(), (std::vector<double>{0, 1, 3, 6}));
  EXPECT_EQ(e.match, 0);
  EXPECT_EQ(e.cost, 0.0);
  EXPECT_EQ(e.remaining_nominal, 3.0);
  EXPECT_EQ(e.remaining, 3.0);  // nothing done yet: rate 1
  // q2 = 1 at 2 s (half the reference's pace): d = 1 0 1 2;
  // g(2,1) = 0+1 = 1; g(2,2) = min(1+0, 0+2·0, 1+0) = 0; g(2,3) = min(3+1, 1+2·1, 0+1) = 1;
  // g(2,4) = min(6+2, 3+2·2, 1+2) = 3 -> 1/3 0/4 1/5 3/6 -> j* = 2 (0-based 1), cost 0.
  ASSERT_EQ(dtw.update(x(1), 2.0, e), Status::ok);
  EXPECT_EQ(dtw.column(), (std::vector<double>{1, 0, 1, 3}));
  EXPECT_EQ(e.match, 1);
  EXPECT_EQ(e.cost, 0.0);
  EXPECT_DOUBLE_EQ(e.progress, 1.0 / 3.0);
  EXPECT_EQ(e.remaining_nominal, 2.0);
  EXPECT_EQ(e.remaining, 4.0);  // 2 s of reference left at the observed pace 2 s / 1 s
}

TEST(OeDtw, KnownAnswerForASkippedSampleAndAQueryBeyondTheEnd) {
  OeDtw dtw(on_x({0, 1, 2, 3}), {0.0, 1.0, 2.0, 3.0});
  OeDtwEstimate e;
  dtw.update(x(0), 0.0, e);  // g = 0 1 3 6 (as above)
  // q2 = 2 (the person skipped r_2): d = 2 1 0 1; g(2,1) = 0+2 = 2; g(2,2) = min(1+1, 0+2, 2+1)
  // = 2; g(2,3) = min(3+0, 1+0, 2+0) = 1; g(2,4) = min(6+1, 3+2, 1+1) = 2
  // -> 2/3 2/4 1/5 2/6 -> j* = 3 (0-based 2), cost 0.2: the diagonal step costs 2d, here 0.
  dtw.update(x(2), 1.0, e);
  EXPECT_EQ(dtw.column(), (std::vector<double>{2, 2, 1, 2}));
  EXPECT_EQ(e.match, 2);
  EXPECT_DOUBLE_EQ(e.cost, 0.2);
  // q3 = 5, beyond the end: d = 5 4 3 2; g(3,1) = 2+5 = 7; g(3,2) = min(2+4, 2+8, 7+4) = 6;
  // g(3,3) = min(1+3, 2+6, 6+3) = 4; g(3,4) = min(2+2, 1+4, 4+2) = 4 -> 7/4 6/5 4/6 4/7
  // -> j* = 4 (the end), progress 1, nothing left.
  dtw.update(x(5), 2.0, e);
  EXPECT_EQ(dtw.column(), (std::vector<double>{7, 6, 4, 4}));
  EXPECT_EQ(e.match, 3);
  EXPECT_DOUBLE_EQ(e.cost, 4.0 / 7.0);
  EXPECT_EQ(e.progress, 1.0);
  EXPECT_EQ(e.remaining, 0.0);
}

TEST(OeDtw, KnownAnswerForAPauseAtTheStart) {
  // r = 0 1 2 at 0 1 2 s; the person waits at the start (three samples at 0), then moves on.
  OeDtw dtw(on_x({0, 1, 2}), {0.0, 1.0, 2.0});
  OeDtwEstimate e;
  // q1 = 0: g = 0 1 3. q2 = 0: g(2,1) = 0; g(2,2) = min(1+1, 0+2, 0+1) = 1; g(2,3) =
  // min(3+2, 1+4, 1+2) = 3. q3 = 0: the same column 0 1 3. All match j* = 1: progress 0.
  for (int k = 0; k < 3; ++k) {
    dtw.update(x(0), k, e);
    EXPECT_EQ(dtw.column(), (std::vector<double>{0, 1, 3})) << "sample " << k + 1;
    EXPECT_EQ(e.match, 0);
    EXPECT_EQ(e.remaining, 2.0);  // no progress yet: the nominal remainder, rate 1
  }
  // q4 = 1 at 3 s: d = 1 0 1; g(4,1) = 0+1 = 1; g(4,2) = min(1+0, 0+0, 1+0) = 0;
  // g(4,3) = min(3+1, 1+2, 0+1) = 1 -> 1/5 0/6 1/7 -> j* = 2 (0-based 1), cost 0.
  dtw.update(x(1), 3.0, e);
  EXPECT_EQ(dtw.column(), (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(e.match, 1);
  EXPECT_EQ(e.cost, 0.0);
  // The pause makes the observed pace 3 s per reference second: 1 s left becomes 3 s, although
  // a person who now goes on at the reference pace needs 1 s. The rate estimate assumes a
  // uniform pace; see LineSimulation's within-task pace for what this costs on a line.
  EXPECT_EQ(e.remaining_nominal, 1.0);
  EXPECT_EQ(e.remaining, 3.0);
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

TEST(OeDtw, SlowerAndFasterExecutionsScaleTheRemainingTime) {
  // A smooth 10 s reference at 10 Hz; the person does it 1.5 times slower (15 s) or 0.7 times
  // (7 s), with 3 mm tracker noise, five noise seeds each.
  auto path = [](double s) -> Vec3 {
    return Vec3(0.3 * std::sin(2.0 * s), 0.2 * std::cos(3.0 * s), 0.1 * s);
  };
  std::vector<Vec3> ref;
  for (int j = 0; j <= 100; ++j) ref.push_back(path(0.1 * j));
  OeDtw dtw(ref, stamps(101, 0.1));
  double worst_all = 0.0;
  for (double scale : {1.5, 0.7})
    for (std::uint32_t seed = 1; seed <= 5; ++seed) {
      std::mt19937 rng(seed);
      std::normal_distribution<double> noise(0.0, 0.003);
      OeDtwEstimate e;
      dtw.reset();
      double worst = 0.0;
      const double total = 10.0 * scale;
      const int n = static_cast<int>(std::lround(total / 0.1));
      for (int k = 0; k <= n; ++k) {
        const double t = 0.1 * k;  // wall time of the execution
        dtw.update(path(t / scale) + Vec3(noise(rng), noise(rng), noise(rng)), t, e);
        if (t >= 0.2 * total && t <= 0.8 * total)
          worst = std::max(worst, std::abs(e.remaining - (total - t)));
      }
      worst_all = std::max(worst_all, worst);
      // remaining = (T - tau) e / tau for a match at reference time tau after e s: at 20 % into
      // the slower execution (tau = 2 s, e = 3 s, T = 10 s) one reference sample (0.1 s) of
      // match error moves it by e T / tau^2 x 0.1 = 0.75 s. 0.6 s asks for less than a sample
      // there (measured worst 0.455 s over both paces and the five seeds).
      EXPECT_LT(worst, 0.6) << "scale " << scale << " seed " << seed;
      EXPECT_GT(e.progress, 0.95) << "scale " << scale << " seed " << seed;
    }
  std::printf("[ measured ] worst remaining-time error over 20-80 %%: %.3f s\n", worst_all);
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
