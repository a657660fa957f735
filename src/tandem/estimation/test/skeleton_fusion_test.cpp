#include "tandem/estimation/skeleton_fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/sim/human_motion.hpp"
#include "tandem/sim/skeleton_camera.hpp"

namespace tandem::estimation {
namespace {

using model::SkeletonJoint;

// ---------------------------------------------------------------------------------------------
// The filters on their own, against closed-form truths.

TEST(JointKalmanFilter, ConstantAccelerationIsTrackedExactly) {
  // The model is exact for x = x0 + v0 t + a t²/2: from exact measurements the estimate
  // converges to the true position, velocity and acceleration.
  const Vec3 x0(0.3, -0.2, 1.0), v0(0.5, 0.1, -0.3), a(1.5, -2.0, 0.7);
  JointKalmanFilter f;
  const Mat3 R = 1e-6 * Mat3::Identity();
  f.reset(x0, R, 1.0, 5.0);
  const double dt = 1.0 / 60.0;
  for (int k = 1; k <= 600; ++k) {
    const double t = k * dt;
    f.predict(dt, 10.0);
    ASSERT_TRUE(f.correct(x0 + v0 * t + 0.5 * a * t * t, R));
  }
  const double t = 600 * dt;
  EXPECT_LT((f.position() - (x0 + v0 * t + 0.5 * a * t * t)).norm(), 1e-4);
  EXPECT_LT((f.velocity() - (v0 + a * t)).norm(), 1e-3);
  EXPECT_LT((f.acceleration() - a).norm(), 1e-2);
}

TEST(JointKalmanFilter, ItsCovarianceIsTheErrorOnItsOwnModel) {
  // Truth drawn from the filter's own model (white jerk of density q, per axis), measured with
  // white noise: the filter is then optimal and its covariance is the actual error (a consistency
  // check against the empirical error).
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double q = 200.0, sigma = 0.01, dt = 1.0 / 60.0;
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  Mat3 Q;
  Q << d5 / 20, d4 / 8, d3 / 6, d4 / 8, d3 / 3, d2 / 2, d3 / 6, d2 / 2, dt;
  const Mat3 L = Eigen::LLT<Mat3>(q * Q).matrixL();
  Mat3 F;
  F << 1, dt, 0.5 * d2, 0, 1, dt, 0, 0, 1;
  std::array<Vec3, 3> s{};  // per axis (x, v, a)
  JointKalmanFilter f;
  const Mat3 R = sigma * sigma * Mat3::Identity();
  f.reset(Vec3::Zero(), R, 1.0, 5.0);
  double e2 = 0, ev2 = 0, p = 0, pv = 0;
  int count = 0;
  for (int k = 0; k < 30000; ++k) {
    Vec3 x, v;
    for (int i = 0; i < 3; ++i) {
      s[i] = F * s[i] + L * Vec3(n01(rng), n01(rng), n01(rng));
      x[i] = s[i][0];
      v[i] = s[i][1];
    }
    f.predict(dt, q);
    f.correct(x + sigma * Vec3(n01(rng), n01(rng), n01(rng)), R);
    if (k > 300) {
      e2 += (f.position() - x).squaredNorm();
      ev2 += (f.velocity() - v).squaredNorm();
      p += f.position_covariance().trace();
      pv += f.velocity_covariance().trace();
      ++count;
    }
  }
  EXPECT_NEAR(std::sqrt(e2 / count), std::sqrt(p / count), 0.05 * std::sqrt(p / count));
  EXPECT_NEAR(std::sqrt(ev2 / count), std::sqrt(pv / count), 0.05 * std::sqrt(pv / count));
  EXPECT_LT(std::sqrt(e2 / count / 3.0), sigma);  // less than the measurement noise
}

TEST(LinkQuaternionFilter, TransitionJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    LinkQuaternionFilter::Vec10 x;
    const Quat q = quat_exp(Vec3(n(rng), n(rng), n(rng)));
    x << q.w(), q.x(), q.y(), q.z(), 3.0 * Vec3(n(rng), n(rng), n(rng)),
        10.0 * Vec3(n(rng), n(rng), n(rng));
    if (trial == 0) x.tail<6>().setZero();  // the small-angle branch
    const double dt = 1.0 / 30.0;
    LinkQuaternionFilter::Mat10 F;
    LinkQuaternionFilter::transition(x, dt, &F);
    const double h = 1e-7;
    for (int i = 0; i < 10; ++i) {
      LinkQuaternionFilter::Vec10 xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const LinkQuaternionFilter::Vec10 d = (LinkQuaternionFilter::transition(xp, dt, nullptr) -
                                             LinkQuaternionFilter::transition(xm, dt, nullptr)) /
                                            (2 * h);
      EXPECT_LT((d - F.col(i)).norm(), 1e-6) << "trial " << trial << " column " << i;
    }
  }
}

TEST(LinkQuaternionFilter, ConstantAngularAccelerationIsTracked) {
  // q(t) = exp(w0 t + α t²/2) q0 for a fixed axis (then ω = w0 + α t exactly, in any frame).
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  const double w0 = 0.8, al = 1.2;
  const Quat q0 = quat_exp(Vec3(0.3, 0.2, -0.1));
  LinkQuaternionFilter f;
  const double r = 1e-8;
  f.reset(q0, r, 2.0, 10.0);
  const double dt = 1.0 / 60.0;
  double t = 0;
  for (int k = 1; k <= 300; ++k) {
    t = k * dt;
    f.predict(dt, 100.0);
    const Quat z = quat_exp((w0 * t + 0.5 * al * t * t) * axis) * q0;
    ASSERT_TRUE(f.correct(k % 2 ? z : Quat(-z.coeffs()), r));  // either sign
  }
  const Quat q_true = quat_exp((w0 * t + 0.5 * al * t * t) * axis) * q0;
  EXPECT_LT(quat_log(f.orientation() * q_true.conjugate()).norm(), 1e-4);
  EXPECT_LT((f.angular_velocity() - (w0 + al * t) * axis).norm(), 1e-3);
  EXPECT_LT((f.angular_acceleration() - al * axis).norm(), 2e-2);
  EXPECT_NEAR(f.orientation().norm(), 1.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The bank on synthetic single points (exact measurements unless said).

std::array<Pose, kMaxCameras> identity_cameras() { return {Pose::identity(), Pose::identity()}; }

model::SkeletonFrame point_frame(double t, int camera, const Vec3& p) {
  model::SkeletonFrame f;
  f.stamp = t;
  f.camera = camera;
  for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
    f.position[j] = p + Vec3(0.0, 0.1 * static_cast<double>(j), 0.0);
    f.orientation[j] = Quat::Identity();
    f.valid[j] = true;
  }
  return f;
}

SkeletonFusionParams no_bones() {
  SkeletonFusionParams p;
  p.bones_correction = false;
  p.measure_bones = false;
  p.reject_repeated = false;  // exact synthetic points do repeat
  return p;
}

TEST(SkeletonFusion, Table61ThresholdsRejectImpossibleJumpsOnly) {
  SkeletonFusion fusion(no_bones(), identity_cameras());
  const double dt = 1.0 / 30.0;
  // Walking at 1.5 m/s, then braking and walking back at 8 m/s² (within table 6.1, the speed
  // staying below 2 m/s): never rejected.
  double t = 0, x = 0, v = 1.5;
  for (int k = 0; k < 90; ++k) {
    const double a = k >= 45 && k < 57 ? -8.0 : 0.0;
    t += dt;
    x += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    ASSERT_EQ(fusion.update(point_frame(t, 0, Vec3(x, 0, 1))), Status::ok);
  }
  EXPECT_EQ(fusion.counters().rejected_positions, 0);
  // A jump of 15 cm in one frame (a 4.5 m/s implied speed): rejected, the estimate holds.
  FusedSkeleton before;
  fusion.predict_to(t, before);
  t += dt;
  x += v * dt;
  ASSERT_EQ(fusion.update(point_frame(t, 0, Vec3(x + 0.15, 0, 1))), Status::ok);
  EXPECT_EQ(fusion.counters().rejected_positions, model::kSkeletonJoints);
  FusedSkeleton after;
  fusion.predict_to(t, after);
  // Measured 2.6e-8 m: the rejected frame leaves the prediction, exact at constant velocity.
  EXPECT_LT((after.joints[0].position - Vec3(x, 0, 1)).norm(), 1e-6);
  // An orientation flip by 180° is rejected; a slow turn is not.
  t += dt;
  x += v * dt;
  model::SkeletonFrame f = point_frame(t, 0, Vec3(x, 0, 1));
  f.orientation[2] = quat_exp(Vec3(0, M_PI, 0));
  f.orientation[3] = quat_exp(Vec3(0, 0.02, 0));  // 0.6 rad/s
  fusion.update(f);
  EXPECT_EQ(fusion.counters().rejected_orientations, 1);
}

TEST(SkeletonFusion, TheTrustedCameraWeighsMore) {
  // Two cameras that disagree by 3 cm on a static point (a calibration offset): the estimate
  // settles between them, nearer the primary, at the weight of the two covariances.
  SkeletonFusionParams p = no_bones();
  p.primary_position_noise = Vec3::Constant(0.005);
  p.secondary_position_noise = Vec3::Constant(0.010);
  SkeletonFusion fusion(p, identity_cameras());
  const Vec3 a(1.0, 0.0, 1.0), b = a + Vec3(0.03, 0.0, 0.0);
  for (int k = 0; k < 600; ++k) {
    fusion.update(point_frame(k / 30.0, 0, a));
    fusion.update(point_frame(k / 30.0 + 0.012, 1, b));
  }
  FusedSkeleton out;
  fusion.predict_to(600 / 30.0, out);
  const double share_b = (out.joints[0].position.x() - a.x()) / 0.03;
  EXPECT_GT(share_b, 0.1);
  EXPECT_LT(share_b, 0.35);  // information weights 1/25 : 1/100 give 0.2
}

TEST(SkeletonFusion, SkipsAndCountsBadFrames) {
  SkeletonFusionParams params = no_bones();
  params.reject_repeated = true;
  SkeletonFusion fusion(params, identity_cameras());
  const Vec3 p(1, 0, 1);
  EXPECT_EQ(fusion.update(point_frame(1.0, 0, p)), Status::ok);
  EXPECT_EQ(fusion.update(point_frame(kNaN, 0, p)), Status::invalid_input);
  EXPECT_EQ(fusion.update(point_frame(-1.0, 0, p)), Status::invalid_input);
  EXPECT_EQ(fusion.update(point_frame(1.0, 0, p + Vec3(0.001, 0, 0))), Status::invalid_input);
  EXPECT_EQ(fusion.update(point_frame(0.9, 0, p + Vec3(0.002, 0, 0))), Status::invalid_input);
  EXPECT_EQ(fusion.update(point_frame(1.1, 2, p)), Status::invalid_input);
  EXPECT_EQ(fusion.update(point_frame(0.5, 1, p)), Status::invalid_input);  // older than max_lag
  const FusionCounters& c = fusion.counters();
  EXPECT_EQ(c.bad_stamp, 2);
  EXPECT_EQ(c.out_of_order, 2);
  EXPECT_EQ(c.bad_camera, 1);
  EXPECT_EQ(c.too_old, model::kSkeletonJoints);
  // Invalid, NaN and stale joints.
  model::SkeletonFrame f = point_frame(1.05, 0, p + Vec3(0.003, 0, 0));
  f.valid[0] = false;
  f.position[1].y() = kNaN;
  f.orientation[2] = Quat(0, 0, 0, 0);
  EXPECT_EQ(fusion.update(f), Status::ok);
  model::SkeletonFrame g = f;  // the same values again, a new stamp: a frozen tracker
  g.stamp = 1.08;
  EXPECT_EQ(fusion.update(g), Status::invalid_input);
  EXPECT_EQ(c.invalid_joints, 2);
  EXPECT_EQ(c.nan_joints, 3);  // position of 1 (twice) and quaternion of 2
  EXPECT_EQ(c.stale_joints, model::kSkeletonJoints - 2);
  FusedSkeleton out;
  fusion.predict_to(1.1, out);
  for (const FusedJoint& j : out.joints) {
    EXPECT_TRUE(j.position.allFinite());
    EXPECT_TRUE(j.orientation.coeffs().allFinite());
  }
  EXPECT_EQ(fusion.predict_to(kNaN, out), Status::invalid_input);
  EXPECT_EQ(out.state, TrackingState::unknown);
}

TEST(SkeletonFusion, UpdateAndPredictAllocateNothing) {
  SkeletonFusion fusion(SkeletonFusionParams(), identity_cameras());
  FusedSkeleton out;
  model::SkeletonFrame f = point_frame(0.0, 0, Vec3(1, 0, 1));
  fusion.update(f);
  MallocGuard guard;
  for (int k = 1; k < 200; ++k) {
    f = point_frame(k / 60.0, k % 2, Vec3(1 + 0.01 * k, 0, 1));
    if (k == 50) f.position[3].x() = kNaN;
    fusion.update(f);
    fusion.predict_to(k / 60.0 + 0.05, out);
  }
  EXPECT_EQ(guard.count(), 0);
}

// ---------------------------------------------------------------------------------------------
// The bank on the simulated cell: a person seen by two cameras (sim/).

struct Metrics {
  double rms = 0, max = 0;  ///< m, position error of the estimate at the latest stamp
  double max_t = 0;         ///< s, when the max happened
  int max_joint = -1;
  double rms_now = 0;    ///< m, of the estimate extrapolated to the delivery time (latency)
  double vel_rms = 0;    ///< m/s
  double ori_rms = 0;    ///< rad, link orientation error
  double omega_rms = 0;  ///< rad/s
  long samples = 0;
  std::array<double, 2> raw_rms{};  ///< m, of each camera's measurements (nominal pose)
  bool ever_unknown = false;        ///< state unknown at some instant inside the window
  double unknown_delay = -1;        ///< s from the last stamp before a total loss to "unknown"
  double recovered_after = -1;      ///< s from the end of a total loss to "tracked" again
  FusionCounters counters;
  std::array<double, kSkeletonBones> refs{};
  bool refs_known = false;
  double bone_dev = 0;                             ///< m, RMS of fused bone length − true length
  double refs_at = 0;                              ///< s, when the reference lengths were measured
  long injected_outliers = 0, injected_flips = 0;  ///< joints the cameras made jump / flip
  bool all_finite = true;                          ///< every output of predict_to() finite
};

struct Scenario {
  sim::HumanMotionParams human;
  std::array<sim::SkeletonCameraParams, 2> cam{sim::primary_camera_params(),
                                               sim::secondary_camera_params()};
  std::array<bool, 2> use{true, true};
  SkeletonFusionParams fusion;
  double begin = 0, end = 1e9;            ///< evaluation window (s)
  double loss_begin = -1, loss_end = -1;  ///< a total loss to measure (both cameras)
  std::function<void(std::vector<sim::DeliveredFrame>&)> tamper;
};

Metrics run(const Scenario& sc) {
  const sim::HumanMotion person(sc.human);
  std::array<Pose, kMaxCameras> poses;
  std::vector<sim::DeliveredFrame> frames;
  for (int c = 0; c < 2; ++c) {
    const sim::SkeletonCamera cam(sc.cam[c]);
    poses[c] = cam.nominal_pose();
    if (!sc.use[c]) continue;
    auto f = sim::SkeletonCamera::record(sc.cam[c], person, person.duration());
    frames.insert(frames.end(), f.begin(), f.end());
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.delivery_time < b.delivery_time; });
  if (sc.tamper) sc.tamper(frames);
  SkeletonFusion fusion(sc.fusion, poses);
  Metrics m;
  double e2 = 0, e2_now = 0, v2 = 0, b2 = 0, o2 = 0, w2 = 0;
  long n_now = 0, n_b = 0, n_o = 0;
  std::array<double, 2> raw2{};
  std::array<long, 2> raw_n{};
  FusedSkeleton out;
  double last_stamp_before_loss = -1;
  std::size_t next = 0;
  const double step = 0.005;
  for (double now = 0.0; now <= person.duration(); now += step) {
    for (; next < frames.size() && frames[next].delivery_time <= now; ++next) {
      const sim::DeliveredFrame& d = frames[next];
      const int c = d.frame.camera;
      for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
        m.injected_outliers += d.defects.outlier[j] ? 1 : 0;
        m.injected_flips += d.defects.flipped[j] ? 1 : 0;
      }
      if (c >= 0 && c < 2 && std::isfinite(d.frame.stamp)) {
        const sim::HumanState truth = person.state(d.capture_time);
        for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
          if (!d.frame.valid[j] || !d.frame.position[j].allFinite() || d.defects.outlier[j] ||
              d.defects.frozen || d.capture_time < sc.begin || d.capture_time > sc.end) {
            continue;
          }
          raw2[c] += (poses[c] * d.frame.position[j] - truth.joints[j].position).squaredNorm();
          ++raw_n[c];
        }
      }
      if (fusion.update(d.frame) != Status::ok) continue;
      if (sc.loss_begin >= 0 && d.capture_time < sc.loss_begin) {
        last_stamp_before_loss = std::max(last_stamp_before_loss, d.frame.stamp);
      }
      const double t = fusion.latest_stamp();
      if (t < sc.begin || t > sc.end) continue;
      fusion.predict_to(t, out);
      const sim::HumanState truth = person.state(t);
      for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
        if (!out.joints[j].valid) continue;
        const double e = (out.joints[j].position - truth.joints[j].position).norm();
        e2 += e * e;
        if (e > m.max) {
          m.max = e;
          m.max_t = t;
          m.max_joint = static_cast<int>(j);
        }
        v2 += (out.joints[j].velocity - truth.joints[j].velocity).squaredNorm();
        ++m.samples;
        if (!out.joints[j].orientation_valid) continue;
        o2 += quat_log(out.joints[j].orientation * truth.joints[j].orientation.conjugate())
                  .squaredNorm();
        w2 += (out.joints[j].angular_velocity - truth.joints[j].angular_velocity).squaredNorm();
        ++n_o;
      }
      for (std::size_t b = 0; b < model::kBones.size(); ++b) {
        const auto ja = static_cast<std::size_t>(model::index(model::kBones[b].from));
        const auto jb = static_cast<std::size_t>(model::index(model::kBones[b].to));
        if (!out.joints[ja].valid || !out.joints[jb].valid) continue;
        const double L = (out.joints[jb].position - out.joints[ja].position).norm();
        b2 += std::pow(L - person.bone_lengths()[b], 2);
        ++n_b;
      }
    }
    // The estimate now (what a 1 kHz safety loop would read), extrapolated over the latency.
    const Status st = fusion.predict_to(now, out);
    for (const FusedJoint& j : out.joints) {
      m.all_finite = m.all_finite && j.position.allFinite() && j.velocity.allFinite() &&
                     j.acceleration.allFinite() && j.orientation.coeffs().allFinite() &&
                     j.angular_velocity.allFinite() && j.angular_acceleration.allFinite();
    }
    if (now >= sc.begin && now <= sc.end) {
      if (st == Status::fault) m.ever_unknown = true;
      const sim::HumanState truth = person.state(now);
      for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
        if (!out.joints[j].valid) continue;
        e2_now += (out.joints[j].position - truth.joints[j].position).squaredNorm();
        ++n_now;
      }
    }
    if (sc.loss_begin >= 0 && m.unknown_delay < 0 && last_stamp_before_loss >= 0 &&
        now > sc.loss_begin && now < sc.loss_end && out.state == TrackingState::unknown) {
      m.unknown_delay = now - last_stamp_before_loss;
    }
    if (sc.loss_begin >= 0 && m.recovered_after < 0 && now > sc.loss_end &&
        out.state == TrackingState::tracked) {
      m.recovered_after = now - sc.loss_end;
    }
  }
  m.rms = std::sqrt(e2 / std::max<long>(1, m.samples));
  m.vel_rms = std::sqrt(v2 / std::max<long>(1, m.samples));
  m.ori_rms = std::sqrt(o2 / std::max<long>(1, n_o));
  m.omega_rms = std::sqrt(w2 / std::max<long>(1, n_o));
  m.rms_now = std::sqrt(e2_now / std::max<long>(1, n_now));
  m.bone_dev = std::sqrt(b2 / std::max<long>(1, n_b));
  for (int c = 0; c < 2; ++c) m.raw_rms[c] = std::sqrt(raw2[c] / std::max<long>(1, raw_n[c]));
  m.counters = fusion.counters();
  m.refs = fusion.reference_lengths();
  m.refs_known = fusion.has_reference_lengths();
  m.refs_at = fusion.references_measured_at();
  return m;
}

