#include "tandem/motion/joint_playback.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>

#include <filesystem>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/kinematics.hpp"

namespace tandem::motion {
namespace {

constexpr double kRate = 1000.0;  // Hz, recording rate
constexpr double kDegToRad = M_PI / 180.0;

const model::RobotDescription& ga2000() {
  static const model::RobotDescription r = model::load_robot(model::find_robot_file("ga2000"));
  return r;
}

/// Spray-gun TCP 0.25 m out of the flange.
Pose tcp() { return {Vec3(0, 0, 0.25), Quat::Identity()}; }

/// Records q_true(tau) for tau in [0, T] at 1 kHz as the real system would: measured joints are
/// the true ones quantised to the GA-2000 encoder resolution (1/694.04 deg on joints 1-3,
/// 1/352.71 deg on 4-6) plus Gaussian noise (20 µrad), the pose is the FK of the measured joints.
TaughtPath record(const std::function<JointVec(double)>& q_true, double T,
                  const std::function<bool(double)>& tool, std::uint32_t seed = 1) {
  const auto& robot = ga2000();
  model::Kinematics kin(robot, tcp());
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 20e-6);
  TaughtPath p(robot.dof());
  const int n = static_cast<int>(std::lround(T * kRate));
  p.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    PathSample s;
    s.t = k / kRate;
    s.q = q_true(s.t);
    for (int i = 0; i < robot.dof(); ++i) {
      const double res = (i < 3 ? 360.0 / (4096.0 * 61.0) : 360.0 / (4096.0 * 31.0)) * kDegToRad;
      s.q[i] = std::round(s.q[i] / res) * res + noise(rng);
    }
    s.pose = kin.fk(s.q);
    s.tool_on = tool(s.t);
    EXPECT_EQ(p.append(s), Status::ok);
  }
  return p;
}

/// A smooth 8 s painting-like motion, at rest at both ends, within the GA-2000 limits
/// (peak joint speeds 15-40% of the limits).
JointVec smooth_motion(double tau) {
  const JointVec home = ga2000().home;
  const double w = 2 * M_PI / 8.0;
  JointVec q = home;
  const double A[6][2] = {{0.5, 0.08}, {0.15, 0.05}, {0.2, 0.06},
                          {0.6, 0.1},  {0.3, 0.1},   {0.8, 0.2}};
  for (int i = 0; i < 6; ++i)
    q[i] += A[i][0] * (1 - std::cos(w * tau)) + A[i][1] * (1 - std::cos(3 * w * tau));
  q[0] -= 0.5;  // centre joint 1's swing on zero
  return q;
}

