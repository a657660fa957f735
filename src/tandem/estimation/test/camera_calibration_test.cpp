#include "tandem/estimation/camera_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "tandem/core/so3.hpp"
#include "tandem/sim/human_motion.hpp"
#include "tandem/sim/skeleton_camera.hpp"

namespace tandem::estimation {
namespace {

constexpr double kDeg = M_PI / 180.0;

Pose random_pose(std::mt19937_64& rng, double max_translation) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-max_translation, max_translation);
  const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
  std::uniform_real_distribution<double> ang(0.0, M_PI);
  return {Vec3(u(rng), u(rng), u(rng)), quat_exp(ang(rng) * axis)};
}

double angle_error(const Pose& a, const Pose& b) {
  return quat_log(a.orientation * b.orientation.conjugate()).norm();
}

/// Skeleton joints of a person over a few instants (robot frame): a cloud like the one a
/// calibration session gives.
std::vector<Vec3> skeleton_points(int frames) {
  const sim::HumanMotion m{sim::HumanMotionParams()};
  std::vector<Vec3> pts;
  for (int k = 0; k < frames; ++k) {
    const double t = m.timeline().still_start + 4.0 * k / frames;  // standing, then reaching
    for (const auto& j : m.state(t).joints) pts.push_back(j.position);
  }
  return pts;
}

TEST(CameraCalibration, RecoversAKnownTransformFromExactPoints) {
  std::mt19937_64 rng(7);
  const std::vector<Vec3> m = skeleton_points(5);
  double worst_t = 0, worst_r = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Pose X_AB = random_pose(rng, 3.0);
    std::vector<Vec3> s;
    for (const Vec3& p : m) s.push_back(X_AB.inverse() * p);
    const RigidFit fit = fit_rigid_transform(m, s);
    worst_t = std::max(worst_t, (fit.X_AB.position - X_AB.position).norm());
    worst_r = std::max(worst_r, angle_error(fit.X_AB, X_AB));
    EXPECT_LT(fit.rms_residual, 1e-9);
    EXPECT_EQ(fit.points, static_cast<int>(m.size()));
    EXPECT_EQ(fit.inliers, fit.points);
  }
  EXPECT_LT(worst_t, 1e-3);        // the acceptance: < 1 mm
  EXPECT_LT(worst_r, 0.1 * kDeg);  // and < 0.1°
  EXPECT_LT(worst_t, 1e-9);        // in fact exact to rounding
  EXPECT_LT(worst_r, 1e-9);
  std::printf("[ calib ] noise-free: worst translation error %.2e m, rotation %.2e rad\n", worst_t,
              worst_r);
}

TEST(CameraCalibration, ResidualsReportTheNoise) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::vector<Vec3> m0 = skeleton_points(20);
  const double sigma = 0.01;  // m per axis, on each camera's points
  for (int trial = 0; trial < 10; ++trial) {
    const Pose X_AB = random_pose(rng, 3.0);
    std::vector<Vec3> m, s;
    for (const Vec3& p : m0) {
      m.push_back(p + sigma * Vec3(n(rng), n(rng), n(rng)));
      s.push_back(X_AB.inverse() * p + sigma * Vec3(n(rng), n(rng), n(rng)));
    }
    const RigidFit fit = fit_rigid_transform(m, s);
    // E‖r‖² = 2·3σ² less the 6 fitted degrees of freedom.
    const double N = static_cast<double>(m.size());
    const double expected = sigma * std::sqrt(6.0 * (1.0 - 2.0 / N));
    EXPECT_NEAR(fit.rms_residual, expected, 0.1 * expected);
    EXPECT_GT(fit.max_residual, fit.rms_residual);
    // The transfer error where the points are (the translation alone couples with the rotation
    // error times the distance of the cloud from B's origin).
    double transfer = 0;
    for (const Vec3& p : m0) {
      const Vec3 s0 = X_AB.inverse() * p;
      transfer = std::max(transfer, (fit.X_AB * s0 - p).norm());
    }
    EXPECT_LT(transfer, 0.006);
    EXPECT_LT(angle_error(fit.X_AB, X_AB), 1.0 * kDeg);
  }
}