void print(const char* name, const Metrics& m) {
  std::printf(
      "[ fusion ] %-24s RMS %5.1f mm max %5.1f mm now %5.1f mm vel %4.2f m/s ori %4.1f deg "
      "w %4.2f rad/s raw A %5.1f B %5.1f mm rej %ld/%ld late %ld bones %4.1f mm (%ld) n %ld "
      "max at %.2f s j %d\n",
      name, 1e3 * m.rms, 1e3 * m.max, 1e3 * m.rms_now, m.vel_rms, m.ori_rms * 180 / M_PI,
      m.omega_rms, 1e3 * m.raw_rms[0], 1e3 * m.raw_rms[1], m.counters.rejected_positions,
      m.counters.rejected_orientations, m.counters.late, 1e3 * m.bone_dev,
      m.counters.bone_corrections, m.samples, m.max_t, m.max_joint);
}

/// The reaching part of the script: from arriving at the table to stepping back.
Scenario reaching_scenario() {
  Scenario sc;
  const sim::HumanMotion person(sc.human);
  sc.begin = person.timeline().still_start;
  sc.end = person.timeline().step_back_start;
  return sc;
}

TEST(SkeletonFusionCell, TwoNoisyCamerasTrackTheReachingPerson) {
  const Scenario sc = reaching_scenario();
  const Metrics both = run(sc);
  Scenario a = sc, b = sc;
  a.use = {true, false};
  b.use = {false, true};
  const Metrics only_a = run(a), only_b = run(b);
  print("two cameras", both);
  print("primary only", only_a);
  print("secondary only", only_b);
  EXPECT_GT(both.samples, 3000);
  EXPECT_FALSE(both.ever_unknown);
  EXPECT_TRUE(both.all_finite);
  // Better than either camera's raw joints; about as good as the better camera alone or better
  // (the cameras' calibration errors differ, so they disagree by a few mm to 1 cm: fusing two
  // biased views need not beat the less biased one, cf. the exact-pose case below).
  EXPECT_LT(both.rms, 0.85 * std::min(both.raw_rms[0], both.raw_rms[1]));
  EXPECT_LT(both.rms, 1.1 * std::min(only_a.rms, only_b.rms));
  EXPECT_LT(both.rms, 0.02);      // m (measured 14.5 mm)
  EXPECT_LT(both.max, 0.06);      // m (measured 40 mm)
  EXPECT_LT(both.rms_now, 0.03);  // extrapolated over the 50-65 ms latency (measured 22 mm)
  EXPECT_LT(both.vel_rms, 0.25);  // m/s
  EXPECT_LT(both.ori_rms, 4.0 * M_PI / 180.0);
  // Reference bone lengths measured while standing at the table (tracker jitter 2 %).
  const sim::HumanMotion person(sc.human);
  ASSERT_TRUE(both.refs_known);
  EXPECT_GE(both.refs_at, person.timeline().still_start);
  EXPECT_LE(both.refs_at, person.timeline().reach_start);
  for (int k = 0; k < kSkeletonBones; ++k)
    EXPECT_NEAR(both.refs[k], person.bone_lengths()[k], 0.01);
  // Without the cameras' calibration error, what the filters themselves do with the noise.
  Scenario ideal = sc;
  for (auto& c : ideal.cam) c.calibration_error_translation = c.calibration_error_rotation = 0.0;
  Scenario ideal_a = ideal, ideal_b = ideal;
  ideal_a.use = {true, false};
  ideal_b.use = {false, true};
  const Metrics clean = run(ideal), clean_a = run(ideal_a), clean_b = run(ideal_b);
  print("two cameras, exact poses", clean);
  print("primary only, exact pose", clean_a);
  print("secondary only, exact pose", clean_b);
  EXPECT_LT(clean.rms, 0.75 * std::min(clean.raw_rms[0], clean.raw_rms[1]));
  EXPECT_LT(clean.rms, 0.9 * std::min(clean_a.rms, clean_b.rms));
  EXPECT_LT(clean.rms, both.rms);
}

