#include "tandem/app/prediction_loop_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tandem/core/config.hpp"

namespace tandem::app {
namespace {

Scenario scenario() {
  return load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios" /
                       "prediction-closed-loop.yaml");
}

// The closed loop, short (issue 18): one person reaches for the robot's tool, then for an
// object away from its path, with prediction and no barriers. The reach for the tool pauses the
// robot before the hand is within D_s (it stays out, or the tip is below 1 cm/s when it comes
// in); the reach for the object causes no pause.
TEST(PredictionLoop, AReachForTheToolPausesTheRobotBeforeDsAndOneElsewhereDoesNot) {
  Scenario s = scenario();
  PredictionLoopScenario& pl = s.prediction_loop;
  pl.people = 1;
  pl.tuned_people = 1;
  pl.configurations = {"prediction"};
  pl.person.script = {-1, 3};
  pl.person.chain_probability = 0.0;
  pl.train_people = 4;
  pl.train_movements = 30;
  pl.epochs = 20;
  s.duration = 11.0;
  RunOptions o;
  o.runs_root = std::filesystem::temp_directory_path() / "tandem-prediction-loop-test";
  std::filesystem::remove_all(o.runs_root);
  o.progress = false;
  const RunResult r = run_prediction_loop(s, o);
  EXPECT_EQ(r.metric("prediction_toward_reaches"), 1);
  EXPECT_EQ(r.metric("prediction_toward_late"), 0);
  EXPECT_GE(r.metric("prediction_pauses"), 1);
  EXPECT_GE(r.metric("prediction_reaches"), 3);  // tool, home, object (and home)
  // reaches.csv: target (column 3) and paused (column 13) of each reach.
  std::ifstream in(r.folder / "reaches.csv");
  std::string line;
  std::getline(in, line);
  int tool = 0, object = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    ASSERT_GE(c.size(), 14u);
    if (c[3] == "tool") {
      ++tool;
      EXPECT_EQ(c[13], "1") << line;
    }
    if (c[3] == "object") {
      ++object;
      EXPECT_EQ(c[13], "0") << line;
    }
  }
  EXPECT_EQ(tool, 1);
  EXPECT_EQ(object, 1);
  for (const char* f : {"report.html", "runs.csv", "reaches.csv", "clearance.svg",
                        "trace-prediction.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(r.folder / f)) << f;
}

TEST(PredictionLoop, BadConfigurationsAreConfigErrors) {
  EXPECT_THROW(parse_configurations("cbf,ssm", "--configs"), ConfigError);
  EXPECT_THROW(parse_configurations("cbf,cbf", "--configs"), ConfigError);
  EXPECT_EQ(parse_configurations("prediction,cbf", "--configs").size(), 2u);
}

}  // namespace
}  // namespace tandem::app
