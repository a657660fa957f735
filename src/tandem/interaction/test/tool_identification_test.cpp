#include "tandem/interaction/tool_identification.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/so3.hpp"

namespace tandem::interaction {
namespace {

struct Body {
  double m;
  Vec3 c;
  Mat3 Ic;
};

/// Wrench the robot exerts on the tool, Newton-Euler about the COM moved to the S origin
/// (independent of the regressor).
Wrench newton_euler(const Body& b, const SensorMotion& s) {
  const Vec3 a_com = s.acceleration + s.angular_acceleration.cross(b.c) +
                     s.angular_velocity.cross(s.angular_velocity.cross(b.c));
  Wrench out;
  out.force = b.m * (a_com - s.gravity);
  out.torque = b.Ic * s.angular_acceleration + s.angular_velocity.cross(b.Ic * s.angular_velocity) +
               b.c.cross(out.force);
  return out;
}

/// Spray-gun-like body: 2 kg, COM 9 cm out and 2 cm sideways, a 6 x 9 x 17 cm-ish box.
Body spray_gun() { return {2.0, {0.0, 0.02, 0.09}, Vec3(0.0093, 0.0078, 0.0022).asDiagonal()}; }

/// Sum of sines and its first two derivatives.
struct Sines {
  std::vector<double> amp, freq_hz, phase;
  Vec3 at(double t) const {  // value, first, second derivative
    Vec3 r = Vec3::Zero();
    for (std::size_t i = 0; i < amp.size(); ++i) {
      const double w = 2 * M_PI * freq_hz[i];
      const double x = w * t + phase[i];
      r += amp[i] * Vec3(std::sin(x), w * std::cos(x), -w * w * std::sin(x));
    }
    return r;
  }
};

/// Excitation: orientation R_WS = Rz(yaw) Ry(pitch) Rx(roll) with sums of sines on the angles
/// (1.2-1.5 rad amplitude, up to ~2.5 rad/s), and a sum-of-sines translation (0.1-0.15 m, up to a
/// few m/s^2). Motion quantities are analytic.
struct Excitation {
  Sines roll{{0.7, 0.5, 0.3}, {0.11, 0.29, 0.53}, {0.0, 1.3, 2.1}};
  Sines pitch{{0.6, 0.4, 0.2}, {0.07, 0.23, 0.61}, {0.5, 2.9, 0.2}};
  Sines yaw{{0.8, 0.5, 0.2}, {0.05, 0.19, 0.47}, {1.0, 0.4, 3.3}};
  Sines px{{0.1, 0.05}, {0.13, 0.71}, {0.0, 1.0}};
  Sines py{{0.1, 0.04}, {0.17, 0.83}, {0.3, 2.0}};
  Sines pz{{0.1, 0.05}, {0.09, 0.67}, {1.1, 0.7}};