/// Playback time at which taught_time() reaches tau (bisection on the monotonic map).
double playback_time_of(const JointPlayback& pb, double tau) {
  double lo = 0.0, hi = pb.duration();
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pb.taught_time(mid) < tau ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Accuracy {
  double rms = 0, max = 0;
};
/// TCP position error of the playback against each taught sample, at the playback time that
/// corresponds to its taught time.
Accuracy tcp_accuracy(const JointPlayback& pb, const TaughtPath& path) {
  model::Kinematics kin(ga2000(), tcp());
  JointVec q, qd, qdd;
  bool on = false;
  double sum = 0;
  Accuracy a;
  for (const PathSample& s : path.samples()) {
    pb.sample(playback_time_of(pb, s.t), q, qd, qdd, on);
    const double e = (kin.fk(q).position - s.pose.position).norm();
    sum += e * e;
    a.max = std::max(a.max, e);
  }
  a.rms = std::sqrt(sum / static_cast<double>(path.size()));
  return a;
}

/// Dense independent check through sample(): largest |q̇|/v_lim and |q̈|/a_lim at 10 kHz, and
/// the largest mismatch between the reported q̇, q̈ and central differences of q, q̇.
struct DenseCheck {
  double vel_ratio = 0, acc_ratio = 0, qd_fd_error = 0, qdd_fd_error = 0;
};
DenseCheck dense_check(const JointPlayback& pb) {
  const auto& r = ga2000();
  const JointVec vl = r.velocity_limits(), al = r.acceleration_limits();
  DenseCheck c;
  JointVec q, qd, qdd, qp, qdp, qddp, qm, qdm, qddm;
  bool on = false;
  const double e = 1e-6;
  for (double t = 0; t <= pb.duration(); t += 1e-4) {
    pb.sample(t, q, qd, qdd, on);
    c.vel_ratio = std::max(c.vel_ratio, (qd.array().abs() / vl.array()).maxCoeff());
    c.acc_ratio = std::max(c.acc_ratio, (qdd.array().abs() / al.array()).maxCoeff());
    if (t > e && t < pb.duration() - e) {
      pb.sample(t + e, qp, qdp, qddp, on);
      pb.sample(t - e, qm, qdm, qddm, on);
      c.qd_fd_error = std::max(c.qd_fd_error, ((qp - qm) / (2 * e) - qd).cwiseAbs().maxCoeff());
      c.qdd_fd_error =
          std::max(c.qdd_fd_error, ((qdp - qdm) / (2 * e) - qdd).cwiseAbs().maxCoeff());
    }
  }
  return c;
}

TEST(JointPlayback, ReproducesAPathTaughtWithinTheLimitsToWellUnderAMillimetre) {
  const TaughtPath path = record(smooth_motion, 8.0, [](double) { return false; });
  PlaybackParams p;
  const JointPlayback pb(path, ga2000(), p);
  // Within the limits nothing is stretched: as fast as taught.
  EXPECT_EQ(pb.retime_iterations(), 0);
  EXPECT_NEAR(pb.duration(), 8.0, 1e-9);
  EXPECT_EQ(pb.knots(), 401u);
  const Accuracy a = tcp_accuracy(pb, path);
  std::printf(
      "[ measured ] within limits: TCP RMS %.4f mm, max %.4f mm over %zu samples; "
      "max velocity ratio %.3f, acceleration ratio %.3f\n",
      a.rms * 1e3, a.max * 1e3, path.size(), pb.max_velocity_ratio(), pb.max_acceleration_ratio());
  EXPECT_LE(a.rms, 1e-3);  // the acceptance
  EXPECT_LE(a.max, 2e-3);
  EXPECT_LE(pb.max_velocity_ratio(), p.limit_margin);
  EXPECT_LE(pb.max_acceleration_ratio(), p.limit_margin);

  // Against the noise-free truth too (the taught poses carry the recording noise).
  model::Kinematics kin(ga2000(), tcp());
  JointVec q, qd, qdd;
  bool on = false;
  double sum = 0;
  int n = 0;
  for (double t = 0; t <= 8.0; t += 0.001, ++n) {
    pb.sample(t, q, qd, qdd, on);
    sum += (kin.fk(q).position - kin.fk(smooth_motion(t)).position).squaredNorm();
  }
  const double rms_truth = std::sqrt(sum / n);
  std::printf("[ measured ] within limits: TCP RMS against the noise-free motion %.4f mm\n",
              rms_truth * 1e3);
  EXPECT_LE(rms_truth, 1e-3);
  // Tighter, from the recording noise: the taught poses scatter about 0.05 mm RMS around the
  // truth (the RMS against them, measured 0.052 mm), and the 401 knots average ~20 samples each,
  // which leaves ~0.05 / sqrt(20) = 0.011 mm plus the fit's own error: measured 0.017 mm. A
  // playback that passed the samples' noise through would sit near 0.05 mm.
  EXPECT_LE(rms_truth, 0.035e-3);
}

TEST(JointPlayback, SpeedScaleStretchesTimeUniformly) {
  const TaughtPath path = record(smooth_motion, 8.0, [](double) { return false; });
  PlaybackParams p;
  const JointPlayback full(path, ga2000(), p);
  p.speed_scale = 0.5;
  const JointPlayback half(path, ga2000(), p);
  EXPECT_NEAR(half.duration(), 16.0, 1e-9);
  // Same knots, times doubled: q̇ halves, q̈ quarters (closed form of time scaling).
  EXPECT_NEAR(half.max_velocity_ratio(), 0.5 * full.max_velocity_ratio(), 1e-12);
  EXPECT_NEAR(half.max_acceleration_ratio(), 0.25 * full.max_acceleration_ratio(), 1e-12);
  JointVec q1, qd1, qdd1, q2, qd2, qdd2;
  bool on = false;
  for (double t = 0; t <= 8.0; t += 0.0137) {
    full.sample(t, q1, qd1, qdd1, on);
    half.sample(2 * t, q2, qd2, qdd2, on);
    EXPECT_LT((q1 - q2).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((qd1 - 2 * qd2).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(half.taught_time(2 * t), t, 1e-12);
  }
}

/// One swing of joint 1 from -1.2 to 1.2 rad (and smaller ones of joints 2, 3, 5) in 0.48 s:
/// peak speed 1.2 pi / 0.48 = 7.85 rad/s = 3.0 x joint 1's 150 deg/s limit.
constexpr double kFastT = 0.48;
JointVec fast_motion(double tau) {
  JointVec q = ga2000().home;
  const double u = 1 - std::cos(M_PI * tau / kFastT);  // 0 -> 2
  q[0] = -1.2 + 1.2 * u;
  q[1] += 0.15 * u;
  q[2] -= 0.2 * u;
  q[4] += 0.3 * u;
  return q;
}

TEST(JointPlayback, SlowsATooFastPathUntilTheLimitsHold) {
  const double tau_on = 0.2, tau_off = 0.35;
  const TaughtPath path =
      record(fast_motion, kFastT, [&](double t) { return t >= tau_on && t < tau_off; });
  const auto& robot = ga2000();
  // The taught path really is 3x too fast (finite differences of the recording).
  double taught_ratio = 0;
  for (std::size_t k = 10; k < path.size(); k += 10) {
    const auto& a = path.samples()[k - 10];
    const auto& b = path.samples()[k];
    taught_ratio = std::max(
        taught_ratio, std::abs(b.q[0] - a.q[0]) / (b.t - a.t) / robot.joints[0].limits.velocity);
  }
  EXPECT_NEAR(taught_ratio, 3.0, 0.05);

  PlaybackParams p;
  const JointPlayback pb(path, robot, p);
  const DenseCheck c = dense_check(pb);
  // Shortest possible time for joint 1 alone: trapezoid at the margin limits.
  const double v = p.limit_margin * robot.joints[0].limits.velocity;
  const double acc = p.limit_margin * robot.joints[0].limits.acceleration;
  const double t_min = 2.4 / v + v / acc;
  const Accuracy a = tcp_accuracy(pb, path);
  std::printf(
      "[ measured ] 3x too fast: taught %.3f s -> played %.3f s (joint-1 bang-bang bound "
      "%.3f s), %d iterations; ratios v %.4f a %.4f (dense check v %.4f a %.4f); TCP path "
      "RMS %.4f mm, max %.4f mm\n",
      kFastT, pb.duration(), t_min, pb.retime_iterations(), pb.max_velocity_ratio(),
      pb.max_acceleration_ratio(), c.vel_ratio, c.acc_ratio, a.rms * 1e3, a.max * 1e3);
  EXPECT_LE(pb.max_velocity_ratio(), p.limit_margin + 1e-9);
  EXPECT_LE(pb.max_acceleration_ratio(), p.limit_margin + 1e-9);
  ASSERT_LE(c.vel_ratio, 1.0);
  ASSERT_LE(c.acc_ratio, 1.0);
  EXPECT_LE(c.vel_ratio, pb.max_velocity_ratio() + 1e-9);  // the reported maxima are maxima
  EXPECT_LE(c.acc_ratio, pb.max_acceleration_ratio() + 1e-9);
  EXPECT_GT(pb.max_velocity_ratio(), 0.8 * p.limit_margin);  // not slowed more than needed
  // Velocity and acceleration are the derivatives of what is played back.
  EXPECT_LT(c.qd_fd_error, 1e-5);
  EXPECT_LT(c.qdd_fd_error, 1e-3);
  EXPECT_GT(pb.duration(), kFastT);
  EXPECT_GE(pb.duration(), t_min);
  EXPECT_LE(pb.duration(), 1.25 * t_min);  // near time-optimal (measured 1.03)
  // Retiming keeps the geometric path.
  EXPECT_LE(a.rms, 1e-3);

  // The spray switches at the taught places: at the playback switch instants the TCP is where
  // it was when the flag changed during teaching.
  model::Kinematics kin(robot, tcp());
  JointVec q, qd, qdd;
  bool on = false;
  std::vector<double> switches;
  bool prev = false;
  const double dt = 1e-4;
  for (double t = 0; t <= pb.duration(); t += dt) {
    pb.sample(t, q, qd, qdd, on);
    if (on != prev) {
      double lo = t - dt, hi = t;  // refine by bisection
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        pb.sample(mid, q, qd, qdd, on);
        (on == prev ? lo : hi) = mid;
      }
      switches.push_back(hi);
      prev = !prev;
    }
  }
  ASSERT_EQ(switches.size(), 2u);
  const auto& s = path.samples();
  const std::size_t k_on = static_cast<std::size_t>(std::lround(tau_on * kRate));
  const std::size_t k_off = static_cast<std::size_t>(std::lround(tau_off * kRate));
  ASSERT_TRUE(s[k_on].tool_on && !s[k_on - 1].tool_on);
  ASSERT_TRUE(!s[k_off].tool_on && s[k_off - 1].tool_on);
  for (int w = 0; w < 2; ++w) {
    pb.sample(switches[static_cast<std::size_t>(w)], q, qd, qdd, on);
    const double e = (kin.fk(q).position - s[w == 0 ? k_on : k_off].pose.position).norm();
    std::printf(
        "[ measured ] tool switch %d at playback %.4f s: TCP %.4f mm from the taught "
        "switch point\n",
        w, switches[static_cast<std::size_t>(w)], e * 1e3);
    EXPECT_LE(e, 1e-3);
  }
}

TEST(JointPlayback, ToolFlagFollowsTheTaughtSamples) {
  // Slow motion, tool on for samples 1000..2499 (taught 1.0 s to 2.5 s), played at half speed.
  const TaughtPath path = record(
      [](double tau) {
        JointVec q = ga2000().home;
        q[0] += 0.2 * (1 - std::cos(M_PI * tau / 2));  // at rest at both ends
        return q;
      },
      4.0, [](double t) { return t >= 1.0 - 1e-9 && t < 2.5 - 1e-9; });
  PlaybackParams p;
  p.speed_scale = 0.5;
  const JointPlayback pb(path, ga2000(), p);
  ASSERT_EQ(pb.retime_iterations(), 0);  // so playback time is exactly twice taught time
  JointVec q, qd, qdd;
  bool on = true;
  int checked = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double t = 2 * path.samples()[k].t;
    // Half a sample period after the sample: unambiguous.
    ASSERT_TRUE(usable(pb.sample(t + 0.001, q, qd, qdd, on)));
    if (k + 1 < path.size()) {
      EXPECT_EQ(on, path.samples()[k].tool_on) << "sample " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4000);
  pb.sample(2 * 0.9995, q, qd, qdd, on);
  EXPECT_FALSE(on);
  pb.sample(2 * 1.0005, q, qd, qdd, on);
  EXPECT_TRUE(on);
  pb.sample(2 * 2.4995, q, qd, qdd, on);
  EXPECT_TRUE(on);
  pb.sample(2 * 2.5005, q, qd, qdd, on);
  EXPECT_FALSE(on);
}

TEST(JointPlayback, EndpointsAreTheTaughtEndpointsAtRest) {
  const TaughtPath path = record(fast_motion, kFastT, [](double) { return true; });
  const JointPlayback pb(path, ga2000(), PlaybackParams{});
  JointVec q, qd, qdd;
  bool on = false;
  EXPECT_EQ(pb.sample(0.0, q, qd, qdd, on), Status::ok);
  EXPECT_LT((q - path.samples().front().q).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(on);
  EXPECT_EQ(pb.sample(pb.duration(), q, qd, qdd, on), Status::ok);
  EXPECT_LT((q - path.samples().back().q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-10);
  // Clamped outside [0, duration], reported as limited.
  EXPECT_EQ(pb.sample(pb.duration() + 1.0, q, qd, qdd, on), Status::limited);
  EXPECT_LT((q - path.samples().back().q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(pb.sample(-1.0, q, qd, qdd, on), Status::limited);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(pb.taught_time(0.0), 0.0);
  EXPECT_EQ(pb.taught_time(pb.duration()), path.samples().back().t);
  EXPECT_EQ(pb.sample(std::numeric_limits<double>::quiet_NaN(), q, qd, qdd, on),
            Status::invalid_input);
  EXPECT_TRUE(q.allFinite());
  EXPECT_FALSE(on);
}

TEST(JointPlayback, TaughtTimeIsMonotonic) {
  const TaughtPath path = record(fast_motion, kFastT, [](double) { return false; });
  const JointPlayback pb(path, ga2000(), PlaybackParams{});
  double prev = pb.taught_time(0.0);
  for (double t = 1e-4; t <= pb.duration(); t += 1e-4) {
    const double tau = pb.taught_time(t);
    EXPECT_GT(tau, prev);
    prev = tau;
  }
}

TEST(JointPlayback, SampleDoesNotAllocate) {
  const TaughtPath path = record(smooth_motion, 8.0, [](double t) { return t > 3.0; });
  const JointPlayback pb(path, ga2000(), PlaybackParams{});
  JointVec q, qd, qdd;
  bool on = false;
  double sum = 0;
  MallocGuard g;
  for (int k = 0; k < 9000; ++k) {
    pb.sample(0.001 * k, q, qd, qdd, on);
    sum += q[0] + pb.taught_time(0.001 * k);
  }
  EXPECT_EQ(g.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(JointPlayback, ClampsASplineOvershootAtAPositionLimit) {
  // Joint 2 ramps up to its upper limit, dwells there, and comes back: the spline rings at the
  // corners of the dwell and would leave the limit by a little; sample() clamps it.
  const double up = ga2000().joints[1].limits.upper;
  const TaughtPath path = record(
      [&](double tau) {
        JointVec q = ga2000().home;
        const double d = std::abs(tau - 2.0);
        q[1] = d < 0.3 ? up : up - 0.4 * (d - 0.3);
        return q;
      },
      4.0, [](double) { return false; });
  // Quantisation may put recorded samples above the limit; keep the test about the spline.
  TaughtPath inside(6);
  for (PathSample s : path.samples()) {
    s.q[1] = std::min(s.q[1], up);
    ASSERT_EQ(inside.append(s), Status::ok);
  }
  const JointPlayback pb(inside, ga2000(), PlaybackParams{});
  JointVec q, qd, qdd;
  bool on = false;
  int limited = 0;
  for (double t = 0; t <= pb.duration(); t += 1e-4) {
    if (pb.sample(t, q, qd, qdd, on) == Status::limited) ++limited;
    ASSERT_LE(q[1], up);
  }
  EXPECT_GT(limited, 0);
}

TEST(JointPlayback, OneSamplePathHoldsThatPose) {
  TaughtPath path(6);
  PathSample s;
  s.q = ga2000().home;
  ASSERT_EQ(path.append(s), Status::ok);
  const JointPlayback pb(path, ga2000(), PlaybackParams{});
  EXPECT_EQ(pb.duration(), 0.0);
  JointVec q, qd, qdd;
  bool on = true;
  EXPECT_EQ(pb.sample(0.0, q, qd, qdd, on), Status::ok);
  EXPECT_EQ(q, s.q);
  EXPECT_FALSE(on);
}

TEST(JointPlayback, RejectsBadInputs) {
  const auto& robot = ga2000();
  const TaughtPath path = record(smooth_motion, 1.0, [](double) { return false; });
  EXPECT_THROW(JointPlayback(TaughtPath(6), robot, PlaybackParams{}), ConfigError);
  EXPECT_THROW(JointPlayback(TaughtPath(), robot, PlaybackParams{}), ConfigError);
  const auto bad = [&](auto set) {
    PlaybackParams p;
    set(p);
    EXPECT_THROW(JointPlayback(path, robot, p), ConfigError);
  };
  bad([](PlaybackParams& p) { p.speed_scale = 0.0; });
  bad([](PlaybackParams& p) { p.speed_scale = 1.5; });
  bad([](PlaybackParams& p) { p.speed_scale = std::numeric_limits<double>::quiet_NaN(); });
  bad([](PlaybackParams& p) { p.knot_spacing = 0.0; });
  bad([](PlaybackParams& p) { p.knot_spacing = -0.02; });
  bad([](PlaybackParams& p) { p.limit_margin = 0.0; });
  bad([](PlaybackParams& p) { p.limit_margin = 1.1; });
  // A path for another robot.
  TaughtPath five(5);
  PathSample s;
  s.q = JointVec::Zero(5);
  ASSERT_EQ(five.append(s), Status::ok);
  EXPECT_THROW(JointPlayback(five, robot, PlaybackParams{}), ConfigError);
  // A knot outside the position limits.
  TaughtPath out(6);
  for (int k = 0; k < 100; ++k) {
    s.t = 0.001 * k;
    s.q = robot.home;
    s.q[2] = robot.joints[2].limits.upper + 0.01 * (k > 50 ? 1.0 : -1.0);
    ASSERT_EQ(out.append(s), Status::ok);
  }
  try {
    JointPlayback pb(out, robot, PlaybackParams{});
    FAIL() << "no exception";
  } catch (const ConfigError& e) {  // bad input, like any other (was std::invalid_argument)
    EXPECT_NE(std::string(e.what()).find("q3"), std::string::npos) << e.what();
  }
  // The same path from a file: the message names the file and the line of the sample.
  const auto file = std::filesystem::temp_directory_path() / "tandem_playback_beyond_limit.csv";
  out.save(file);
  const TaughtPath loaded = TaughtPath::load(file);
  std::filesystem::remove(file);
  try {
    JointPlayback pb(loaded, robot, PlaybackParams{});
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string() + ":"), std::string::npos) << m;
    EXPECT_NE(m.find("within the joint's limits"), std::string::npos) << m;
    // The first knot beyond the limit is a sample after k = 50, i.e. on a line > 52.
    const std::size_t at = m.find(file.string() + ":") + file.string().size() + 1;
    EXPECT_GT(std::stoi(m.substr(at)), 52) << m;
  }
}

}  // namespace
}  // namespace tandem::motion