TEST(SkeletonFusionCell, OneCameraOccludedForTwoSeconds) {
  const sim::HumanMotion person{sim::HumanMotionParams()};
  // Two seconds around the reach: the hand goes out and comes back while one camera is blind
  // (it first repeats its last frame for 0.3 s, as the thesis's tracker did, sec. 6.5.1).
  sim::OcclusionEpisode occ;
  occ.begin = person.timeline().reach_start - 0.5;
  occ.end = occ.begin + 2.0;
  occ.freeze = 0.3;
  for (int blind = 0; blind < 2; ++blind) {
    Scenario sc = reaching_scenario();
    sc.begin = occ.begin;
    sc.end = occ.end;
    Scenario single = sc, unoccluded = sc;
    sc.cam[blind].occlusions = {occ};
    single.use[blind] = false;  // the other camera alone, the same two seconds
    const Metrics m = run(sc), s1 = run(single), two = run(unoccluded);
    const char* names[2][3] = {{"primary occluded 2 s", "secondary alone", "both (no occlusion)"},
                               {"secondary occluded 2 s", "primary alone", "both (no occlusion)"}};
    print(names[blind][0], m);
    print(names[blind][1], s1);
    print(names[blind][2], two);
    EXPECT_FALSE(m.ever_unknown);
    EXPECT_TRUE(m.all_finite);
    EXPECT_GT(m.counters.stale_joints, 0);    // the frozen frames were recognised
    EXPECT_LT(m.rms, 1.15 * s1.rms + 0.002);  // as good as the seeing camera alone
    EXPECT_LT(m.rms, 0.03);
    EXPECT_LT(m.max, 0.08);
  }
}

