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

// cell.runtime: the executor, the RSI link and the fake controller in the scenario file, checked
// like every other key, and written back into the resolved configuration.
TEST(Scenario, CellRuntimeSectionIsReadCheckedAndWrittenBack) {
  const Scenario s = load_scenario(write(
      "name: t\ncell:\n  seed: 3\n  runtime:\n    executor: {watchdog_margin: 0.02, fifo_priority: 60}\n"
      "    rsi: {period: 0.012, timeout: 0.5}\n    fake_rsi: {latency: 0.002, holdon: 0}\n"));
  EXPECT_EQ(s.runtime.executor.watchdog_margin, 0.02);
  EXPECT_EQ(s.runtime.executor.fifo_priority, 60);
  EXPECT_TRUE(s.runtime.executor.lock_memory);  // the default
  EXPECT_EQ(s.runtime.rsi.period, 0.012);
  EXPECT_EQ(s.runtime.fake_rsi.latency, 0.002);
  EXPECT_EQ(s.runtime.fake_rsi.holdon, 0);
  YAML::Emitter out;
  out << s.resolved();
  const Scenario again = load_scenario(write(out.c_str()));
  EXPECT_EQ(again.runtime.rsi.timeout, 0.5);
  EXPECT_EQ(again.runtime.fake_rsi.holdon, 0);
  EXPECT_EQ(again.cell.seed, 3);
}

TEST(Scenario, CellRuntimeErrorsNameTheKeyTheLineAndWhatIsAllowed) {
  // A range of visit(): file:line, key path, allowed interval.
  const std::string range = error_of("cell:\n  runtime:\n    executor: {fifo_priority: 120}\n");
  EXPECT_NE(range.find("cell.runtime.executor.fifo_priority"), std::string::npos) << range;
  EXPECT_NE(range.find(":3"), std::string::npos) << range;
  // A check only validate() makes (the RSI cycles are 4 and 12 ms), at the key's own line.
  const std::string cycle = error_of("cell:\n  runtime:\n    rsi:\n      period: 0.008\n");
  EXPECT_NE(cycle.find("cell.runtime.rsi.period"), std::string::npos) << cycle;
  EXPECT_NE(cycle.find("0.004 or 0.012"), std::string::npos) << cycle;
  EXPECT_NE(cycle.find(":4"), std::string::npos) << cycle;
  // The timeout must cover a period: reported against the key the file set.
  const std::string timeout = error_of("cell:\n  runtime:\n    rsi: {period: 0.012, timeout: 0.005}\n");
  EXPECT_NE(timeout.find("cell.runtime.rsi.timeout"), std::string::npos) << timeout;
  // A typo is an unknown key, as everywhere.
  const std::string typo = error_of("cell:\n  runtime:\n    rsi: {timeuot: 0.2}\n");
  EXPECT_NE(typo.find("timeuot"), std::string::npos) << typo;
  EXPECT_NE(typo.find("timeout"), std::string::npos) << typo;
}

}  // namespace
}  // namespace tandem::app
