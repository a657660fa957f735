// `tandem schedule`: the real binary on shipped and broken task models.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/app/test/cli_fixture.hpp"

namespace {

namespace fs = std::filesystem;

using Result = ::tandem::test::CliResult;
Result tandem(const std::string& args, const fs::path& cwd) { return ::tandem::test::run_tandem(args, cwd); }

class ScheduleCli : public ::tandem::test::CliFixture {};

const std::string kCounterweight =
    std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/counterweight-line.yaml";

TEST_F(ScheduleCli, JsonPlanAndGanttInTheRunFolder) {
  const Result r = tandem("schedule '" + kCounterweight + "' --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["proven_optimal"].get<bool>());
  EXPECT_GT(j["metrics"]["cycle_time_s"].get<double>(), 0.0);
  std::size_t tasks = 0;
  for (const auto& [w, list] : j["plan"].items()) tasks += list.size();
  EXPECT_EQ(tasks, 12u);
  const fs::path folder = j["folder"].get<std::string>();
  EXPECT_TRUE(fs::exists(dir_ / folder / "gantt.svg"));
  EXPECT_TRUE(fs::exists(dir_ / folder / "plan.json"));
}

TEST_F(ScheduleCli, SimulationTableHasTheThreeMethods) {
  const Result r = tandem("schedule '" + kCounterweight + "' --simulate 3", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"static", "two_layer", "greedy", "robot idle", "operator (human)"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST_F(ScheduleCli, InvalidModelsExit2NamingTheTasksAndWriteNothing) {
  const std::string head =
      "name: bad\nworkers:\n  - {name: op, kind: human}\n  - {name: rob, kind: robot}\ntasks:\n";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"  - {name: a, after: [b], by: {op: 1}}\n  - {name: b, after: [a], by: {rob: 1}}\n",
       {"cycle", "'a'", "'b'"}},
      {"  - {name: a, by: {op: 1}}\n  - {name: weld, by: {}}\n", {"weld", "no worker"}},
      {"  - {name: screw, by: {rob: 0}}\n", {"screw", "> 0"}},
      {"  - {name: screw, by: {robto: 3}}\n", {"screw", "robto"}},
  };
  int k = 0;
  for (const auto& [tasks, words] : cases) {
    const auto f = write("bad" + std::to_string(k++) + ".yaml", head + tasks);
    const Result r = tandem("schedule '" + f.string() + "'", dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << w << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "runs"));
  }
}

}  // namespace
