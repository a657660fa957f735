#include "tandem/app/cell_assembly_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli_fixture.hpp"
#include "tandem/core/config.hpp"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

std::string shipped(const std::string& rel) {
  std::ifstream in(std::string(TANDEM_DATA_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// The shipped scenario with its parts named by absolute path (so that a copy anywhere loads).
std::string cell_text() {
  const std::string dir = std::string(TANDEM_DATA_DIR) + "/scenarios/";
  std::string s = shipped("scenarios/cell-assembly.yaml");
  for (const char* part : {"cell-assembly/teaching.yaml", "cell-assembly/correction.yaml", "tasks/cell-assembly.yaml"})
    s = replaced(s, std::string(": ") + part, ": " + dir + part);
  return s;
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class CellAssemblyCli : public test::CliFixture {
 protected:
  void expect_bad_input(const std::string& text, const std::vector<std::string>& want) {
    write("cell.yaml", text);
    const test::CliResult r = test::run_tandem("run cell.yaml", dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    for (const auto& w : want) EXPECT_NE(r.err.find(w), std::string::npos) << w << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "runs")) << "bad input must write nothing";
  }
};

// Bad input (issue 18): a task script naming an unknown station or task, a robot the task model
// does not list (the cell's or a phase's) -> exit 2 with one line naming the file and key.
TEST_F(CellAssemblyCli, UnknownStationTaskOrRobotIsBadInput) {
  expect_bad_input(replaced(cell_text(), "take_cover: [tool, fixture]", "take_cover: [tool, shelf]"),
                   {"cell.yaml", "scripts", "shelf", "fixture"});
  expect_bad_input(replaced(cell_text(), "    scan_order: [tray]\n", "    scan_order: [tray]\n    glue_panel: [tray]\n"),
                   {"cell.yaml", "glue_panel", "cell-assembly.yaml"});
  expect_bad_input(replaced(cell_text(), "robot: ur5", "robot: kuka_lwr4"),
                   {"cell.yaml", "robot", "kuka_lwr4", "ur5"});
  expect_bad_input(replaced(cell_text(), std::string(TANDEM_DATA_DIR) + "/scenarios/cell-assembly/teaching.yaml",
                            std::string(TANDEM_DATA_DIR) + "/scenarios/walkthrough-painting.yaml"),
                   {"cell.yaml", "teaching", "ga2000"});
}

// A person who leaves in the middle of their first task (issue 18): the task is pending again,
// layer 1 re-plans it for the robot on the worker lane, and the cycle is finished by the robot.
TEST(CellAssembly, APersonWhoLeavesMidTaskIsReplannedAndTheRunGoesOn) {
  Scenario s = load_scenario(fs::path(TANDEM_DATA_DIR) / "scenarios" / "cell-assembly-short.yaml");
  CellAssemblyScenario& ca = s.cell_assembly;
  ca.cycles = 1;
  ca.methods = {"two_layer"};
  ca.out_of_plan_probability = 0.0;
  // s: the person's first task (mount_display, ~9-15 s into the cycle: the robot scans and
  // places the faceplate first) is under way.
  ca.person_leaves_at = 11.0;
  RunOptions o;
  o.runs_root = fs::temp_directory_path() / ("tandem-cell-assembly-test-" + std::to_string(::getpid()));
  fs::remove_all(o.runs_root);
  o.progress = false;
  const RunResult r = run_cell_assembly(s, o);
  EXPECT_GE(r.metric("two_layer_replans"), 1);
  EXPECT_EQ(r.metric("two_layer_cycles_completed"), 1);
  EXPECT_GE(r.metric("two_layer_min_clearance_mm"), 1e3 * s.safety.filter.barriers.barrier.safety_distance - 10.0);
  EXPECT_EQ(r.metric("controller_faults"), 0);
  // tasks.csv: the person's task given up (aborted = 1), then every task done by the robot.
  std::ifstream in(r.folder / "tasks.csv");
  std::string line;
  std::getline(in, line);
  int aborted = 0, robot = 0, person = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> c;  // method,cycle,task,worker,start_s,end_s,aborted,out_of_order
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    ASSERT_EQ(c.size(), 8u) << line;
    if (c[3] == "operator") ++person, aborted += c[6] == "1";
    if (c[3] == "ur5") ++robot;
  }
  EXPECT_EQ(person, 1);
  EXPECT_EQ(aborted, 1);
  EXPECT_EQ(robot, s.task_model->task_count());
  fs::remove_all(o.runs_root);
}

}  // namespace
}  // namespace tandem::app