TEST(SkeletonFusionCell, BothCamerasLostMakesTheHumanUnknown) {
  const sim::HumanMotion person{sim::HumanMotionParams()};
  sim::OcclusionEpisode occ;
  occ.begin = person.timeline().reach_start + 0.3;
  occ.end = occ.begin + 2.0;
  Scenario sc = reaching_scenario();
  for (auto& c : sc.cam) c.occlusions = {occ};
  sc.loss_begin = occ.begin;
  sc.loss_end = occ.end;
  const Metrics m = run(sc);
  std::printf(
      "[ fusion ] both cameras lost: unknown %.3f s after the last frame, tracked again "
      "%.3f s after the cameras see again\n",
      m.unknown_delay, m.recovered_after);
  EXPECT_TRUE(m.ever_unknown);
  EXPECT_TRUE(m.all_finite);
  EXPECT_GT(m.unknown_delay, 0.0);
  EXPECT_LE(m.unknown_delay, sc.fusion.joint_timeout + 0.006);  // within the timeout (+ a step)
  EXPECT_GT(m.recovered_after, 0.0);
  EXPECT_LT(m.recovered_after, 0.2);  // latency + a frame or two
  // And after it, the tracks are as good as ever.
  Scenario after = sc;
  after.begin = occ.end + 0.3;
  after.end = occ.end + 2.0;
  const Metrics late = run(after);
  EXPECT_LT(late.rms, 0.025);
}

