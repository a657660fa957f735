#include "tandem/sim/skeleton_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/sim/human_motion.hpp"

namespace tandem::sim {
namespace {

using model::SkeletonJoint;

/// A camera that makes no mistakes except the ones a test switches on.
SkeletonCameraParams perfect_camera() {
  SkeletonCameraParams p;
  p.latency_jitter = p.stamp_noise = 0.0;
  p.lateral_noise = p.lateral_noise_per_metre = p.depth_noise = p.depth_noise_per_metre2 = 0.0;
  p.orientation_noise = 0.0;
  p.bone_jitter = 0.0;
  p.dropout_probability = p.joint_loss_probability = p.nan_probability = 0.0;
  p.outlier_probability = p.skeleton_jump_probability = p.flip_probability = 0.0;
  return p;
}

const HumanMotion& person() {
  static const HumanMotion m{HumanMotionParams()};
  return m;
}

TEST(SkeletonCamera, LookAtBuildsAnOpticalFrame) {
  const Pose X = look_at(Vec3(0, 0, 1), Vec3(2, 0, 1));                   // looking along +x
  EXPECT_NEAR((X.rotation().col(2) - Vec3::UnitX()).norm(), 0.0, 1e-12);  // z: optical axis
  EXPECT_NEAR((X.rotation().col(0) + Vec3::UnitY()).norm(), 0.0, 1e-12);  // x: right
  EXPECT_NEAR((X.rotation().col(1) + Vec3::UnitZ()).norm(), 0.0, 1e-12);  // y: down
  EXPECT_THROW(look_at(Vec3(0, 0, 1), Vec3(0, 0, 3)), ConfigError);
  EXPECT_THROW(look_at(Vec3(0, 0, 1), Vec3(0, 0, 1)), ConfigError);
}

// A tracking stage polls the camera every millisecond: the frames due come in delivery order
// (with a jitter larger than the frame period, later captures overtake earlier ones), each
// exactly once, and polling allocates nothing once the consumer's buffer has room.
TEST(SkeletonCamera, PolledDeliveryIsInOrderOnceEachAndAllocatesNothing) {
  SkeletonCameraParams p = perfect_camera();
  p.period = 0.01;
  p.latency = 0.05;
  p.latency_jitter = 0.02;
  SkeletonCamera cam(p);
  const HumanMotion& m = person();  // built before the guard
  std::vector<DeliveredFrame> out, all;
  out.reserve(64);
  all.reserve(1024);
  long allocations = 0;
  for (int k = 1; k <= 3000; ++k) {
    const double t = 1e-3 * k;
    out.clear();
    std::optional<MallocGuard> guard;
    guard.emplace();
    cam.capture_until(m, t);
    cam.deliver(t, out);
    allocations += guard->count();
    guard.reset();
    for (const DeliveredFrame& f : out) {
      EXPECT_LE(f.delivery_time, t);
      if (!all.empty()) {
        EXPECT_GE(f.delivery_time, all.back().delivery_time);
      }
      all.push_back(f);
    }
  }
  out.clear();
  cam.deliver(std::numeric_limits<double>::infinity(), out);  // the ones still in flight
  EXPECT_EQ(static_cast<long>(all.size() + out.size()), cam.counters().published);
  ASSERT_GT(all.size(), 250u);
  int overtaken = 0;
  for (std::size_t i = 1; i < all.size(); ++i) overtaken += all[i].capture_time < all[i - 1].capture_time;
  EXPECT_GT(overtaken, 0) << "the jitter should reorder some frames";
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) ASSERT_NE(all[i].capture_time, all[j].capture_time);
  if (MallocGuard::counting()) {
    EXPECT_EQ(allocations, 0);
  }
}

TEST(SkeletonCamera, PerfectFramesAreTheTruthSeenFromTheTruePose) {
  SkeletonCameraParams p = perfect_camera();
  p.phase = 0.011;
  p.calibration_error_translation = 0.02;
  p.calibration_error_rotation = 0.01;
  const SkeletonCamera cam(p);
  // The calibration error has the configured size.
  const Pose d = cam.nominal_pose().inverse() * cam.true_pose();
  EXPECT_NEAR(d.position.norm(), 0.02, 1e-12);
  EXPECT_NEAR(quat_log(d.orientation).norm(), 0.01, 1e-12);

  const HumanMotion& m = person();
  const auto frames = SkeletonCamera::record(p, m, m.duration());
  ASSERT_GT(frames.size(), 200u);
  int k_prev = -1;
  for (const DeliveredFrame& f : frames) {
    const double k = (f.frame.stamp - p.phase) / p.period;  // on the camera's own clock
    EXPECT_NEAR(k, std::round(k), 1e-9);
    EXPECT_GT(static_cast<int>(std::lround(k)), k_prev);
    k_prev = static_cast<int>(std::lround(k));
    EXPECT_NEAR(f.delivery_time - f.frame.stamp, p.latency, 1e-12);
    EXPECT_EQ(f.frame.camera, p.id);
    const HumanState truth = m.state(f.frame.stamp);
    for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
      if (!f.frame.valid[j]) continue;  // out of view
      const Vec3 p_R = cam.true_pose() * f.frame.position[j];
      EXPECT_NEAR((p_R - truth.joints[j].position).norm(), 0.0, 1e-9);
      const Quat q_R = cam.true_pose().orientation * f.frame.orientation[j];
      EXPECT_NEAR(quat_log(q_R * truth.joints[j].orientation.conjugate()).norm(), 0.0, 1e-9);
    }
  }
}

