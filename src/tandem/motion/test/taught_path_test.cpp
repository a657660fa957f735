#include "tandem/motion/taught_path.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"

namespace tandem::motion {
namespace {

PathSample make_sample(double t, int dof, bool on = false) {
  PathSample s;
  s.t = t;
  s.pose.position = Vec3(0.1 * t, 0.2, 0.3);
  s.pose.orientation = Quat(Eigen::AngleAxisd(t, Vec3::UnitZ()));
  s.q = JointVec::Constant(dof, 0.5 * t);
  s.tool_on = on;
  return s;
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::path(testing::TempDir()) / ("taught_path_test_" + name + ".csv");
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(TaughtPath, AppendKeepsValidSamplesAndRejectsBadOnesWithoutKeepingThem) {
  TaughtPath p(3);
  EXPECT_EQ(p.append(make_sample(0.0, 3)), Status::ok);
  EXPECT_EQ(p.append(make_sample(0.001, 3, true)), Status::ok);
  EXPECT_EQ(p.append(make_sample(0.001, 3)), Status::invalid_input);  // t does not increase
  EXPECT_EQ(p.append(make_sample(0.0005, 3)), Status::invalid_input);
  EXPECT_EQ(p.append(make_sample(0.002, 4)), Status::invalid_input);  // wrong size
  PathSample bad = make_sample(0.003, 3);
  bad.q[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.append(bad), Status::invalid_input);
  bad = make_sample(0.003, 3);
  bad.pose.position.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(p.append(bad), Status::invalid_input);
  bad = make_sample(std::numeric_limits<double>::quiet_NaN(), 3);
  EXPECT_EQ(p.append(bad), Status::invalid_input);
  bad = make_sample(0.003, 3);
  bad.pose.orientation.coeffs() *= 1.1;  // not a unit quaternion
  EXPECT_EQ(p.append(bad), Status::invalid_input);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.samples()[1].tool_on);
  EXPECT_DOUBLE_EQ(p.duration(), 0.001);
  EXPECT_EQ(p.dof(), 3);
  p.clear();
  EXPECT_EQ(p.size(), 0u);
  EXPECT_EQ(p.duration(), 0.0);
  EXPECT_EQ(p.append(make_sample(-1.0, 3)), Status::ok);  // any time after a clear
}

TEST(TaughtPath, DefaultConstructedPathTakesTheJointCountOfTheFirstSample) {
  TaughtPath p;
  EXPECT_EQ(p.dof(), 0);
  // A JointVec cannot hold more than kMaxJoints (building one past its capacity is itself an
  // Eigen assertion), so the reachable out-of-range size is an empty joint vector.
  EXPECT_EQ(p.append(make_sample(0.0, 0)), Status::invalid_input);
  EXPECT_EQ(p.dof(), 0);
  EXPECT_EQ(p.append(make_sample(0.0, 6)), Status::ok);
  EXPECT_EQ(p.dof(), 6);
  EXPECT_EQ(p.append(make_sample(1.0, 5)), Status::invalid_input);
  EXPECT_THROW(TaughtPath(0), std::invalid_argument);
  EXPECT_THROW(TaughtPath(kMaxJoints + 1), std::invalid_argument);
}

TEST(TaughtPath, AppendDoesNotAllocateWithinTheReservedCapacity) {
  TaughtPath p(6);
  p.reserve(1000);
  const PathSample s0 = make_sample(0.0, 6);
  PathSample s = s0;
  {
    MallocGuard g;
    for (int k = 0; k < 1000; ++k) {
      s.t = 0.001 * k;
      ASSERT_EQ(p.append(s), Status::ok);
    }
    EXPECT_EQ(g.count(), 0);
  }
  // Beyond the capacity the vector grows (documented): the guard must see it.
  MallocGuard g;
  s.t = 2.0;
  EXPECT_EQ(p.append(s), Status::ok);
  EXPECT_GT(g.count(), 0);
}

TEST(TaughtPath, CsvRoundTripIsBitExact) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-300, 300);
  const auto wild = [&]() -> double { return std::ldexp(mant(rng), expo(rng)); };
  TaughtPath p(7);
  double t = -3.0;
  for (int k = 0; k < 500; ++k) {
    t += 1e-3 * (1.0 + std::abs(mant(rng)));  // irregular, non-representable steps
    PathSample s;
    s.t = t;
    s.pose.position = Vec3(wild(), mant(rng), k == 3 ? -0.0 : wild());
    s.pose.orientation = Quat(mant(rng), mant(rng), mant(rng), mant(rng)).normalized();
    s.q.resize(7);
    for (int i = 0; i < 7; ++i) s.q[i] = i == 6 ? wild() : mant(rng) * M_PI;
    s.tool_on = (k / 37) % 2 == 1;
    ASSERT_EQ(p.append(s), Status::ok);
  }
  const auto file = temp_file("roundtrip");
  p.save(file);
  const TaughtPath r = TaughtPath::load(file);
  ASSERT_EQ(r.dof(), 7);
  ASSERT_EQ(r.size(), p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const PathSample &a = p.samples()[k], &b = r.samples()[k];
    EXPECT_TRUE(same_bits(a.t, b.t)) << k;
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(a.pose.position[i], b.pose.position[i])) << k;
    for (int i = 0; i < 4; ++i)
      EXPECT_TRUE(same_bits(a.pose.orientation.coeffs()[i], b.pose.orientation.coeffs()[i])) << k;
    for (int i = 0; i < 7; ++i) EXPECT_TRUE(same_bits(a.q[i], b.q[i])) << k << " q" << i;
    EXPECT_EQ(a.tool_on, b.tool_on) << k;
  }
  // The header is the documented one.
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,z,qw,qx,qy,qz,q1,q2,q3,q4,q5,q6,q7,tool_on");
  std::filesystem::remove(file);
}

