#include "tandem/motion/trajectory_record.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/so3.hpp"

namespace tandem::motion {
namespace {

// A smooth bump on [t0, t1], zero with zero slope at both ends.
double bump(double t, double t0, double t1) {
  if (t <= t0 || t >= t1) return 0.0;
  const double s = std::sin(M_PI * (t - t0) / (t1 - t0));
  return s * s;
}

struct Correction {
  double t0, t1;    // bump (the hand's deviation and the joining back)
  double mark_end;  // release: the correction mark ends here (the join follows)
  Vec3 amplitude;   // m
};

constexpr double kDuration = 8.0;
constexpr double kPeriod = 0.01;  // s, record period (100 Hz)

Pose nominal(double t) {
  const double u = t / kDuration;
  Pose X;
  // From rest to rest (replan() starts at rest).
  X.position = Vec3(0.45 + 0.05 * std::sin(M_PI * minimum_jerk_shape(u)),
                    -0.3 + 0.6 * minimum_jerk_shape(u), 0.3);
  X.orientation =
      quat_exp(Vec3(0.0, 0.0, 0.4 * minimum_jerk_shape(u))) * quat_exp(Vec3(M_PI, 0.0, 0.0));
  return X;
}

// An executed path: the nominal path plus each correction's bump, with marks.
TrajectoryRecord make_record(const std::vector<Correction>& corrections) {
  const int m = static_cast<int>(std::lround(kDuration / kPeriod)) + 1;
  TrajectoryRecord rec(static_cast<std::size_t>(m) + 10, 4);
  for (int k = 0; k < m; ++k) {
    const double t = k * kPeriod;
    Pose X = nominal(t);
    for (const Correction& c : corrections) X.position += bump(t, c.t0, c.t1) * c.amplitude;
    EXPECT_EQ(rec.record(t, X), Status::ok);
    for (const Correction& c : corrections) {
      if (std::abs(t - c.t0) < 0.5 * kPeriod) {
        EXPECT_EQ(rec.mark_correction_start(), Status::ok);
      }
      if (std::abs(t - c.mark_end) < 0.5 * kPeriod) {
        EXPECT_EQ(rec.mark_correction_end(), Status::ok);
      }
    }
  }
  return rec;
}

Pose shifted(Pose X, const Vec3& d, double yaw = 0.0) {
  X.position += d;
  X.orientation = (quat_exp(Vec3(0.0, 0.0, yaw)) * X.orientation).normalized();
  return X;
}

// Largest / mean position deviation of replanned samples [first, last] from the record (the
// replan runs at the record period, so sample k is recorded sample k).
struct Deviation {
  double max = 0.0, mean = 0.0, max_angle = 0.0;
};
Deviation deviation(const ReplannedPath& r, const TrajectoryRecord& rec, std::size_t first,
                    std::size_t last) {
  Deviation d;
  for (std::size_t k = first; k <= last; ++k) {
    EXPECT_NEAR(r.trajectory.t[k], rec.time(k), 1e-9);
    const double e = (r.trajectory.pose[k].position - rec.pose(k).position).norm();
    d.max = std::max(d.max, e);
    d.mean += e;
    d.max_angle = std::max(
        d.max_angle,
        quat_log(r.trajectory.pose[k].orientation * rec.pose(k).orientation.conjugate()).norm());
  }
  d.mean /= static_cast<double>(last - first + 1);
  return d;
}

TEST(TrajectoryRecord, RecordsMarksAndRejectsWithoutAllocating) {
  TrajectoryRecord rec(5, 1);
  Pose X;
  Pose bad;
  bad.orientation.coeffs() *= 2.0;
  {
    MallocGuard guard;
    EXPECT_EQ(rec.mark_correction_start(), Status::invalid_input);  // nothing recorded yet
    EXPECT_EQ(rec.record(0.0, X), Status::ok);
    EXPECT_EQ(rec.record(0.0, X), Status::invalid_input);  // time does not increase
    EXPECT_EQ(rec.record(0.1, bad), Status::invalid_input);
    EXPECT_EQ(rec.record(std::numeric_limits<double>::quiet_NaN(), X), Status::invalid_input);
    EXPECT_EQ(rec.mark_correction_end(), Status::invalid_input);  // none open
    EXPECT_EQ(rec.record(0.1, X), Status::ok);
    EXPECT_EQ(rec.mark_correction_start(), Status::ok);
    EXPECT_TRUE(rec.correcting());
    EXPECT_EQ(rec.mark_correction_start(), Status::invalid_input);  // already open
    EXPECT_EQ(rec.record(0.2, X), Status::ok);
    EXPECT_EQ(rec.record(0.3, X), Status::ok);
    EXPECT_EQ(rec.mark_correction_end(), Status::ok);
    EXPECT_EQ(rec.mark_correction_start(), Status::limited);  // max_corrections = 1
    EXPECT_EQ(rec.record(0.4, X), Status::ok);
    EXPECT_EQ(rec.record(0.5, X), Status::limited);  // full
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_EQ(rec.size(), 5u);
  EXPECT_TRUE(rec.full());
  ASSERT_EQ(rec.corrections().size(), 1u);
  EXPECT_EQ(rec.corrections()[0].first, 1u);
  EXPECT_EQ(rec.corrections()[0].last, 3u);
  rec.clear();
  EXPECT_EQ(rec.size(), 0u);
  EXPECT_EQ(rec.correction_count(), 0u);
  EXPECT_THROW(TrajectoryRecord(1), ConfigError);
}

TEST(SegmentedPath, CorrectionStaysWhereItWasMadeWhenStartAndGoalMove) {
  // Grasp at 3.0 s, release at 4.3 s off the path (the bump is still 6 cm high), joined back by
  // 5.5 s: the acceptance test, start and goal shifted by 10 cm.
  const Correction c{3.0, 5.5, 4.3, Vec3(0.08, 0.0, 0.05)};
  const TrajectoryRecord rec = make_record({c});
  const SegmentedPath path(rec, SegmentationParams{});
  ASSERT_EQ(path.segment_count(), 3);
  EXPECT_EQ(path.segment(0).kind, SegmentKind::free_start);
  EXPECT_EQ(path.segment(1).kind, SegmentKind::fixed);
  EXPECT_TRUE(path.segment(1).is_correction);
  EXPECT_EQ(path.segment(2).kind, SegmentKind::free_goal);
  const std::size_t first = path.segment(1).first;
  const std::size_t last = path.segment(1).last;
  EXPECT_EQ(first, 300u);
  EXPECT_EQ(last, 430u);

  // Unchanged start and goal: the whole record is replayed.
  const ReplannedPath same = path.replan(path.recorded_start(), path.recorded_goal(), kPeriod);
  ASSERT_EQ(same.trajectory.size(), rec.size());
  const Deviation all = deviation(same, rec, 0, rec.size() - 1);
  EXPECT_LT(all.max, 1e-3);

  const Vec3 shift(0.1, 0.0, 0.0);  // 10 cm
  const Pose s = shifted(path.recorded_start(), shift);
  const Pose g = shifted(path.recorded_goal(), shift, 0.2);
  const ReplannedPath seg = path.replan(s, g, kPeriod);
  const ReplannedPath one = reencode_single(rec, SegmentationParams{}, s, g, kPeriod);
  ASSERT_EQ(seg.trajectory.size(), rec.size());
  ASSERT_EQ(one.trajectory.size(), rec.size());
  ASSERT_EQ(seg.segment_begin.size(), 3u);
  EXPECT_EQ(seg.segment_begin[1], first);
  EXPECT_EQ(seg.segment_begin[2], last);
  const Deviation kept = deviation(seg, rec, first, last);
  const Deviation moved = deviation(one, rec, first, last);
  std::printf(
      "[ numbers  ] correction deviation, segmented: max %.3f mm mean %.3f mm, "
      "%.2g rad; single DMP: max %.1f mm mean %.1f mm\n",
      1e3 * kept.max, 1e3 * kept.mean, kept.max_angle, 1e3 * moved.max, 1e3 * moved.mean);
  RecordProperty("segmented_max_mm", std::to_string(1e3 * kept.max));
  RecordProperty("single_mean_mm", std::to_string(1e3 * moved.mean));
  EXPECT_LE(kept.max, 1e-3);
  EXPECT_LT(kept.max_angle, 1e-3);
  EXPECT_GT(moved.mean, 0.09);  // moves by about the shift
  EXPECT_LT(moved.max, 0.11);
  // The new path starts and ends where asked.
  EXPECT_LT((seg.trajectory.pose.front().position - s.position).norm(), 1e-12);
  EXPECT_LT((seg.trajectory.pose.back().position - g.position).norm(), 1e-3);
  EXPECT_LT(quat_log(seg.trajectory.pose.back().orientation * g.orientation.conjugate()).norm(),
            1e-3);
  // Continuous: no step larger than the fastest recorded one (plus the slack of the new ends).
  double max_rec_step = 0.0, max_step = 0.0;
  for (std::size_t k = 1; k < rec.size(); ++k) {
    max_rec_step = std::max(max_rec_step, (rec.pose(k).position - rec.pose(k - 1).position).norm());
    max_step = std::max(
        max_step, (seg.trajectory.pose[k].position - seg.trajectory.pose[k - 1].position).norm());
  }
  EXPECT_LT(max_step, 1.6 * max_rec_step);
}

TEST(SegmentedPath, MultipleCorrectionsInDifferentPlanesAllStayFixed) {
  // One correction in the xy plane, one in the xz plane (as fig. 4.7).
  const Correction c1{1.5, 3.0, 2.4, Vec3(0.06, 0.0, 0.0)};
  const Correction c2{4.5, 6.2, 5.5, Vec3(0.0, 0.0, 0.07)};
  const TrajectoryRecord rec = make_record({c1, c2});
  const SegmentedPath path(rec, SegmentationParams{});
  ASSERT_EQ(path.segment_count(), 5);
  EXPECT_EQ(path.segment(2).kind, SegmentKind::fixed);
  EXPECT_FALSE(path.segment(2).is_correction);
  const Pose s = shifted(path.recorded_start(), Vec3(-0.05, 0.0, 0.1));
  const Pose g = shifted(path.recorded_goal(), Vec3(0.1, 0.05, 0.0));
  const ReplannedPath r = path.replan(s, g, kPeriod);
  ASSERT_EQ(r.trajectory.size(), rec.size());
  for (int i : {1, 3}) {
    const Deviation d = deviation(r, rec, path.segment(i).first, path.segment(i).last);
    std::printf("[ numbers  ] correction %d deviation: max %.3f mm\n", (i + 1) / 2, 1e3 * d.max);
    EXPECT_LE(d.max, 1e-3) << "correction " << (i + 1) / 2;
  }
}

TEST(SegmentedPath, RejectsRecordsThatCannotBeSegmented) {
  auto message = [](const TrajectoryRecord& rec) -> std::string {
    try {
      SegmentedPath p(rec, SegmentationParams{});
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  // A correction starting at the very first sample: the start could not move.
  EXPECT_NE(message(make_record({{0.0, 1.0, 0.5, Vec3(0.05, 0.0, 0.0)}})).find("gamma_1"),
            std::string::npos);
  EXPECT_NE(message(make_record({{7.0, 8.0, 7.9999, Vec3(0.05, 0.0, 0.0)}})).find("gamma_p"),
            std::string::npos);
  TrajectoryRecord open(1000);
  for (int k = 0; k < 100; ++k) open.record(0.01 * k, nominal(0.01 * k));
  open.mark_correction_start();
  EXPECT_NE(message(open).find("still open"), std::string::npos);
  TrajectoryRecord tiny(10);
  for (int k = 0; k < 10; ++k) tiny.record(0.01 * k, nominal(0.01 * k));
  EXPECT_NE(message(tiny).find("samples"), std::string::npos);
  // Without corrections: one segment with free start and goal.
  const TrajectoryRecord plain = make_record({});
  const SegmentedPath p(plain, SegmentationParams{});
  ASSERT_EQ(p.segment_count(), 1);
  EXPECT_EQ(p.segment(0).kind, SegmentKind::free_both);
  EXPECT_THROW(p.replan(p.recorded_start(), p.recorded_goal(), 0.0), ConfigError);
}

}  // namespace
}  // namespace tandem::motion