TEST(CameraCalibration, DegenerateInputsAreRejectedClearly) {
  const std::vector<Vec3> two = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_THROW(fit_rigid_transform(two, two), CalibrationError);
  std::vector<Vec3> line;
  for (int i = 0; i < 20; ++i) line.push_back(Vec3(0.1 * i, 0.05 * i, 0.02 * i));
  try {
    fit_rigid_transform(line, line);
    ADD_FAILURE() << "collinear points accepted";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  std::vector<Vec3> same(10, Vec3(1, 2, 3));
  EXPECT_THROW(fit_rigid_transform(same, same), CalibrationError);
  std::vector<Vec3> pts = skeleton_points(1);
  std::vector<Vec3> bad = pts;
  bad[3].x() = std::nan("");
  EXPECT_THROW(fit_rigid_transform(pts, bad), CalibrationError);
  std::vector<Vec3> shorter(pts.begin(), pts.end() - 1);
  EXPECT_THROW(fit_rigid_transform(pts, shorter), CalibrationError);
  // CalibrationError is a ConfigError: set-up code that catches those sees it.
  EXPECT_THROW(fit_rigid_transform(two, two), ConfigError);
  // Three non-collinear points are enough.
  const std::vector<Vec3> tri = {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0)};
  EXPECT_NO_THROW(fit_rigid_transform(tri, tri));
}

TEST(CameraCalibration, OutlierRemovalKeepsAJumpingJointOut) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::vector<Vec3> m0 = skeleton_points(20);
  const Pose X_AB = random_pose(rng, 2.0);
  std::vector<Vec3> m, s;
  for (std::size_t i = 0; i < m0.size(); ++i) {
    m.push_back(m0[i] + 0.003 * Vec3(n(rng), n(rng), n(rng)));
    Vec3 si = X_AB.inverse() * m0[i] + 0.003 * Vec3(n(rng), n(rng), n(rng));
    if (i % 17 == 5) si += Vec3(0.3, -0.2, 0.25);  // one joint of every frame jumped
    s.push_back(si);
  }
  const RigidFit plain = fit_rigid_transform(m, s);
  RigidFitOptions o;
  o.outlier_residual = 0.05;
  const RigidFit robust = fit_rigid_transform(m, s, o);
  EXPECT_GT((plain.X_AB.position - X_AB.position).norm(), 0.01);
  EXPECT_LT((robust.X_AB.position - X_AB.position).norm(), 0.003);
  EXPECT_LT(angle_error(robust.X_AB, X_AB), 0.2 * kDeg);
  EXPECT_EQ(robust.inliers, robust.points - 20);
  EXPECT_LT(robust.rms_residual, 0.01);
}

TEST(CameraCalibration, CameraToRobotThroughAMarkerComposesPoses) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose X_RA = random_pose(rng, 1.0), X_AK = random_pose(rng, 3.0);
    const Pose X_RK = camera_pose_from_marker(X_RA, X_AK);
    // Independent: 4x4 homogeneous matrices.
    const Eigen::Matrix4d T = X_RA.isometry().matrix() * X_AK.isometry().matrix();
    EXPECT_LT((X_RK.isometry().matrix() - T).norm(), 1e-12);
    const Pose X_KA = X_AK.inverse();  // what a marker detector reports
    const Pose X_RK2 = camera_pose_from_marker_detection(X_RA, X_KA);
    EXPECT_LT((X_RK2.isometry().matrix() - T).norm(), 1e-12);
    const Pose X_KB = random_pose(rng, 3.0);
    const Eigen::Matrix4d TB = T * X_KB.isometry().matrix();
    EXPECT_LT((secondary_camera_pose(X_RK, X_KB).isometry().matrix() - TB).norm(), 1e-12);
  }
  Pose bad;
  bad.orientation = Quat(0, 0, 0, 0);
  EXPECT_THROW(camera_pose_from_marker(bad, Pose()), CalibrationError);
  bad = Pose();
  bad.position.x() = INFINITY;
  EXPECT_THROW(camera_pose_from_marker_detection(Pose(), bad), CalibrationError);
}