TEST(SkeletonFusionCell, NanAndMissingJointsAndBadStampsDoNotCorruptTheEstimate) {
  Scenario clean = reaching_scenario();
  Scenario bad = clean;
  long nan_stamps = 0, duplicates = 0, bad_ids = 0, nan_joints = 0, lost_joints = 0;
  bad.tamper = [&](std::vector<sim::DeliveredFrame>& frames) {
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<sim::DeliveredFrame> out;
    for (const auto& f0 : frames) {
      sim::DeliveredFrame f = f0;
      for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
        const double r = u(rng);
        if (!f.frame.valid[j] || !f.frame.position[j].allFinite()) continue;
        if (r < 0.05) {
          f.frame.valid[j] = false;  // missing
          ++lost_joints;
        } else if (r < 0.10) {
          f.frame.position[j].y() = kNaN;  // NaN flagged valid
          ++nan_joints;
        } else if (r < 0.12) {
          f.frame.orientation[j] = Quat(kNaN, 0, 0, 0);
        }
      }
      const double r = u(rng);
      if (r < 0.02) {
        f.frame.stamp = kNaN;  // missing stamp
        ++nan_stamps;
      } else if (r < 0.03) {
        f.frame.camera = 5;  // unknown camera
        ++bad_ids;
      }
      out.push_back(f);
      if (r > 0.98 && std::isfinite(f.frame.stamp)) {  // delivered twice
        out.push_back(f);
        ++duplicates;
      }
    }
    frames = out;
  };
  const Metrics a = run(clean), b = run(bad);
  print("clean frames", a);
  print("NaN/missing/bad stamps", b);
  EXPECT_TRUE(b.all_finite);
  EXPECT_FALSE(b.ever_unknown);
  EXPECT_LT(b.rms, 1.15 * a.rms + 0.001);
  EXPECT_LT(b.max, 0.08);
  // (The simulated stamp noise may make a camera's very first stamp negative: bad too.)
  EXPECT_GE(b.counters.bad_stamp, nan_stamps);
  EXPECT_LE(b.counters.bad_stamp, nan_stamps + a.counters.bad_stamp);
  EXPECT_EQ(b.counters.bad_camera, bad_ids);
  EXPECT_GE(b.counters.out_of_order, duplicates);
  EXPECT_GE(b.counters.nan_joints, nan_joints);
  EXPECT_GE(b.counters.invalid_joints, lost_joints);
  EXPECT_GT(nan_stamps + duplicates + bad_ids + nan_joints + lost_joints, 500);
}

