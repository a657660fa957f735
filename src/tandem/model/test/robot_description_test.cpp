#include "tandem/model/robot_description.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::model {
namespace {

const char* kTwoLink = R"(
name: two_link
description: test arm
sources: ["made up for the test"]
joints:
  - name: j1
    origin: {xyz: [0, 0, 0.3]}
    axis: [0, 0, 1]
    limits: {position_deg: [-170, 170], velocity_deg: 180, acceleration: 10, effort: 50}
    link: {mass: 2.0, com: [0.1, 0, 0], inertia: [0.01, 0.02, 0.02, 0, 0, 0],
           capsule: {from: [0, 0, 0], to: [0.3, 0, 0], radius: 0.05}}
  - name: j2
    origin: {xyz: [0.3, 0, 0], rpy_deg: [90, 0, 0]}
    axis: [0, 0, 1]
    limits: {position: [-2, 2], velocity: 3, acceleration: 10, effort: 20}
    link: {mass: 1.0, inertia: [0.01, 0.01, 0.01, 0, 0, 0]}
flange: {xyz: [0.2, 0, 0]}
home_deg: [10, 20]
)";

std::string error_of(const std::string& text) {
  try {
    parse_robot_yaml(text, "arm.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(RobotDescription, ParsesUnitsAndDegrees) {
  const RobotDescription r = parse_robot_yaml(kTwoLink, "arm.yaml");
  ASSERT_EQ(r.dof(), 2);
  EXPECT_NEAR(r.joints[0].limits.upper, 170 * M_PI / 180, 1e-15);
  EXPECT_NEAR(r.joints[0].limits.velocity, M_PI, 1e-15);
  EXPECT_NEAR(r.home[1], 20 * M_PI / 180, 1e-15);
  EXPECT_LT((r.joints[1].origin.rotation() * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_EQ(r.joints[0].capsule->radius, 0.05);
}

TEST(RobotDescription, TypoInKeyIsNamed) {
  const std::string e = error_of(replace(kTwoLink, "effort: 20", "efort: 20"));
  EXPECT_NE(e.find("joints[1].limits"), std::string::npos) << e;
}

TEST(RobotDescription, UnknownKeyIsNamed) {
  const std::string e = error_of(std::string(kTwoLink) + "colour: red\n");
  EXPECT_NE(e.find("'colour'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(RobotDescription, PhysicalChecks) {
  EXPECT_NE(error_of(replace(kTwoLink, "mass: 2.0", "mass: -2.0")).find("joints[0].link.mass"),
            std::string::npos);
  EXPECT_NE(
      error_of(replace(kTwoLink, "[0.01, 0.02, 0.02, 0, 0, 0]", "[0.01, 0.02, 0.05, 0, 0, 0]"))
          .find("triangle"),
      std::string::npos);
  EXPECT_NE(error_of(replace(kTwoLink, "axis: [0, 0, 1]", "axis: [0, 0, 2]")).find("unit vector"),
            std::string::npos);
  EXPECT_NE(
      error_of(replace(kTwoLink, "position: [-2, 2]", "position: [2, -2]")).find("lower < upper"),
      std::string::npos);
  EXPECT_NE(
      error_of(replace(kTwoLink, "home_deg: [10, 20]", "home_deg: [10, 200]")).find("home[1]"),
      std::string::npos);
  EXPECT_NE(error_of(replace(kTwoLink, "home_deg: [10, 20]", "home_deg: [10]")).find("a list of 2"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kTwoLink, "velocity: 3,", "velocity: 0,")).find("velocity"),
            std::string::npos);
}

TEST(RobotDescription, EveryShippedRobotLoadsWithSources) {
  for (const auto& name : list_robots()) {
    const RobotDescription r = load_robot(find_robot_file(name));
    EXPECT_EQ(r.name, name);
    EXPECT_FALSE(r.sources.empty()) << name << " must cite its sources";
    EXPECT_GE(r.dof(), 6) << name;
    for (const auto& j : r.joints) EXPECT_TRUE(j.capsule.has_value()) << name << " " << j.name;
  }
}

TEST(RobotDescription, UnknownRobotNameListsShippedOnes) {
  try {
    find_robot_file("ur55");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ur5"), std::string::npos) << e.what();
  }
}

// A YAML file cannot hold a non-finite number (the reader rejects it), but a URDF or code can:
// validate_robot used to check only limits, masses and inertias, not the frames.
TEST(RobotDescription, NonFiniteFramesAreRejected) {
  const RobotDescription good = load_robot(find_robot_file("ur5"));
  EXPECT_NO_THROW(validate_robot(good));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto rejected = [](const RobotDescription& r, const std::string& key) {
    try {
      validate_robot(r);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  RobotDescription r = good;
  r.joints[2].origin.position.x() = nan;
  EXPECT_TRUE(rejected(r, "joints[2].origin"));
  r = good;
  r.flange.position.z() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(rejected(r, "flange"));
  r = good;
  r.joints[0].link.com.y() = nan;
  EXPECT_TRUE(rejected(r, "joints[0].link"));
  r = good;
  r.joints[1].damping = nan;
  EXPECT_TRUE(rejected(r, "joints[1]"));
  r = good;
  r.joints[3].limits.effort = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(rejected(r, "joints[3].limits"));
}

}  // namespace
}  // namespace tandem::model
