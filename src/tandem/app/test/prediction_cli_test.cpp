// End-to-end tests of make-reaching-data, train-predictor and eval-prediction (the real binary).
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/app/test/cli_fixture.hpp"

namespace {

namespace fs = std::filesystem;

using Result = ::tandem::test::CliResult;
Result tandem(const std::string& args, const fs::path& cwd) {
  return ::tandem::test::run_tandem(args, cwd);
}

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
  // The S-ANN alone, offline and adapted, over all movements and over each person's later half.
  const auto& err = ev["sann_prediction_error"];
  for (const char* k : {"offline_rmse_m", "adapted_rmse_m", "offline_later_half_rmse_m",
                        "adapted_later_half_rmse_m", "hindsight_later_half_rmse_m"}) {
    EXPECT_GT(err[k].get<double>(), 0.0) << k;
    EXPECT_LT(err[k].get<double>(), 1.0) << k;
  }
  EXPECT_EQ(err["adaptation_timing"], "between movements");
  for (const char* k : {"homed_to_ignore", "homed_to_ignore_object", "receded_to_ignore"})
    EXPECT_TRUE(ev["settings"][0].contains(k)) << k;
  const fs::path folder = ev["folder"].get<std::string>();
  EXPECT_TRUE(fs::exists(dir_ / folder / "summary.json"));
  EXPECT_TRUE(fs::exists(dir_ / folder / "decisions.csv"));
  EXPECT_TRUE(fs::exists(dir_ / folder / "accuracy_vs_decision_time.svg"));

  // Decision time after the true onset and after the detected onset (speed above the start
  // threshold): recomputed from the per-decision rows; each detected-onset time is the
  // observed points' span, (observed − 1) tracker periods, up to stamp jitter.
  std::ifstream csv(dir_ / folder / "decisions.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> head;
  {
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  }
  auto col = [&](const std::string& n) {
    const auto it = std::find(head.begin(), head.end(), n);
    EXPECT_NE(it, head.end()) << n;
    return static_cast<std::size_t>(it - head.begin());
  };
  col("home_rms");
  col("homed");
  const std::size_t c_set = col("setting"), c_mv = col("movement"), c_int = col("intention"),
                    c_dec = col("decision_time"), c_det = col("detected_onset_time"),
                    c_start = col("t_start"), c_obs = col("observed"),
                    c_a = col("decision_after_onset"), c_b = col("decision_after_detected_onset");
  std::map<std::string, std::array<double, 3>> sums;  // after true, after detected, count
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
    ASSERT_EQ(c.size(), head.size()) << line;
    if (std::stoi(c[c_mv]) < 0 || c[c_int] == "none") continue;
    const double dec = std::stod(c[c_dec]), det = std::stod(c[c_det]),
                 start = std::stod(c[c_start]);
    EXPECT_NEAR(std::stod(c[c_a]), dec - start, 1e-6);
    EXPECT_NEAR(std::stod(c[c_b]), dec - det, 1e-6);
    EXPECT_NEAR(dec - det, (std::stoi(c[c_obs]) - 1) / 30.0, 0.015) << line;
    auto& sm = sums[c[c_set]];
    sm[0] += dec - start;
    sm[1] += dec - det;
    sm[2] += 1;
  }
  for (const auto& s : ev["settings"]) {
    const auto& sm = sums[s["setting"].get<std::string>()];
    ASSERT_EQ(sm[2], s["decided"].get<double>());
    ASSERT_GT(sm[2], 0);
    EXPECT_NEAR(s["mean_decision_time_after_onset_s"].get<double>(), sm[0] / sm[2], 1e-6);
    EXPECT_NEAR(s["mean_decision_time_after_detected_onset_s"].get<double>(), sm[1] / sm[2], 1e-6);
    EXPECT_NEAR(s["mean_detection_delay_s"].get<double>(), (sm[0] - sm[1]) / sm[2], 1e-6);
    EXPECT_GT(s["mean_detection_delay_s"].get<double>(), 0.0);  // the threshold lags the onset
  }
  r = tandem("eval-prediction data --model model.sann --settings 20+10", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("t det [s]"), std::string::npos) << r.out;
  // The receding rule only ever turns "other object" into "ignore": switched off, nothing is
  // turned, and more (or as many) movements pause the robot.
  r = tandem(
      "eval-prediction data --model model.sann --settings 20+10 --receding-rule false --json",
      dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto off = nlohmann::json::parse(r.out)["settings"][0];
  const auto& on = ev["settings"][0];
  EXPECT_EQ(off["receded_to_ignore"].get<long>(), 0);
  EXPECT_EQ(off["false_alarms"].get<long>(), on["false_alarms"].get<long>() +
                                                 on["receded_to_ignore"].get<long>() -
                                                 on["receded_to_ignore_object"].get<long>());
  EXPECT_EQ(off["misses"], on["misses"]);
  // The home rule off: nothing homed, and the thesis's adaptation timing on request.
  r = tandem(
      "eval-prediction data --model model.sann --settings 20+10 --home-rule false "
      "--adapt-during-movements --home-threshold 0.05 --json",
      dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto plain = nlohmann::json::parse(r.out);
  EXPECT_EQ(plain["settings"][0]["homed_to_ignore"].get<long>(), 0);
  EXPECT_EQ(plain["sann_prediction_error"]["adaptation_timing"], "during movements");
  EXPECT_EQ(plain["settings"][0]["misses"], on["misses"]);  // the rule cannot cause misses
  EXPECT_EQ(tandem("eval-prediction data --model model.sann --home-threshold 0", dir_).code, 2);
  EXPECT_EQ(off["unsafe_continues"].get<long>() + on["receded_to_ignore_object"].get<long>(),
            on["unsafe_continues"].get<long>());
}

TEST_F(PredictionCli, BadInputExitsWithTwo) {
  ASSERT_EQ(tandem("make-reaching-data --out data --people 1 --movements 4", dir_).code, 0);
  EXPECT_EQ(tandem("make-reaching-data --people 0", dir_).code, 2);
  EXPECT_EQ(tandem("make-reaching-data --out d2 --tempo 3", dir_).code, 2);
  EXPECT_EQ(tandem("make-reaching-data --out d2 --curvature 4", dir_).code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "d2"));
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