TEST(SkeletonFusionCell, JumpingSkeletonsAndFlippedLinksAreRejected) {
  Scenario clean = reaching_scenario();
  for (auto& c : clean.cam) {
    c.outlier_probability = c.skeleton_jump_probability = c.flip_probability = 0.0;
  }
  Scenario jumpy = clean;
  for (auto& c : jumpy.cam) {
    c.outlier_probability = 0.05;        // a joint jumps in 5 % of the frames
    c.skeleton_jump_probability = 0.05;  // the whole skeleton jumps in 5 %
    c.flip_probability = 0.05;           // a link orientation flips in 5 %
  }
  const Metrics a = run(clean), b = run(jumpy);
  print("no outliers", a);
  print("5 % jumps + flips", b);
  std::printf(
      "[ fusion ] injected %ld jumping joints, %ld flips; rejected %ld positions, %ld "
      "orientations\n",
      b.injected_outliers, b.injected_flips, b.counters.rejected_positions,
      b.counters.rejected_orientations);
  EXPECT_TRUE(b.all_finite);
  EXPECT_GT(b.injected_outliers, 500);
  EXPECT_GE(b.counters.rejected_positions - a.counters.rejected_positions,
            static_cast<long>(0.9 * b.injected_outliers));
  EXPECT_GE(b.counters.rejected_orientations - a.counters.rejected_orientations,
            static_cast<long>(0.9 * b.injected_flips));
  EXPECT_LT(b.rms, 1.15 * a.rms + 0.001);
  EXPECT_LT(b.max, 0.08);  // the jumps are 15-50 cm
  EXPECT_LT(b.ori_rms, 1.2 * a.ori_rms);
}

