#include "tandem/sim/reaching_human.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tandem::sim {
namespace {

Vec3 ee(double t) { return Vec3(0.55 + 0.12 * std::cos(0.5 * t), 0.18 * std::sin(0.5 * t), 0.3); }

ReachingSceneParams clean_scene() {
  ReachingSceneParams s;
  s.noise_min = s.noise_max = 1e-9;
  s.dropout_probability = s.nan_probability = s.out_of_order_probability = 0.0;
  s.stamp_jitter = 0.0;
  return s;
}

TEST(ReachingHuman, MovementsAreLabelledAndEndWhereTheySay) {
  const ReachingSceneParams scene = clean_scene();
  ReachingPerson p = sample_person(scene, 3, 42);
  p.tremor_amplitude = 0.0;
  const ReachingSession s = simulate_reaching(p, scene, ee, 30, 7);
  ASSERT_EQ(s.movements.size(), 30u);
  int robot = 0;
  for (const auto& m : s.movements) {
    const double T = m.t_end - m.t_start;
    EXPECT_GE(T, scene.duration_min - 1e-12);
    EXPECT_LE(T, 1.5 * scene.duration_max);  // a correction can extend the primary
    if (m.target == ReachTarget::robot) {
      ++robot;
      // Independent truth: the tool position at the arrival time, plus the grasp offset.
      EXPECT_NEAR((m.to - (ee(m.t_end) + p.grasp_offset)).norm(), 0.0, 0.01);
    }
  }
  EXPECT_GT(robot, 3);
  // The true hand is at `from` at onset and at `to` at the end (sampled frames nearby).
  for (const auto& f : s.frames) {
    for (const auto& m : s.movements) {  // within one frame of the ends: (nearly) at rest there
      if (std::abs(f.stamp - m.t_start) <= scene.sample_period) {
        EXPECT_NEAR((f.truth - m.from).norm(), 0.0, 0.005);
      }
      if (std::abs(f.stamp - m.t_end) <= scene.sample_period) {
        EXPECT_NEAR((f.truth - m.to).norm(), 0.0, 0.005);
      }
    }
    if (f.movement >= 0) {
      const auto& m = s.movements[static_cast<std::size_t>(f.movement)];
      EXPECT_GE(f.stamp, m.t_start);
      EXPECT_LE(f.stamp, m.t_end);
    }
  }
}

TEST(ReachingHuman, SpeedsAreThoseOfHumanReaching) {
  const ReachingSceneParams scene = clean_scene();
  double peak = 0.0;
  for (int id = 0; id < 5; ++id) {
    ReachingPerson p = sample_person(scene, id, 1);
    const ReachingSession s = simulate_reaching(p, scene, ee, 12, 2);
    for (std::size_t k = 1; k < s.frames.size(); ++k) {
      const double v = (s.frames[k].truth - s.frames[k - 1].truth).norm() /
                       (s.frames[k].stamp - s.frames[k - 1].stamp);
      peak = std::max(peak, v);
    }
  }
  EXPECT_GT(peak, 0.5);  // m/s
  EXPECT_LT(peak, 1.6);  // "peak speeds up to about 1 m/s" (DESIGN.md §8), a few faster
}

TEST(ReachingHuman, TrackerFaultsHappenAtTheConfiguredRates) {
  ReachingSceneParams scene;  // defaults: 2 % dropout starts, 0.2 % NaN, 0.2 % old frames
  const ReachingPerson p = sample_person(scene, 0, 5);
  const ReachingSession s = simulate_reaching(p, scene, ee, 200, 9);
  long invalid = 0, nans = 0, old = 0;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    invalid += !s.frames[k].valid;
    nans += s.frames[k].valid && !s.frames[k].measured.allFinite();
    old += k > 0 && s.frames[k].stamp < s.frames[k - 1].stamp;
  }
  const double n = static_cast<double>(s.frames.size());
  // Dropout bursts: start rate p, mean length 2 → about 2p/(1+2p) of the frames.
  EXPECT_NEAR(invalid / n, 2 * 0.02 / (1 + 2 * 0.02), 0.012);
  EXPECT_NEAR(nans / n, 0.002, 0.0015);
  EXPECT_NEAR(old / n, 0.002, 0.0015);
  // Noise: std of measured − truth on valid frames is the person's tracker noise.
  double se = 0;
  long c = 0;
  for (const auto& f : s.frames)
    if (f.valid && f.measured.allFinite()) {
      se += (f.measured - f.truth).squaredNorm();
      ++c;
    }
  EXPECT_NEAR(std::sqrt(se / (3.0 * c)), p.tracker_noise, 0.1 * p.tracker_noise);
}

