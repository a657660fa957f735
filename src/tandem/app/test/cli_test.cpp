// End-to-end tests of the tandem binary: exit codes, messages, run folders, JSON output.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/app/test/cli_fixture.hpp"

namespace {

namespace fs = std::filesystem;

using Result = ::tandem::test::CliResult;
Result tandem(const std::string& args, const fs::path& cwd) { return ::tandem::test::run_tandem(args, cwd); }

class Cli : public ::tandem::test::CliFixture {
 protected:
  std::string demo_with(const std::string& from, const std::string& to) {
    std::ifstream in(std::string(TANDEM_DATA_DIR) + "/scenarios/demo.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  }
};

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST_F(Cli, TypoInKeyExits2WithOneLineAndNoRunFolder) {
  const auto f = write("typo.yaml", demo_with("duration: 20", "duraton: 20"));
  const Result r = tandem("run typo.yaml", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("duraton"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("typo.yaml:"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

TEST_F(Cli, OutOfRangeValueNamesKeyValueAndRange) {
  write("bad.yaml", demo_with("bandwidth_hz: 15", "bandwidth_hz: 500"));
  const Result r = tandem("run bad.yaml", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cell.servo.bandwidth_hz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'500'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(0, 200]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

TEST_F(Cli, UnknownRobotAndMissingFileAreBadInput) {
  write("robot.yaml", demo_with("robot: ur5", "robot: ur55"));
  const Result r = tandem("run robot.yaml", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot"), std::string::npos);
  EXPECT_NE(r.err.find("kuka_lwr4"), std::string::npos) << "lists the shipped robots: " << r.err;
  EXPECT_EQ(tandem("run nowhere.yaml", dir_).code, 2);
  EXPECT_EQ(tandem("run", dir_).code, 2);
  EXPECT_EQ(tandem("frobnicate", dir_).code, 2);
}

TEST_F(Cli, DemoJsonPrintsOneObjectAndWritesTheRunFolders) {
  const Result r = tandem("demo --json --duration 6 --out out", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.out), 1u);
  const auto all = nlohmann::json::parse(r.out);
  EXPECT_TRUE(all["passed"].get<bool>());
  ASSERT_TRUE(all["runs"].contains("walkthrough-painting"));
  const auto& w = all["runs"]["walkthrough-painting"]["metrics"];
  EXPECT_LE(w["residual_force_rms_dynamic"].get<double>(), 1.0);
  EXPECT_GT(w["residual_force_rms_static"].get<double>(), w["residual_force_rms_dynamic"].get<double>());
  // The whole cell (issue 18): taught, corrected, and both methods' cycles done.
  ASSERT_TRUE(all["runs"].contains("cell-assembly-short"));
  const auto& cell = all["runs"]["cell-assembly-short"];
  EXPECT_TRUE(cell["passed"].get<bool>());
  EXPECT_EQ(cell["metrics"]["two_layer_cycles_completed"].get<double>(), 2.0);
  const auto j = all["runs"]["demo"];
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_GT(j["metrics"]["real_time_factor"].get<double>(), 1.0);
  EXPECT_LT(j["metrics"]["tcp_error_max_mm"].get<double>(), 5.0);
  const fs::path folder = dir_ / j["run_folder"].get<std::string>();
  for (const char* f : {"config.yaml", "model.xml", "signals.csv", "summary.json", "report.html",
                        "cartesian_tracking.svg", "joint_tracking.svg", "ft_and_operator.svg"})
    EXPECT_TRUE(fs::exists(folder / f)) << f;
  EXPECT_EQ(folder.parent_path().filename(), "out");
  // summary.json holds the same metrics as stdout.
  std::ifstream in(folder / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["metrics"]["tcp_error_rms_mm"], j["metrics"]["tcp_error_rms_mm"]);
  // The resolved configuration records the override.
  std::ifstream cfg(folder / "config.yaml");
  std::stringstream ss;
  ss << cfg.rdbuf();
  EXPECT_NE(ss.str().find("duration: 6"), std::string::npos);
  // 500 Hz rows for 6 s plus the header.
  std::ifstream csv(folder / "signals.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t,ref_x,ref_y,ref_z", 0), 0u) << line;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3000u);
}

TEST_F(Cli, SameSeedGivesTheSameLogBitForBit) {
  auto csv_of = [&](const std::string& args) {
    write("short.yaml", demo_with("duration: 20", "duration: 5"));
    const Result r = tandem("run short.yaml --json " + args, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    std::ifstream in(dir_ / j["run_folder"].get<std::string>() / "signals.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string a = csv_of("--seed 3 --out a"), b = csv_of("--seed 3 --out b"),
                    c = csv_of("--seed 4 --out c");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST_F(Cli, FailedCheckExits1) {
  write("strict.yaml", demo_with("max_tcp_error_mm: 5.0", "max_tcp_error_mm: 0.001"));
  const Result r = tandem("run strict.yaml --duration 5", dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("check failed"), std::string::npos) << r.out;
}

TEST_F(Cli, ModelsListsRobotsAndTools) {
  const Result r = tandem("models --json", dir_);
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robots"].size(), 5u);
  EXPECT_GE(j["tools"].size(), 4u);
  EXPECT_NE(tandem("models", dir_).out.find("kuka_lwr4"), std::string::npos);
}

TEST_F(Cli, IdentifyToolFitsALoggedExcitation) {
  // A short excitation run writes the log; identify-tool fits it again from the file.
  std::ifstream in(std::string(TANDEM_DATA_DIR) + "/scenarios/tool-excitation.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  write("exc.yaml", ss.str());
  const Result run = tandem("run exc.yaml --json --out out", dir_);
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_LT(j["metrics"]["mass_error_percent"].get<double>(), 2.0);
  EXPECT_LT(j["metrics"]["com_error_mm"].get<double>(), 5.0);
  const std::string log = (dir_ / j["run_folder"].get<std::string>() / "identification.csv").string();
  const Result fit = tandem("identify-tool --json '" + log + "'", dir_);
  ASSERT_EQ(fit.code, 0) << fit.err;
  const auto f = nlohmann::json::parse(fit.out);
  EXPECT_NEAR(f["metrics"]["mass_kg"].get<double>(), j["metrics"]["mass_kg"].get<double>(), 1e-9);
  write("bad.csv", "t,fx\n0,1\n");
  const Result bad = tandem("identify-tool bad.csv", dir_);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.csv"), std::string::npos);
}

TEST_F(Cli, TuneThresholdRecoversTheLogNormalQuantile) {
  std::mt19937 rng(5);
  std::lognormal_distribution<double> ln(-2.0, 0.5);
  {
    std::ofstream f(dir_ / "psi.csv");
    f << "t,psi\n";
    for (int k = 0; k < 60000; ++k) f << 0.001 * k << "," << ln(rng) << "\n";
  }
  const Result r = tandem("tune-threshold psi.csv --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // exp(mu + sigma * Phi^-1(0.9999)), Phi^-1(0.9999) = 3.7190164854557
  const double truth = std::exp(-2.0 + 0.5 * 3.7190164854557);
  EXPECT_NEAR(j["metrics"]["threshold"].get<double>(), truth, 0.02 * truth);
  EXPECT_NEAR(j["metrics"]["sample_period_s"].get<double>(), 0.001, 1e-9);
  EXPECT_TRUE(fs::exists(dir_ / "psi.threshold.svg"));
  write("bad.csv", "t,psi\n0,0.1\n0.001,-1\n");
  EXPECT_EQ(tandem("tune-threshold bad.csv", dir_).code, 2);
}

TEST_F(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"--help", "demo --help", "run --help", "models --help", "identify-tool --help",
                          "tune-threshold --help", "study --help", "study oscillations --help", "schedule --help"}) {
    const Result r = tandem(cmd, dir_);
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd << ": " << r.out;
  }
}

}  // namespace

namespace {

// The simulated user study end to end on a small population: a table with p-values in [0, 1]
// for both tasks, the tuned threshold, and the plots and CSVs in the run folder.
TEST_F(Cli, StudyOscillationsWritesTablesAndPlots) {
  const Result r = tandem("study oscillations --operators 3 --json --out runs", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["threshold"].get<double>(), 0.0);
  for (const char* task : {"laser_tracking", "brushing"})
    for (const auto& [measure, v] : j["anova"][task].items()) {
      const double p = v["p_mode"].get<double>(), q = v["p_operators"].get<double>();
      EXPECT_TRUE(p >= 0.0 && p <= 1.0) << task << " " << measure;
      EXPECT_TRUE(q >= 0.0 && q <= 1.0) << task << " " << measure;
    }
  EXPECT_LT(j["comparison"]["passive"]["force_rms"].get<double>(), j["comparison"]["none"]["force_rms"].get<double>());
  const fs::path folder = j["run_folder"].get<std::string>();
  for (const char* f : {"study.csv", "anova.csv", "comparison.csv", "boxplots_laser.svg", "boxplots_brushing.svg",
                        "comparison.svg", "report.html", "summary.json"})
    EXPECT_TRUE(fs::exists(dir_ / folder / f)) << f;
  EXPECT_EQ(tandem("study oscillations --operators 1", dir_).code, 2);  // below the minimum
}

}  // namespace

namespace {

// `tandem run` on a scheduling scenario: the three methods' metrics and the run folder; a
// scenario whose task model has a precedence cycle is an input error (exit 2) naming the tasks.
TEST_F(Cli, RunSchedulingScenarioComparesTheThreeMethods) {
  const Result r = tandem(std::string("run '") + TANDEM_DATA_DIR + "/scenarios/scheduling-counterweight-line.yaml' --json --out runs", dir_);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"static_robot_idle_s", "two_layer_robot_idle_s", "greedy_robot_idle_s", "plan_cycle_time_s"})
    EXPECT_GT(j["metrics"][k].get<double>(), 0.0) << k;
  EXPECT_EQ(j["metrics"]["plan_proven_optimal"].get<double>(), 1.0);
  const fs::path folder = dir_ / j["run_folder"].get<std::string>();
  for (const char* f : {"cycles.csv", "gantt.svg", "gantt-two-layer-cycle1.svg", "idle.svg", "report.html"})
    EXPECT_TRUE(fs::exists(folder / f)) << f;

  write("cyclic.yaml", R"(name: cyclic
workers:
  - {name: person, kind: human}
tasks:
  - {name: a, after: [b], by: {person: {duration: 3}}}
  - {name: b, after: [a], by: {person: {duration: 3}}}
)");
  write("s.yaml", "name: s\ntype: scheduling\nscheduling: {tasks: cyclic.yaml, cycles: 2}\n");
  const Result bad = tandem("run s.yaml --out runs2", dir_);
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.err.find("cycle"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "runs2"));
}

}  // namespace