// The whole procedure on the simulated cell: the primary camera's pose from the marker (eq.
// 6.20), the secondary's from the skeletons both cameras see (eq. 6.18), against the cameras'
// true poses (which differ from their nominal ones by the simulated calibration error).
TEST(CameraCalibration, CalibratesTheSimulatedCell) {
  const sim::HumanMotion person{sim::HumanMotionParams()};
  for (bool noisy : {false, true}) {
    sim::SkeletonCameraParams pa = sim::primary_camera_params();
    sim::SkeletonCameraParams pb = sim::secondary_camera_params();
    if (!noisy) {
      for (auto* p : {&pa, &pb}) {
        p->lateral_noise = p->lateral_noise_per_metre = p->depth_noise = 0.0;
        p->depth_noise_per_metre2 = p->bone_jitter = p->stamp_noise = 0.0;
        p->outlier_probability = p->skeleton_jump_probability = p->nan_probability = 0.0;
      }
    }
    const sim::SkeletonCamera cam_a(pa), cam_b(pb);
    std::vector<model::SkeletonFrame> fa, fb;
    for (const auto& f : sim::SkeletonCamera::record(pa, person, person.duration())) {
      fa.push_back(f.frame);
    }
    for (const auto& f : sim::SkeletonCamera::record(pb, person, person.duration())) {
      fb.push_back(f.frame);
    }
    const Correspondences c = collect_correspondences(fa, fb);
    ASSERT_GT(c.main.size(), 1000u);
    RigidFitOptions o;
    o.outlier_residual = 0.06;
    const RigidFit fit = fit_rigid_transform(c.main, c.secondary, o);
    const Pose X_AB_true = cam_a.true_pose().inverse() * cam_b.true_pose();
    const double et = (fit.X_AB.position - X_AB_true.position).norm();
    const double er = angle_error(fit.X_AB, X_AB_true);
    // The marker: on the table at a known pose, detected exactly by the primary camera.
    const Pose X_RA{Vec3(0.4, -0.3, 0.0), quat_exp(Vec3(0, 0, 0.3))};
    const Pose X_KA_A = cam_a.true_pose().inverse() * X_RA;
    const Pose X_R_KA = camera_pose_from_marker_detection(X_RA, X_KA_A);
    const Pose X_R_KB = secondary_camera_pose(X_R_KA, fit.X_AB);
    const double et_b = (X_R_KB.position - cam_b.true_pose().position).norm();
    std::printf(
        "[ calib ] cell (%s): %zu pairs, %d inliers, residual RMS %.1f mm, max %.1f mm; "
        "X_AB error %.1f mm / %.2f deg; secondary camera in robot frame %.1f mm\n",
        noisy ? "noisy cameras" : "noise-free cameras", c.main.size(), fit.inliers,
        1e3 * fit.rms_residual, 1e3 * fit.max_residual, 1e3 * et, er / kDeg, 1e3 * et_b);
    EXPECT_LT((X_R_KA.position - cam_a.true_pose().position).norm(), 1e-9);
    if (!noisy) {  // only the interpolation of moving joints between the cameras' stamps
      // Measured 7.2 um, 6.2e-6 rad and 0.33 mm (deterministic: no noise); the acceptance is
      // 1 mm and 0.1 deg (RecoversAKnownTransformFromExactPoints).
      EXPECT_LT(et, 2e-5);
      EXPECT_LT(er, 2e-5);
      EXPECT_LT(fit.rms_residual, 0.001);
    } else {
      EXPECT_LT(et, 0.01);
      EXPECT_LT(er, 0.5 * kDeg);
      EXPECT_LT(fit.rms_residual, 0.04);
    }
    EXPECT_LT(et_b, noisy ? 0.01 : 0.002);
  }
}

}  // namespace
}  // namespace tandem::estimation
