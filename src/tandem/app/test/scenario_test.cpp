#include "tandem/app/scenario.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tandem/model/data_paths.hpp"

namespace tandem::app {
namespace {

std::filesystem::path write(const std::string& text) {
  // One file per test: ctest runs the tests of this binary in parallel processes.
  const auto p = std::filesystem::temp_directory_path() /
                 (std::string("tandem_scenario_") +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::string& text) {
  try {
    load_scenario(write(text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const auto& e : std::filesystem::directory_iterator(model::data_dir() / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const Scenario s = load_scenario(e.path());
    EXPECT_FALSE(s.name.empty());
    if (s.type == "scheduling")  // a task-level line: a task model, no robot in the cell
      EXPECT_TRUE(s.task_model.has_value()) << e.path();
    else
      EXPECT_EQ(s.robot_description.name, s.robot) << e.path();
  }
}

TEST(Scenario, DefaultsAndResolvedConfigRoundTrip) {
  const Scenario s = load_scenario(write("name: t\nduration: 6\noperator: {grasps: [[1, 2]]}\n"));
  EXPECT_EQ(s.robot, "ur5");
  EXPECT_TRUE(s.tool_description.has_value());
  EXPECT_TRUE(s.operator_enabled);
  YAML::Emitter out;
  out << s.resolved();
  const Scenario again = load_scenario(write(out.c_str()));
  EXPECT_EQ(again.duration, 6.0);
  EXPECT_EQ(again.cell.servo.bandwidth_hz, s.cell.servo.bandwidth_hz);
  EXPECT_EQ(again.operator_behaviour.grasps, s.operator_behaviour.grasps);
}

TEST(Scenario, CrossFieldChecksNameTheKey) {
  EXPECT_NE(error_of("controller_rate: 3000\n").find("controller_rate"), std::string::npos);
  EXPECT_NE(error_of("record_rate: 2000\n").find("record_rate"), std::string::npos);
  EXPECT_NE(error_of("duration: 3\n").find("ramp_time"), std::string::npos);
  EXPECT_NE(error_of("tool: hammer\n").find("'tool'"), std::string::npos);
  EXPECT_NE(error_of("tool: hammer\n").find("spray_gun"), std::string::npos);
  EXPECT_NE(error_of("type: dance\n").find("cartesian_tracking"), std::string::npos);
  EXPECT_EQ(error_of("tool: none\n"), "");
}

}  // namespace
}  // namespace tandem::app