TEST(SkeletonCamera, PersonOutOfViewOrRangeIsNotSeen) {
  const SkeletonCameraParams p = perfect_camera();
  SkeletonCamera cam(p);
  // Far behind the camera: no body at all.
  model::SkeletonFrame far = person().skeleton(0.0);
  for (auto& x : far.position) x += Vec3(-20.0, 0.0, 0.0);
  cam.capture(far);
  std::vector<DeliveredFrame> out;
  EXPECT_EQ(cam.deliver(1e9, out), 0u);
  EXPECT_EQ(cam.counters().no_body, 1);
  // At the table every joint is in view.
  cam.capture(person().skeleton(person().timeline().still_start));
  ASSERT_EQ(cam.deliver(1e9, out), 1u);
  for (bool v : out[0].frame.valid) EXPECT_TRUE(v);
}

TEST(SkeletonCamera, NoiseHasTheConfiguredDepthDependence) {
  SkeletonCameraParams p = perfect_camera();
  p.lateral_noise = 0.002;
  p.lateral_noise_per_metre = 0.001;
  p.depth_noise = 0.002;
  p.depth_noise_per_metre2 = 0.002;
  p.orientation_noise = 0.03;
  p.noise_scale = 1.5;
  SkeletonCamera cam(p);
  const model::SkeletonFrame truth = person().skeleton(person().timeline().still_start);
  const int n = 4000;
  std::array<Vec3, model::kSkeletonJoints> sum, sum2;
  sum.fill(Vec3::Zero());
  sum2.fill(Vec3::Zero());
  double rot2 = 0.0;
  std::vector<DeliveredFrame> out;
  for (int i = 0; i < n; ++i) cam.capture(truth);
  cam.deliver(1e9, out);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(n));
  const Pose X_CR = cam.true_pose().inverse();
  for (const auto& f : out) {
    for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
      const Vec3 e = f.frame.position[j] - X_CR * truth.position[j];
      sum[j] += e;
      sum2[j] += e.cwiseProduct(e);
    }
    const Quat q_true = X_CR.orientation * truth.orientation[0];
    rot2 += quat_log(f.frame.orientation[0] * q_true.conjugate()).squaredNorm();
  }
  for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
    const double z = (X_CR * truth.position[j]).z();
    const Vec3 mean = sum[j] / n;
    const Vec3 sd = (sum2[j] / n - mean.cwiseProduct(mean)).cwiseSqrt();
    const double lat = 1.5 * (0.002 + 0.001 * z), dep = 1.5 * (0.002 + 0.002 * z * z);
    EXPECT_NEAR(sd.x(), lat, 0.06 * lat) << j;  // 4000 samples: std of a std ~1.1 %
    EXPECT_NEAR(sd.y(), lat, 0.06 * lat) << j;
    EXPECT_NEAR(sd.z(), dep, 0.06 * dep) << j;
    EXPECT_LT(mean.norm(), 0.2 * dep);
  }
  EXPECT_NEAR(std::sqrt(rot2 / (3.0 * n)), 1.5 * 0.03, 0.06 * 1.5 * 0.03);
}