/// Loads `text` and returns the ConfigError message (fails the test if none is thrown).
std::string load_error(const std::string& name, const std::string& text) {
  const auto file = temp_file(name);
  {
    std::ofstream out(file);
    out << text;
  }
  std::string msg;
  try {
    TaughtPath::load(file);
    ADD_FAILURE() << "no ConfigError for " << name;
  } catch (const ConfigError& e) {
    msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  }
  std::filesystem::remove(file);
  return msg;
}

TEST(TaughtPath, CorruptCsvGivesAConfigErrorNamingLineColumnAndValue) {
  const std::string header = "t,x,y,z,qw,qx,qy,qz,q1,q2,tool_on\n";
  const std::string good1 = "0,0.5,0,1,1,0,0,0,0.1,0.2,0\n";
  const std::string good2 = "0.001,0.5,0,1,1,0,0,0,0.1,0.2,1\n";
  std::string m =
      load_error("bad_number", header + good1 + good2 + "0.002,0.5,abc,1,1,0,0,0,0.1,0.2,1\n");
  EXPECT_NE(m.find(":4:"), std::string::npos) << m;
  EXPECT_NE(m.find("column 3 (y)"), std::string::npos) << m;
  EXPECT_NE(m.find("'abc'"), std::string::npos) << m;

  m = load_error("trailing_garbage", header + good1 + "0.001,0.5,0,1,1,0,0,0,0.1,0.2x,1\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("column 10 (q2)"), std::string::npos) << m;

  m = load_error("field_count", header + good1 + "0.001,0.5,0,1,1,0,0,0,0.1,1\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("11 comma-separated fields, found 10"), std::string::npos) << m;

  m = load_error("tool_flag", header + good1 + "0.001,0.5,0,1,1,0,0,0,0.1,0.2,2\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("0 or 1"), std::string::npos) << m;

  m = load_error("time", header + good2 + good1);
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("column 1 (t)"), std::string::npos) << m;

  m = load_error("nan", header + good1 + "nan,0.5,0,1,1,0,0,0,0.1,0.2,1\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;

  m = load_error("quaternion", header + good1 + "0.001,0.5,0,1,2,0,0,0,0.1,0.2,1\n");
  EXPECT_NE(m.find("unit quaternion"), std::string::npos) << m;

  m = load_error("header", "t,x,y,z,qw,qx,qy,qz,j1,q2,tool_on\n" + good1);
  EXPECT_NE(m.find(":1:"), std::string::npos) << m;
  EXPECT_NE(m.find("'j1'"), std::string::npos) << m;

  m = load_error("empty", "");
  EXPECT_NE(m.find("empty"), std::string::npos) << m;
}

TEST(TaughtPath, LoadAcceptsCrlfAndATrailingBlankLine) {
  const auto file = temp_file("crlf");
  {
    std::ofstream out(file);
    out << "t,x,y,z,qw,qx,qy,qz,q1,tool_on\r\n0,1,2,3,1,0,0,0,0.25,1\r\n\n";
  }
  const TaughtPath p = TaughtPath::load(file);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.samples()[0].q[0], 0.25);
  EXPECT_TRUE(p.samples()[0].tool_on);
  std::filesystem::remove(file);
}

TEST(TaughtPath, SaveAndLoadNameTheFileWhenItCannotBeOpened) {
  TaughtPath p(2);
  ASSERT_EQ(p.append(make_sample(0.0, 2)), Status::ok);
  const std::filesystem::path nowhere = "/nonexistent_dir_for_tandem_test/path.csv";
  try {
    p.save(nowhere);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere.string()), std::string::npos) << e.what();
  }
  try {
    TaughtPath::load(nowhere);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::motion