  Mat3 rotation(double t) const {
    return rotation_from_rpy({roll.at(t)[0], pitch.at(t)[0], yaw.at(t)[0]});
  }
  SensorMotion motion(double t, Vec3* omega_W_out = nullptr) const {
    const Vec3 r = roll.at(t), p = pitch.at(t), y = yaw.at(t);
    const Mat3 Rz = Eigen::AngleAxisd(y[0], Vec3::UnitZ()).toRotationMatrix();
    const Mat3 Ry = Eigen::AngleAxisd(p[0], Vec3::UnitY()).toRotationMatrix();
    const Mat3 R = rotation(t);
    const Vec3 ez = Vec3::UnitZ(), ey_W = Rz * Vec3::UnitY(), ex_W = Rz * Ry * Vec3::UnitX();
    const Vec3 w_zy = y[1] * ez + p[1] * ey_W;
    const Vec3 omega_W = w_zy + r[1] * ex_W;
    const Vec3 alpha_W = y[2] * ez + p[2] * ey_W + p[1] * (y[1] * ez).cross(ey_W) + r[2] * ex_W +
                         r[1] * w_zy.cross(ex_W);
    const Vec3 acc_W{px.at(t)[2], py.at(t)[2], pz.at(t)[2]};
    if (omega_W_out) *omega_W_out = omega_W;
    SensorMotion s;
    s.angular_velocity = R.transpose() * omega_W;
    s.angular_acceleration = R.transpose() * alpha_W;
    s.acceleration = R.transpose() * acc_W;
    s.gravity = R.transpose() * gravity_world();
    return s;
  }
};

constexpr double kForceNoise = 0.05;    // N
constexpr double kTorqueNoise = 0.002;  // N·m
const Wrench kOffset{{1.5, -2.0, 3.0}, {0.10, -0.05, 0.20}};

ToolIdentificationSample sample(const Body& b, const SensorMotion& s, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec6 noise{kForceNoise * n(rng),  kForceNoise * n(rng),  kForceNoise * n(rng),
                   kTorqueNoise * n(rng), kTorqueNoise * n(rng), kTorqueNoise * n(rng)};
  return {Wrench::from_vector(kOffset.vector() - newton_euler(b, s).vector() + noise), s};
}

std::vector<ToolIdentificationSample> dynamic_log(const Body& b, std::uint64_t seed) {
  const Excitation ex;
  std::mt19937_64 rng(seed);
  std::vector<ToolIdentificationSample> log;
  for (int k = 0; k < 10000; ++k)
    log.push_back(sample(b, ex.motion(1e-3 * k), rng));  // 10 s, 1 kHz
  return log;
}

TEST(ToolIdentification, ExcitationDerivativesAreConsistent) {
  // The generator's analytic omega/alpha against finite differences of its own orientation.
  const Excitation ex;
  const double h = 1e-5;
  for (double t : {0.3, 2.7, 5.1, 9.4}) {
    const Quat q0(ex.rotation(t - h)), q1(ex.rotation(t + h));
    const Vec3 w_fd = angular_velocity_between(q0, q1, 2 * h);
    Vec3 w, wm, wp;
    ex.motion(t, &w);
    ex.motion(t - h, &wm);
    ex.motion(t + h, &wp);
    EXPECT_LT((w - w_fd).norm(), 1e-6) << t;
    const SensorMotion s = ex.motion(t);
    const Vec3 alpha_W = ex.rotation(t) * s.angular_acceleration;
    EXPECT_LT((alpha_W - (wp - wm) / (2 * h)).norm(), 1e-5) << t;
    EXPECT_GT(w.norm(), 0.1);
  }
}

// Two noise seeds (the fresh log of the last check on seed + 1). The limits beside each check
// are from seeds 40-51 (12 logs), measured with the worst of them.
TEST(ToolIdentification, RecoversSprayGunFromDynamicExcitation) {
  const Body b = spray_gun();
  for (const std::uint64_t seed : {42u, 44u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto log = dynamic_log(b, seed);
    double max_w = 0, max_alpha = 0, max_a = 0;
    for (const auto& s : log) {
      max_w = std::max(max_w, s.motion.angular_velocity.norm());
      max_alpha = std::max(max_alpha, s.motion.angular_acceleration.norm());
      max_a = std::max(max_a, s.motion.acceleration.norm());
    }
    const ToolFit fit = identify_tool(log);
    const double mass_err = std::abs(fit.mass - b.m) / b.m;
    const double com_err = (fit.com - b.c).norm();
    const double offset_f_err = (fit.offset.force - kOffset.force).norm();
    const double offset_t_err = (fit.offset.torque - kOffset.torque).norm();
    const double inertia_err = (fit.inertia_com - b.Ic).norm() / b.Ic.norm();
    std::printf(
        "[ measured ] max |w| %.2f rad/s, |alpha| %.2f rad/s^2, |a| %.2f m/s^2\n"
        "[ measured ] mass error %.4f %%, COM error %.4f mm, offset error %.4f N / %.5f N·m, "
        "inertia-about-COM rel. error %.2f %%\n"
        "[ measured ] residual rms %.4f N, %.5f N·m, rank %d, physical %d\n",
        max_w, max_alpha, max_a, 100 * mass_err, 1e3 * com_err, offset_f_err, offset_t_err,
        100 * inertia_err, fit.residual_force_rms, fit.residual_torque_rms, fit.rank, fit.physical);
    EXPECT_EQ(fit.samples, log.size());
    EXPECT_EQ(fit.rank, 16);
    EXPECT_TRUE(fit.physical);
    // The acceptance (2 %, 5 mm) is far above what the fit does (worst 0.0044 % and
    // 9.3 um); the 5-sigma check below holds mass and COM to what the noise allows.
    EXPECT_LT(mass_err, 0.02);
    EXPECT_LT(com_err, 0.005);
    EXPECT_LT(offset_f_err, 0.003);  // measured worst 1.18 mN
    EXPECT_LT(offset_t_err, 3e-4);   // measured worst 0.108 mN·m
    EXPECT_LT(inertia_err, 0.01);    // measured worst 0.38 %
    // Residuals are the noise (the model is exact): the fit neither under- nor over-fits. The
    // sample RMS of 30 000 noise values has a relative spread of 1/sqrt(60 000) = 0.41 %; 2 % is
    // 5 of those (measured worst 0.93 % force, 0.63 % torque).
    EXPECT_NEAR(fit.residual_force_rms, kForceNoise, 0.02 * kForceNoise);
    EXPECT_NEAR(fit.residual_torque_rms, kTorqueNoise, 0.02 * kTorqueNoise);
    // The reported standard errors explain the actual errors (within 5 sigma), all ten
    // parameters (measured worst 2.97 sigma).
    const InertialVector truth = make_inertial_vector(b.m, b.c, b.Ic);
    for (int i = 0; i < 10; ++i) {
      EXPECT_LT(std::abs(fit.phi[i] - truth[i]), 5 * fit.phi_stddev[i] + 1e-12) << i;
      EXPECT_TRUE(std::isfinite(fit.phi_stddev[i]));
    }
    // The fitted tool compensates a fresh log of the same tool to the noise level.
    ToolCompensation comp(fit.phi, {});
    ASSERT_EQ(comp.set_offset(fit.offset), Status::ok);
    const auto fresh = dynamic_log(b, seed + 1);
    double worst = 0.0;
    for (const auto& s : fresh) {
      ContactEstimate est;
      ASSERT_EQ(comp.contact(s.reading_S, s.motion, est), Status::ok);
      worst = std::max(worst, est.raw.force.norm());
    }
    std::printf("[ measured ] fresh log, worst |contact force| with the fitted tool %.3f N\n",
                worst);
    // The largest of 10 000 noise vectors (0.05 N per axis) is about 5 sigma, 0.25 N: measured
    // worst 0.278 N; 0.35 N is 7 sigma.
    EXPECT_LT(worst, 0.35);
  }
}

TEST(ToolIdentification, StaticExcitationIsRankDeficient) {
  const Body b = spray_gun();
  std::mt19937_64 rng(8);
  std::vector<ToolIdentificationSample> log;
  for (const Vec3& rv : {Vec3(0, 0, 0), Vec3(1.2, 0, 0), Vec3(0, -1.0, 0), Vec3(0.5, 0.5, 1.0),
                         Vec3(-0.8, 0.3, 0.0)}) {
    SensorMotion s;
    s.gravity = quat_exp(rv).conjugate() * gravity_world();
    for (int k = 0; k < 200; ++k) log.push_back(sample(b, s, rng));
  }
  const ToolFit fit = identify_tool(log);
  std::printf("[ measured ] static: rank %d, physical %d, mass error %.4f %%, COM error %.3f mm\n",
              fit.rank, fit.physical, 100 * std::abs(fit.mass - b.m) / b.m,
              1e3 * (fit.com - b.c).norm());
  EXPECT_LT(fit.rank, 16);
  EXPECT_EQ(fit.rank, 10);  // the 6 inertia entries are not excited at rest
  for (int i = 4; i < 10; ++i) EXPECT_TRUE(std::isinf(fit.phi_stddev[i])) << i;
  // Mass, COM and offset are still identifiable from several orientations.
  EXPECT_LT(std::abs(fit.mass - b.m) / b.m, 0.02);
  EXPECT_LT((fit.com - b.c).norm(), 0.005);
  EXPECT_FALSE(fit.physical);  // minimum-norm inertia (zero) is not a physical body
}

TEST(ToolIdentification, RejectsTooFewOrNonFiniteSamples) {
  const Body b = spray_gun();
  auto log = dynamic_log(b, 1);
  log.resize(2);
  EXPECT_THROW(identify_tool(log), ConfigError);
  log = dynamic_log(b, 1);
  log.resize(100);
  log[50].motion.angular_velocity.x() = std::nan("");
  EXPECT_THROW(identify_tool(log), ConfigError);
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::path(testing::TempDir()) / ("tool_ident_" + name);
}

TEST(ToolIdentificationLog, RoundTripIsExact) {
  auto log = dynamic_log(spray_gun(), 5);
  log.resize(200);
  const auto path = temp_file("roundtrip.csv");
  write_identification_log(path, log);
  const auto back = read_identification_log(path);
  ASSERT_EQ(back.size(), log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(back[k].reading_S.vector(), log[k].reading_S.vector()) << k;
    EXPECT_EQ(back[k].motion.acceleration, log[k].motion.acceleration) << k;
    EXPECT_EQ(back[k].motion.angular_acceleration, log[k].motion.angular_acceleration) << k;
    EXPECT_EQ(back[k].motion.angular_velocity, log[k].motion.angular_velocity) << k;
    EXPECT_EQ(back[k].motion.gravity, log[k].motion.gravity) << k;
  }
  std::filesystem::remove(path);
}

TEST(ToolIdentificationLog, ColumnsInAnyOrderExtraIgnored) {
  const auto path = temp_file("reordered.csv");
  {
    std::ofstream f(path);
    f << "# recorded on the bench\n"
         "gz,gy,gx,wz,wy,wx,alphaz,alphay,alphax,az,ay,az_filtered,ax,tz,ty,tx,fz,fy,fx,t,note\n"
         "-9.8,0,0,0.3,0.2,0.1,3,2,1,0.9,0.8,99,0.7,0.06,0.05,0.04,19.6,-2,1,0.0,x\n"
         "\n";
  }
  const auto s = read_identification_log(path);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].reading_S.force, Vec3(1, -2, 19.6));
  EXPECT_EQ(s[0].reading_S.torque, Vec3(0.04, 0.05, 0.06));
  EXPECT_EQ(s[0].motion.acceleration, Vec3(0.7, 0.8, 0.9));
  EXPECT_EQ(s[0].motion.angular_acceleration, Vec3(1, 2, 3));
  EXPECT_EQ(s[0].motion.angular_velocity, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s[0].motion.gravity, Vec3(0, 0, -9.8));
  std::filesystem::remove(path);
}

/// Message of the ConfigError read_identification_log throws on `text` ("" if none).
std::string read_error(const std::string& text) {
  const auto path = temp_file("bad.csv");
  {
    std::ofstream f(path);
    f << text;
  }
  std::string msg;
  try {
    read_identification_log(path);
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  std::filesystem::remove(path);
  return msg;
}

TEST(ToolIdentificationLog, BadCsvNamesFileLineAndColumn) {
  const std::string header =
      "t,fx,fy,fz,tx,ty,tz,ax,ay,az,alphax,alphay,alphaz,wx,wy,wz,gx,gy,gz\n";
  const std::string good = "0,1,2,3,0.1,0.2,0.3,0,0,0,0,0,0,0,0,0,0,0,-9.8\n";
  // Line 3, column fy not a number.
  std::string msg =
      read_error(header + good + "0.001,1,abc,3,0.1,0.2,0.3,0,0,0,0,0,0,0,0,0,0,0,-9.8\n");
  EXPECT_NE(msg.find("bad.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'fy'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("abc"), std::string::npos) << msg;
  // Trailing garbage and non-finite values are rejected too.
  msg = read_error(header + "0,1,2,3x,0.1,0.2,0.3,0,0,0,0,0,0,0,0,0,0,0,-9.8\n");
  EXPECT_NE(msg.find("bad.csv:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'fz'"), std::string::npos) << msg;
  msg = read_error(header + "0,1,2,3,0.1,0.2,0.3,0,0,0,0,0,0,nan,0,0,0,0,-9.8\n");
  EXPECT_NE(msg.find("'wx'"), std::string::npos) << msg;
  // Short row: the first missing column is named.
  msg = read_error(header + good + good + "0,1,2,3,0.1,0.2,0.3,0,0,0,0,0,0,0,0\n");
  EXPECT_NE(msg.find("bad.csv:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'wz'"), std::string::npos) << msg;
  // Missing header column.
  msg = read_error("t,fx,fy,fz,tx,ty,tz,ax,ay,az,alphax,alphay,alphaz,wx,wy,wz,gx,gz\n" + good);
  EXPECT_NE(msg.find("bad.csv:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'gy'"), std::string::npos) << msg;
  EXPECT_FALSE(read_error("").empty());
  EXPECT_THROW(read_identification_log(temp_file("does_not_exist.csv")), ConfigError);
}

}  // namespace
}  // namespace tandem::interaction