TEST(SkeletonCamera, DefectsHappenAtTheConfiguredRates) {
  SkeletonCameraParams p = perfect_camera();
  p.dropout_probability = 0.05;
  p.joint_loss_probability = 0.02;
  p.nan_probability = 0.01;
  p.outlier_probability = 0.04;
  p.skeleton_jump_probability = 0.02;
  p.flip_probability = 0.03;
  SkeletonCamera cam(p);
  const model::SkeletonFrame truth = person().skeleton(person().timeline().still_start);
  const int n = 8000;
  for (int i = 0; i < n; ++i) cam.capture(truth);
  std::vector<DeliveredFrame> out;
  cam.deliver(1e9, out);
  const CameraCounters& c = cam.counters();
  auto near_rate = [&](long count, double rate, long trials) {
    const double sd = std::sqrt(rate * (1 - rate) * trials);
    EXPECT_NEAR(static_cast<double>(count), rate * trials, 5 * sd + 1);
  };
  near_rate(c.dropped, 0.05, n);
  near_rate(static_cast<long>(out.size()), 0.95, n);
  near_rate(c.joints_lost, 0.02, 17L * n);
  near_rate(c.nan_joints, 0.01 * 0.98, 17L * n);
  near_rate(c.outliers, 0.04 * 0.98, n);
  near_rate(c.skeleton_jumps, 0.02, n);
  near_rate(c.flips, 0.03 * 0.98, n);
  // The jumps have the configured size, and the defect labels tell the truth.
  const Pose X_CR = cam.true_pose().inverse();
  int labelled = 0;
  for (const auto& f : out) {
    for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
      if (!f.frame.valid[j] || !f.frame.position[j].allFinite()) continue;
      const double e = (f.frame.position[j] - X_CR * truth.position[j]).norm();
      if (f.defects.outlier[j]) {
        ++labelled;
        if (f.defects.skeleton_jump) {
          EXPECT_LE(e, 2 * p.outlier_max + 1e-9);  // may add to a single-joint jump
        } else {
          EXPECT_GE(e, p.outlier_min - 1e-9);
          EXPECT_LE(e, p.outlier_max + 1e-9);
        }
      } else {
        EXPECT_LT(e, 1e-9);
      }
    }
  }
  EXPECT_GT(labelled, 0);
}

TEST(SkeletonCamera, OcclusionsHideJointsOrFreezeThenSilenceTheCamera) {
  SkeletonCameraParams p = perfect_camera();
  p.phase = 0.0;
  OcclusionEpisode all;
  all.begin = 6.01;  // away from multiples of the period
  all.end = 8.01;
  all.freeze = 0.3;
  OcclusionEpisode arm;
  arm.begin = 9.01;
  arm.end = 10.01;
  arm.all_joints = false;
  arm.hidden[static_cast<std::size_t>(model::index(SkeletonJoint::hand_right))] = true;
  arm.hidden[static_cast<std::size_t>(model::index(SkeletonJoint::wrist_right))] = true;
  p.occlusions = {all, arm};
  const auto frames = SkeletonCamera::record(p, person(), 11.0);
  const DeliveredFrame* before = nullptr;
  int frozen = 0, during_arm = 0;
  for (const auto& f : frames) {
    const double t = f.capture_time;
    if (t < all.begin) before = &f;
    if (t >= all.begin && t < all.end) {
      ASSERT_LT(t, all.begin + all.freeze);  // silent after the freeze
      ASSERT_TRUE(f.defects.frozen);
      ASSERT_NE(before, nullptr);
      for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
        EXPECT_EQ(f.frame.position[j], before->frame.position[j]);  // the same values again
      }
      EXPECT_GT(f.frame.stamp, before->frame.stamp);  // with new stamps
      ++frozen;
    }
    if (t >= arm.begin && t < arm.end) {
      ++during_arm;
      for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
        EXPECT_EQ(f.frame.valid[j], !arm.hidden[j]) << j;
      }
    }
  }
  EXPECT_EQ(frozen, 9);  // 0.3 s at 30 Hz
  EXPECT_EQ(during_arm, 30);
}