TEST(SkeletonFusionCell, SkeletonBonesMeasureAndCorrectTheLinkLengths) {
  const sim::HumanMotion person{sim::HumanMotionParams()};
  Scenario with = reaching_scenario();
  for (auto& c : with.cam) c.bone_jitter = 0.06;  // a tracker whose links stretch by ~6 %
  Scenario without = with;
  without.fusion.bones_correction = false;
  const Metrics m = run(with), n = run(without);
  print("bone jitter 6 %, corrected", m);
  print("bone jitter 6 %, raw", n);
  // The references are measured while the person stands still at the table, close to the truth.
  // (The reach starts slowly, so the measurement may end in its first tenths of a second.)
  ASSERT_TRUE(m.refs_known);
  EXPECT_GE(m.refs_at, person.timeline().still_start);
  EXPECT_LE(m.refs_at, person.timeline().reach_start + 0.5);
  for (int b = 0; b < kSkeletonBones; ++b) {  // averaged over 1.5 s of a 0.2-1 Hz jitter
    EXPECT_NEAR(m.refs[b], person.bone_lengths()[b], 0.02 + 0.03 * person.bone_lengths()[b]) << b;
  }
  EXPECT_GT(m.counters.bone_corrections, 1000);
  EXPECT_LT(m.bone_dev, 0.8 * n.bone_dev);  // the fused bones keep their lengths better
  EXPECT_LT(m.rms, 1.1 * n.rms);            // at no real cost in joint positions
  // Given references: a stretched hand bone is corrected from the second frame on (the first
  // only starts the filters).
  SkeletonFusionParams params;
  params.reject_repeated = false;
  SkeletonFusion fusion(params, {Pose(), Pose()});
  SkeletonFusion plain(params, {Pose(), Pose()});
  fusion.set_reference_lengths(person.bone_lengths());
  EXPECT_TRUE(fusion.has_reference_lengths());
  EXPECT_FALSE(plain.has_reference_lengths());
  const double t0 = person.timeline().still_start;
  model::SkeletonFrame f = person.skeleton(t0);
  f.camera = 0;
  fusion.update(f);
  plain.update(f);
  f = person.skeleton(t0 + 1.0 / 30.0);
  f.camera = 0;
  const auto hand = static_cast<std::size_t>(model::index(SkeletonJoint::hand_right));
  const auto wrist = static_cast<std::size_t>(model::index(SkeletonJoint::wrist_right));
  f.position[hand] += 0.03 * (f.position[hand] - f.position[wrist]).normalized();  // 3 cm long
  fusion.update(f);
  plain.update(f);
  EXPECT_EQ(fusion.counters().bone_corrections, 1);
  EXPECT_EQ(plain.counters().bone_corrections, 0);
  FusedSkeleton out, out_plain;
  fusion.predict_to(f.stamp, out);
  plain.predict_to(f.stamp, out_plain);
  const double L = person.bone_lengths()[9];
  // Measured 5e-8 m off: the correction puts the hand back at the reference length.
  EXPECT_NEAR((out.joints[hand].position - out.joints[wrist].position).norm(), L, 1e-6);
  EXPECT_GT((out_plain.joints[hand].position - out_plain.joints[wrist].position).norm(), L + 0.01);
  std::array<double, kSkeletonBones> bad{};
  EXPECT_THROW(fusion.set_reference_lengths(bad), ConfigError);
}

TEST(SkeletonFusion, BadConfigurationIsAConfigError) {
  SkeletonFusionParams p;
  p.cameras = 3;
  EXPECT_THROW(SkeletonFusion f(p, identity_cameras()), ConfigError);
  p = SkeletonFusionParams();
  std::array<Pose, kMaxCameras> poses = identity_cameras();
  poses[1].orientation = Quat(0, 0, 0, 0);
  EXPECT_THROW(SkeletonFusion f(p, poses), ConfigError);
  p.cameras = 1;  // the second pose is then not used
  EXPECT_NO_THROW(SkeletonFusion f(p, poses));
  SkeletonFusion f(p, identity_cameras());
  EXPECT_THROW(f.set_camera_pose(1, Pose()), ConfigError);
}

}  // namespace
}  // namespace tandem::estimation
