// The bad-input contract of the tandem binary (issue 15): every command exits 2 on bad input,
// with one line on stderr that names the file, the line and what is allowed, and writes nothing.
// Each case here exited 1 (with a message that did not name the file, or std::bad_alloc) before
// the loaders reported it as a ConfigError.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tandem/app/test/cli_fixture.hpp"

// A named namespace: the unity build puts this file beside the other CLI tests.
namespace tandem::exit_code_test {

namespace fs = std::filesystem;

using Result = test::CliResult;
Result run(const std::string& args, const fs::path& cwd) { return test::run_tandem(args, cwd); }

std::string shipped(const std::string& rel) {
  std::ifstream in(std::string(TANDEM_DATA_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class ExitCodes : public test::CliFixture {
 protected:
  /// Runs `args`, expects exit 2 and one stderr line containing every word of `want`.
  void expect_bad_input(const std::string& args, const std::vector<std::string>& want) {
    const Result r = run(args, dir_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    for (const auto& w : want) EXPECT_NE(r.err.find(w), std::string::npos) << w << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "runs")) << "bad input must write nothing";
  }
};

// yaml-cpp cannot convert a list key to a string: it printed "yaml-cpp: error at line 1,
// column 3: bad conversion" without the file and exited 1.
TEST_F(ExitCodes, NonScalarYamlKeyNamesFileAndLine) {
  write("key.yaml", shipped("scenarios/demo.yaml") + "\n? [a]: 1\n");
  const std::size_t line = lines(shipped("scenarios/demo.yaml")) + 2;
  expect_bad_input("run key.yaml", {"key.yaml:" + std::to_string(line) + ":", "plain key name"});
  // The same in a robot description, reached through the scenario, and in a task model.
  write("tasks.yaml", "? {a: 1}: 2\n" + shipped("scenarios/tasks/elevator-panel.yaml"));
  expect_bad_input("schedule tasks.yaml", {"tasks.yaml:1:", "plain key name"});
}

TEST_F(ExitCodes, RepeatedKeysAndAliasesAreBadInput) {
  // yaml-cpp keeps the first of two equal keys and drops the second without a word.
  std::string s = shipped("scenarios/demo.yaml");
  s += "duration: 5\nduration: 6\n";
  write("twice.yaml", s);
  expect_bad_input("run twice.yaml", {"twice.yaml:", "'duration'", "each key once"});
  write("alias.yaml", "name: &n x\ndescription: *n\n");
  expect_bad_input("run alias.yaml", {"alias.yaml:2:", "aliases"});
}

// A layer of 100000 x 100000 doubles (80 GB) was allocated before the numbers were read:
// "error: std::bad_alloc", exit 1.
TEST_F(ExitCodes, SannFileDeclaringAHugeLayerIsBadInput) {
  ASSERT_EQ(run("make-reaching-data --out data --people 1 --movements 2", dir_).code, 0);
  write("huge.sann",
        "tandem-sann 1\npast_points 3\nfuture_points 10\nsample_period 0.0333\nposition_scale 0.1\n"
        "tandem-mlp 1\nlayers 1\ndense 100000 100000\n0 0 0\nend\n");
  expect_bad_input("eval-prediction data --model huge.sann --settings 20+10",
                   {"huge.sann:8:", "[1, 4096]"});
  // Within the width limit but far more numbers announced than the file holds.
  write("short.sann",
        "tandem-sann 1\npast_points 3\nfuture_points 10\nsample_period 0.0333\nposition_scale 0.1\n"
        "tandem-mlp 1\nlayers 2\ndense 4096 9\n0 0 0\n");
  expect_bad_input("eval-prediction data --model short.sann --settings 20+10",
                   {"short.sann:8:", "weights and biases follow"});
}

// A dataset.json whose seed is not a number threw nlohmann's type_error: exit 1.
TEST_F(ExitCodes, DatasetJsonOfTheWrongTypeIsBadInput) {
  ASSERT_EQ(run("make-reaching-data --out data --people 1 --movements 2", dir_).code, 0);
  std::ofstream(dir_ / "data" / "dataset.json", std::ios::trunc)
      << "{\"format\": \"tandem-reaching-data 1\", \"seed\": \"one\"}\n";
  expect_bad_input("eval-prediction data --settings 20+0", {"dataset.json", "'seed'", "non-negative integer"});
}

// Durations the MILP cannot hold (its big-M is the sum of all durations): with place_faceplate
// at 1e17 s the shipped elevator panel came back infeasible from CBC, and `schedule` printed
// "no schedule found" and exited 1 (checked by solving that model directly).
TEST_F(ExitCodes, TaskDurationsBeyondTheSolversRangeAreBadInput) {
  std::string m = shipped("scenarios/tasks/elevator-panel.yaml");
  for (const char* from : {"operator: {duration: 10, job_quality: 0.2", "robot: {duration: 12, production_quality"}) {
    std::string to = from;
    to.replace(to.find("duration: ") + 10, 2, "1e17");
    ASSERT_NE(m.find(from), std::string::npos) << from;
    m.replace(m.find(from), std::string(from).size(), to);
  }
  write("slow.yaml", m);
  expect_bad_input("schedule slow.yaml",
                   {"slow.yaml:37:", "tasks[1].by.operator.duration", "at most 1e+06 s"});
}

// The fits' own checks know an index or a count, not the file: a psi <= 0 was reported as
// "psi log: key 'psi[3]'" and a log without samples as "identify_tool: key 'samples'".
TEST_F(ExitCodes, LogProblemsNameTheLogFileAndLine) {
  write("psi.csv", "t,psi\n0,0.01\n0.001,0.02\n0.002,-0.5\n0.003,0.01\n");
  expect_bad_input("tune-threshold psi.csv", {"psi.csv:4:", "'psi'", "> 0"});
  write("empty.csv", "t,psi\n0,0\n0.001,0\n");  // leading zeros are dropped: nothing is left
  expect_bad_input("tune-threshold empty.csv", {"empty.csv:", "at least one psi sample"});
  expect_bad_input("tune-threshold psi.csv --period 0", {"--period", "> 0 s"});
  write("id.csv", "t,fx,fy,fz,tx,ty,tz,ax,ay,az,alphax,alphay,alphaz,wx,wy,wz,gx,gy,gz\n");
  expect_bad_input("identify-tool id.csv", {"id.csv", "at least 3 samples"});
}

}  // namespace tandem::exit_code_test
