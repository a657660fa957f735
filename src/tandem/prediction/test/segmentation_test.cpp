#include "tandem/prediction/segmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/prediction/minimum_jerk.hpp"

namespace tandem::prediction {
namespace {

constexpr double kDt = 1.0 / 30.0;

/// Rest, one minimum-jerk reach of D m in T s starting at sample `onset`, rest.
Vec3 sample(int k, int onset, double T, double D) {
  return Vec3(1.0, 0.0, 0.0) + Vec3(D, 0, 0) * minimum_jerk_shape((k - onset) * kDt / T);
}

TEST(Segmentation, DetectsStartAndStopWithTheFilterDelayCompensated) {
  SegmentationParams p;  // default: the thesis's plain compensation, first = detection − D
  ASSERT_EQ(p.max_backtrack, 0);
  SubmovementSegmenter seg(p);
  const int onset = 40;
  const double T = 1.0, D = 0.5;
  // Independent truth: the analytic speed D/T · 30 τ²(1 − τ)² crosses 0.2 m/s at τ_s; a
  // noise-free quadratic SG filter sees (almost) that speed D samples late.
  auto speed = [&](int k) {
    const double tau = (k - onset) * kDt / T;
    return tau <= 0 || tau >= 1 ? 0.0 : D / T * 30 * tau * tau * (1 - tau) * (1 - tau);
  };
  int first_true_above = -1, last_true_above = -1;
  for (int k = onset; k < onset + 40; ++k)
    if (speed(k) > 0.2) {
      if (first_true_above < 0) first_true_above = k;
      last_true_above = k;
    }
  long started_at = -1, first = -1, stopped_at = -1, last = -1;
  for (int k = 0; k < 120; ++k) {
    const SegmentEvent ev = seg.push(k, sample(k, onset, T, D));
    if (ev.started) {
      started_at = k;
      first = ev.first_sample;
    }
    if (ev.stopped) {
      stopped_at = k;
      last = ev.last_sample;
    }
  }
  ASSERT_GE(started_at, 0);
  EXPECT_EQ(seg.delay(), 4);
  EXPECT_EQ(first, started_at - 4);
  EXPECT_NEAR(first, first_true_above, 1);  // the SG speed lags the true one by < 1 sample
  ASSERT_GE(stopped_at, 0);
  EXPECT_NEAR(last, last_true_above + 1, 1);  // below 0.15 m/s just after leaving 0.2 m/s
  EXPECT_EQ(stopped_at, last + 4);
  EXPECT_FALSE(seg.moving());
}

TEST(Segmentation, BacktrackingMovesTheOnsetTowardsTheTrueStart) {
  SegmentationParams p;
  p.max_backtrack = 6;
  p.onset_speed = 0.06;
  SubmovementSegmenter plain([&] {
    auto q = p;
    q.max_backtrack = 0;
    return q;
  }());
  SubmovementSegmenter back(p);
  const int onset = 30;
  long f_plain = -1, f_back = -1;
  for (int k = 0; k < 90; ++k) {
    const Vec3 x = sample(k, onset, 0.9, 0.45);
    if (const auto e = plain.push(k, x); e.started) f_plain = e.first_sample;
    if (const auto e = back.push(k, x); e.started) f_back = e.first_sample;
  }
  ASSERT_GE(f_plain, 0);
  EXPECT_LT(f_back, f_plain);
  EXPECT_GE(f_back, f_plain - p.max_backtrack);
  EXPECT_LE(std::abs(f_back - onset), std::abs(f_plain - onset));
  EXPECT_LE(std::abs(f_back - onset), 2);
}

TEST(Segmentation, NoiseAtRestStartsNothingAndPushAllocatesNothing) {
  SubmovementSegmenter seg(SegmentationParams{});
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 0.004);  // 4 mm tracker noise per axis
  int starts = 0;
  MallocGuard g;
  for (int k = 0; k < 3000; ++k)
    starts += seg.push(k, Vec3(0.8 + n(rng), n(rng), n(rng))).started ? 1 : 0;
  EXPECT_EQ(g.count(), 0);
  EXPECT_EQ(starts, 0);
}

TEST(Segmentation, RejectsInconsistentThresholds) {
  SegmentationParams p;
  p.stop_speed = 0.3;  // above start_speed
  EXPECT_THROW(SubmovementSegmenter{p}, ConfigError);
  SegmentationParams q;
  q.velocity_filter.derivative = 0;
  EXPECT_THROW(SubmovementSegmenter{q}, ConfigError);
}

}  // namespace
}  // namespace tandem::prediction
