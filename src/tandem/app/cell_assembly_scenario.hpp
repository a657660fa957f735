#pragma once
/// Parameters of a `type: cell_assembly` scenario (issue 18, docs/cell-assembly.md): the ROSSINI
/// cell of thesis ch. 7 in one run. The robot's path is taught by walk-through (`teaching`: a
/// walkthrough scenario file), the taught path is corrected once by coaching (`correction`: a
/// coaching scenario file, its demonstration replaced by the taught path), then `cycles`
/// production cycles of a reduced task model (`tasks`) run beside a live person, with layer 1
/// (budgeted re-plans on the worker lane) and layer 2 (scheduling::Coordinator) live, the CBF
/// safety layer (the scenario's `safety:` section) and the prediction stage on.
///
/// The person's tasks are scripts of reaches (sim::LivePerson, on demand): each task names the
/// stations (points on the table) its hand goes to in turn, or `tool` for a hand-over at the
/// robot's gripper. A robot task is the robot running its path for the task's nominal time.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/app/prediction_stage.hpp"
#include "tandem/core/config.hpp"
#include "tandem/scheduling/replan.hpp"
#include "tandem/sim/live_person.hpp"

namespace tandem::app {

struct Scenario;

struct CellAssemblyScenario {
  std::string teaching;    ///< walkthrough scenario file (relative to this scenario's folder)
  std::string correction;  ///< coaching scenario file
  std::string tasks;       ///< task model file: one person and one robot (named as `robot`)
  int cycles = 10;         ///< production cycles per method
  /// Methods run on the same person (seed): static_plan, two_layer (layer 1 + 2 live).
  std::vector<std::string> methods{"static_plan", "two_layer"};
  sim::LivePersonParams person;  ///< on demand (forced); objects are the stations; seed per run
  /// The stations, in order (the person's objects): name and position (m, robot base frame).
  std::vector<std::pair<std::string, Vec3>> stations;
  /// Per task of the model (index), the person's script: station indices, -1 the tool. A task
  /// the person may do has one (checked at load).
  std::vector<std::vector<int>> scripts;
  PredictionStageParams prediction;
  scheduling::ReplanParams replan;
  double sample_period = 0.1;     ///< s, the fused hand sampled for OE-DTW
  /// When the person is idle with nothing of their own ready, the chance (drawn once per idle
  /// spell, seeded by cell.seed) that they take a ready robot task out of plan (LineSimParams'
  /// default); layer 1 re-plans then (two_layer).
  double out_of_plan_probability = 0.3;
  double person_leaves_at = -1.0;  ///< s of production time (< 0: never): the person stops working
  /// A cycle longer than this many times the planned makespan is given up (the run goes on).
  double max_cycle_factor = 6.0;

  CellAssemblyScenario() {
    // Segmentation and Alg. 2 on the fused hand without the S-ANN (none is trained for this
    // cell yet): the observed points only.
    prediction.intention.predicted_points = 0;
  }

  /// Loaded at load time (scenario.cpp), shared so that Scenario stays copyable.
  std::shared_ptr<const Scenario> teaching_scenario, correction_scenario;

  template <class V>
  void visit(V& v) {
    v("cycles", cycles, Range::closed(1, 1000));
    v.section("prediction", prediction);
    v.section("replan", replan);
    v("sample_period", sample_period, Range::closed(0.01, 1.0), "s");
    v("out_of_plan_probability", out_of_plan_probability, Range::closed(0.0, 1.0));
    v("person_leaves_at", person_leaves_at, Range::any(), "s");
    v("max_cycle_factor", max_cycle_factor, Range::closed(1.5, 100.0));
  }
};

/// Reads a `cell_assembly:` section but the files' contents (teaching, correction, tasks: names
/// only) and the scripts, which need the task model: read_cell_assembly_scripts().
void read_cell_assembly_scenario(const ConfigNode& node, CellAssemblyScenario& s);
/// The `scripts:` map (task name: [station or tool, ...]) against the task model's task names
/// and the stations; the task model file is named in messages about a task the person may do
/// without a script.
void read_cell_assembly_scripts(const ConfigNode& node, const std::vector<std::string>& task_names,
                                const std::vector<char>& person_can_do, const std::string& tasks_file,
                                CellAssemblyScenario& s);
YAML::Node cell_assembly_to_yaml(const CellAssemblyScenario& s,
                                 const std::vector<std::string>& task_names);

}  // namespace tandem::app