TEST(SkeletonCamera, BonesOfTheTrackerChangeLength) {
  SkeletonCameraParams p = perfect_camera();
  p.bone_jitter = 0.03;
  p.calibration_error_rotation = p.calibration_error_translation = 0.0;
  const SkeletonCamera cam(p);
  // RMS of the stretch over a long time is bone_jitter.
  for (std::size_t b = 0; b < model::kBones.size(); ++b) {
    double s2 = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) s2 += std::pow(cam.bone_stretch(b, 0.01 * i), 2);
    EXPECT_NEAR(std::sqrt(s2 / n), 0.03, 0.003) << b;
  }
  // The spine's far joint (neck) slides along the spine: its length is (1 + stretch) L.
  const auto frames = SkeletonCamera::record(p, person(), person().duration());
  const auto pelvis = static_cast<std::size_t>(model::index(SkeletonJoint::pelvis));
  const auto neck = static_cast<std::size_t>(model::index(SkeletonJoint::neck));
  double worst = 0, spread = 0;
  for (const auto& f : frames) {
    if (!f.frame.valid[pelvis] || !f.frame.valid[neck]) continue;
    const double L = (f.frame.position[neck] - f.frame.position[pelvis]).norm();
    const double expect = (1.0 + cam.bone_stretch(0, f.capture_time)) * person().bone_lengths()[0];
    worst = std::max(worst, std::abs(L - expect));
    spread = std::max(spread, std::abs(L - person().bone_lengths()[0]));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(spread, 0.02);  // it does change, by up to ~2 x 3 % of 0.49 m
}

TEST(SkeletonCamera, SeededAndDeterministic) {
  SkeletonCameraParams p;  // every defect on
  const auto a = SkeletonCamera::record(p, person(), 6.0);
  const auto b = SkeletonCamera::record(p, person(), 6.0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].frame.stamp, b[i].frame.stamp);
    for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
      if (a[i].frame.valid[j] && a[i].frame.position[j].allFinite()) {
        EXPECT_EQ(a[i].frame.position[j], b[i].frame.position[j]);
      }
    }
  }
  p.seed = 99;
  const auto c = SkeletonCamera::record(p, person(), 6.0);
  EXPECT_NE(a.front().frame.stamp, c.front().frame.stamp);  // another phase
  // Delivery order is by delivery time.
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_GE(a[i].delivery_time, a[i - 1].delivery_time);
}

TEST(SkeletonCamera, BadParametersAreConfigErrors) {
  SkeletonCameraParams p;
  p.min_depth = 5.0;
  EXPECT_THROW(SkeletonCamera c(p), ConfigError);
  p = SkeletonCameraParams();
  p.period = 0.0;
  EXPECT_THROW(SkeletonCamera c(p), ConfigError);
  p = SkeletonCameraParams();
  p.occlusions.push_back({2.0, 1.0});
  EXPECT_THROW(SkeletonCamera c(p), ConfigError);
}

}  // namespace
}  // namespace tandem::sim

namespace tandem::sim {
namespace {

// The camera takes any HumanSource (issue 18): the scripted person through the interface gives
// the frames of capturing its states one by one (the code before the interface), bit for bit,
// noise, dropouts and outliers included.
TEST(SkeletonCamera, HumanMotionThroughTheSourceInterfaceGivesTheSameFrames) {
  const HumanMotion& m = person();
  const HumanSource& source = m;
  SkeletonCamera a(primary_camera_params()), b(primary_camera_params());
  std::vector<DeliveredFrame> fa, fb;
  for (int k = 1; k <= 8000; ++k) {
    const double t = 1e-3 * k;
    a.capture_until(source, t);
    while (b.next_capture_time() <= t) b.capture(m.state(b.next_capture_time()).frame());
    a.deliver(t, fa);
    b.deliver(t, fb);
  }
  ASSERT_GT(fa.size(), 200u);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    ASSERT_EQ(fa[i].frame.stamp, fb[i].frame.stamp);
    for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
      ASSERT_EQ(fa[i].frame.valid[j], fb[i].frame.valid[j]);
      for (int c = 0; c < 3; ++c) {
        const double x = fa[i].frame.position[j][c], y = fb[i].frame.position[j][c];
        ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y)));
      }
    }
  }
}

}  // namespace
}  // namespace tandem::sim
