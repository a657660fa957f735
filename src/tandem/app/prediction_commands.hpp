#pragma once
/// The reaching-prediction commands (thesis ch. 5; docs/prediction.md):
///   tandem make-reaching-data  simulated reaching sessions → a dataset folder
///   tandem train-predictor     S-ANN training on a dataset → a model file
///   tandem eval-prediction     Alg. 2 on a dataset for several observed + predicted settings
/// Dataset folder: dataset.json (seed, scene, robot path), people.csv, movements.csv, frames.csv.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tandem/prediction/intention_predictor.hpp"
#include "tandem/prediction/robot_trajectory.hpp"
#include "tandem/sim/reaching_human.hpp"

namespace tandem::app {

struct ReachingDataOptions {
  std::filesystem::path out = "reaching-data";
  std::uint64_t seed = 1;
  int people = 10;
  int movements = 60;      ///< per person
  double tempo = 1.0;      ///< sim::ReachingSceneParams::tempo: > 1 a slower population
  double curvature = 1.0;  ///< sim::ReachingSceneParams::curvature_scale: > 1 more curved paths
};

/// A loaded dataset: one session (and robot path) per person.
struct ReachingDataset {
  std::uint64_t seed = 0;
  std::vector<sim::ReachingSession> sessions;
  std::vector<prediction::EllipsePathParams> robot;  ///< per person
};

/// Simulates and writes a dataset; returns its summary (counts per target kind).
nlohmann::json make_reaching_data(const ReachingDataOptions& o);
/// Reads a dataset folder; throws ConfigError naming the file, line and column on bad data.
ReachingDataset load_reaching_data(const std::filesystem::path& dir);

struct TrainPredictorOptions {
  std::filesystem::path data;
  std::filesystem::path out = "predictor.sann";
  prediction::SannTrainParams train;
};
/// Trains the S-ANN on the movements of a dataset (tracker positions, split at dropouts) and
/// writes the model file; returns the training summary.
nlohmann::json train_predictor(const TrainPredictorOptions& o);
/// Reads a model file (throws ConfigError).
prediction::SannModel load_predictor(const std::filesystem::path& file);

/// One observed + predicted setting of Alg. 2.
struct PredictionSetting {
  int observed = 20;
  int predicted = 10;
  std::string name() const;
};
/// Parses "30+0,20+10,15+10"; throws ConfigError.
std::vector<PredictionSetting> parse_settings(const std::string& text);

struct EvalPredictionOptions {
  std::filesystem::path data;
  std::filesystem::path model;  ///< needed when a setting predicts points
  std::string settings = "30+0,25+5,20+10,20+0,15+10,12+10,10+10";
  std::filesystem::path runs_root = "runs";
  prediction::IntentionParams params;  ///< observed/predicted are set per setting
};
/// Runs Alg. 2 on every person of the dataset for each setting; writes a run folder with
/// summary.json, decisions.csv and the plots; returns the summary.
nlohmann::json eval_prediction(const EvalPredictionOptions& o);

/// Adds the three subcommands to `cli`. After parsing, run_prediction_command() runs the one
/// that was chosen and returns its exit code, or nullopt if none of them was chosen.
void add_prediction_commands(CLI::App& cli);
std::optional<int> run_prediction_command();

}  // namespace tandem::app
