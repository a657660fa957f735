#pragma once
/// Parameters of a `type: prediction_loop` scenario (issue 18, docs/prediction-closed-loop.md):
/// the UR5 runs the safety scenarios' pick-and-place path beside a live person (sim::LivePerson)
/// who reaches for objects on the table, some by the robot's path, and for the robot's tool;
/// the safety layer (the `safety:` section, SafetyScenario) and the prediction stage act
/// together. Every configuration runs on the same people (seeds cell.seed … + people − 1):
///  - cbf: the CBF QP only (no prediction);
///  - cbf+prediction: the CBF QP, and the path rate limited by the reaction policy;
///  - prediction: the reaction policy only (the QP without barrier rows, method "none").

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/app/prediction_stage.hpp"
#include "tandem/core/config.hpp"
#include "tandem/sim/live_person.hpp"

namespace tandem::app {

struct PredictionLoopScenario {
  sim::LivePersonParams person;  ///< person.seed is replaced per run
  PredictionStageParams prediction;
  /// From cbf, cbf+prediction, prediction (each once; `tandem run --configs` overrides).
  std::vector<std::string> configurations{"cbf", "cbf+prediction", "prediction"};
  int people = 5;        ///< seeded runs per configuration
  int tuned_people = 3;  ///< the first ones were used to tune; the others are held out
  /// m: an object this close to the nominal tip path is on the robot's future path (its
  /// reaches, and those for the tool, should stop the robot; the others should not).
  double near_path = 0.15;
  double stopped_speed = 0.01;  ///< m/s: the tip is stopped below this
  // The S-ANN, trained before the runs on simulated reaching people at this cell
  // (sim::simulate_reaching against the nominal path; seeds train_seed…, not the run's people).
  int train_people = 8;
  int train_movements = 40;
  int train_seed = 1000;
  int hidden = 32;  ///< hidden units
  int epochs = 60;

  template <class V>
  void visit(V& v) {
    v.section("person", person);
    v.section("prediction", prediction);
    v("people", people, Range::closed(1, 1000));
    v("tuned_people", tuned_people, Range::closed(0, 1000));
    v("near_path", near_path, Range::closed(0.0, 1.0), "m");
    v("stopped_speed", stopped_speed, Range::positive(), "m/s");
    v("train_people", train_people, Range::closed(1, 200));
    v("train_movements", train_movements, Range::closed(5, 1000));
    v("train_seed", train_seed, Range::non_negative());
    v("hidden", hidden, Range::closed(2, 512));
    v("epochs", epochs, Range::closed(1, 10000));
  }
};

/// The configuration names, in order.
const std::vector<std::string>& prediction_loop_configurations();
/// Parses "cbf,prediction" (names from prediction_loop_configurations(), each once); throws
/// ConfigError naming `what` otherwise.
std::vector<std::string> parse_configurations(const std::string& text, const std::string& what);

/// Reads a `prediction_loop:` section (the lists person.objects, person.script and
/// configurations beside the fields).
void read_prediction_loop_scenario(const ConfigNode& node, PredictionLoopScenario& s);
YAML::Node prediction_loop_to_yaml(const PredictionLoopScenario& s);

}  // namespace tandem::app
