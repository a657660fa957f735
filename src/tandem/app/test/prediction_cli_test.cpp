// End-to-end tests of make-reaching-data, train-predictor and eval-prediction (the real binary).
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

class PredictionCli : public ::tandem::test::CliFixture {};

TEST_F(PredictionCli, EveryCommandHasHelp) {
  for (const char* c : {"make-reaching-data", "train-predictor", "eval-prediction"}) {
    const Result r = tandem(std::string(c) + " --help", dir_);
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << c;
  }
}

TEST_F(PredictionCli, DataTrainEvalRoundTrip) {
  Result r = tandem("make-reaching-data --out data --seed 3 --people 2 --movements 8 --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto made = nlohmann::json::parse(r.out);
  EXPECT_EQ(made["movements"], 16);
  EXPECT_EQ(made["robot"].get<int>() + made["object"].get<int>() + made["home"].get<int>(), 16);
  for (const char* f : {"dataset.json", "people.csv", "movements.csv", "frames.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "data" / f)) << f;

  r = tandem("train-predictor data --out model.sann --hidden 8 --epochs 2 --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto trained = nlohmann::json::parse(r.out);
  EXPECT_GT(trained["train_samples"].get<int>(), 10);
  std::ifstream m(dir_ / "model.sann");
  std::string first;
  std::getline(m, first);
  EXPECT_EQ(first, "tandem-sann 1");

  r = tandem("eval-prediction data --model model.sann --settings 20+10,12+0 --out runs --json",
             dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto ev = nlohmann::json::parse(r.out);
  ASSERT_EQ(ev["settings"].size(), 2u);
  for (const auto& s : ev["settings"]) {
    EXPECT_EQ(s["movements"], 16);
    EXPECT_GE(s["accuracy"].get<double>(), 0.0);
    EXPECT_LE(s["accuracy"].get<double>(), 1.0);
    EXPECT_LE(s["correct"].get<int>(), s["decided"].get<int>());
  }
  const fs::path folder = ev["folder"].get<std::string>();
  EXPECT_TRUE(fs::exists(dir_ / folder / "summary.json"));
  EXPECT_TRUE(fs::exists(dir_ / folder / "decisions.csv"));
  EXPECT_TRUE(fs::exists(dir_ / folder / "accuracy_vs_decision_time.svg"));
}

TEST_F(PredictionCli, BadInputExitsWithTwo) {
  ASSERT_EQ(tandem("make-reaching-data --out data --people 1 --movements 4", dir_).code, 0);
  EXPECT_EQ(tandem("make-reaching-data --people 0", dir_).code, 2);
  EXPECT_EQ(tandem("eval-prediction data --settings 20+10", dir_).code, 2);  // no model
  Result r = tandem("eval-prediction data --settings 20-10", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("20-10"), std::string::npos) << r.err;
  EXPECT_EQ(tandem("eval-prediction nowhere --settings 20+0", dir_).code, 2);
  std::ofstream(dir_ / "bad.sann") << "tandem-sann 1\npast_points 3\n";
  r = tandem("eval-prediction data --model bad.sann", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.sann"), std::string::npos) << r.err;
  std::ofstream(dir_ / "data" / "frames.csv", std::ios::app) << "0,1,2\n";  // short row
  r = tandem("eval-prediction data --settings 20+0", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("frames.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "runs")) << "bad input must write nothing";
}

TEST_F(PredictionCli, InvalidParametersExitWithTwoAndWriteNothing) {
  ASSERT_EQ(tandem("make-reaching-data --out data --people 1 --movements 4", dir_).code, 0);
  // Stop speed above start speed: rejected by the predictor's validation, which must run
  // before the run folder is created.
  const Result r =
      tandem("eval-prediction data --settings 20+0 --stop-speed 0.3 --start-speed 0.2", dir_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("stop_speed"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

}  // namespace