TEST(ReachingHuman, SameSeedSameSessionOtherSeedOtherPerson) {
  const ReachingSceneParams scene;
  const ReachingPerson a = sample_person(scene, 1, 10), b = sample_person(scene, 1, 10),
                       c = sample_person(scene, 1, 11);
  EXPECT_EQ(a.duration_offset, b.duration_offset);
  EXPECT_NE(a.duration_offset, c.duration_offset);
  const auto s1 = simulate_reaching(a, scene, ee, 10, 3),
             s2 = simulate_reaching(b, scene, ee, 10, 3);
  ASSERT_EQ(s1.frames.size(), s2.frames.size());
  for (std::size_t k = 0; k < s1.frames.size(); ++k) {
    EXPECT_EQ(s1.frames[k].stamp, s2.frames[k].stamp);
    if (s1.frames[k].measured.allFinite()) {
      EXPECT_EQ(s1.frames[k].measured, s2.frames[k].measured);
    }
  }
}

// A slower population (tempo 1.3): the same people, every duration law 1.3 times as long.
TEST(ReachingHuman, TempoScalesThePopulationsDurations) {
  ReachingSceneParams slow;
  slow.tempo = 1.3;
  const ReachingSceneParams normal;
  const ReachingPerson a = sample_person(normal, 2, 5), b = sample_person(slow, 2, 5);
  EXPECT_NEAR(b.duration_offset, 1.3 * a.duration_offset, 1e-12);
  EXPECT_NEAR(b.duration_per_metre, 1.3 * a.duration_per_metre, 1e-12);
  const auto sa = simulate_reaching(a, normal, ee, 20, 4),
             sb = simulate_reaching(b, slow, ee, 20, 4);
  ASSERT_EQ(sa.movements.size(), sb.movements.size());
  double da = 0.0, db = 0.0;
  for (std::size_t i = 0; i < sa.movements.size(); ++i) {
    da += sa.movements[i].t_end - sa.movements[i].t_start;
    db += sb.movements[i].t_end - sb.movements[i].t_start;
  }
  EXPECT_NEAR(db / da, 1.3, 0.05);
}

// A population whose paths bow three times as much: the same people, every arc 3 times as high,
// so the hand strays farther from the straight line between a movement's start and end.
TEST(ReachingHuman, CurvatureScalesThePopulationsArcs) {
  ReachingSceneParams curved;
  curved.curvature_scale = 3.0;
  const ReachingSceneParams normal;
  const ReachingPerson a = sample_person(normal, 4, 7), b = sample_person(curved, 4, 7);
  EXPECT_NEAR(b.curvature, 3.0 * a.curvature, 1e-12);
  EXPECT_EQ(b.duration_offset, a.duration_offset);
  auto max_bow = [](const ReachingSession& s) {
    double worst = 0.0;
    for (const auto& f : s.frames) {
      if (f.movement < 0) continue;
      const auto& m = s.movements[static_cast<std::size_t>(f.movement)];
      const Vec3 d = (m.to - m.from).normalized();
      const Vec3 r = f.truth - m.from;
      worst = std::max(worst, (r - r.dot(d) * d).norm() / (m.to - m.from).norm());
    }
    return worst;
  };
  const double bow_a = max_bow(simulate_reaching(a, normal, ee, 20, 4)),
               bow_b = max_bow(simulate_reaching(b, curved, ee, 20, 4));
  EXPECT_GT(bow_b, 1.5 * bow_a) << bow_a << " " << bow_b;
}

}  // namespace
}  // namespace tandem::sim
