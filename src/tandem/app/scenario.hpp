#pragma once
/// A runnable experiment (scenarios/*.yaml): which robot and tool, the cell's parameters,
/// what the robot does and what the simulated operator does, and the checks a run must pass.
/// Loading validates everything (unknown keys, types, ranges) before anything is run or written.

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "tandem/app/cell_assembly_scenario.hpp"
#include "tandem/app/coaching_scenario.hpp"
#include "tandem/app/guiding_task.hpp"
#include "tandem/app/painting_path.hpp"
#include "tandem/app/prediction_loop_scenario.hpp"
#include "tandem/app/reference_trajectory.hpp"
#include "tandem/app/safety_scenario.hpp"
#include "tandem/interaction/walkthrough.hpp"
#include "tandem/motion/joint_playback.hpp"
#include "tandem/runtime/cell_runtime_params.hpp"
#include "tandem/scheduling/line_simulation.hpp"
#include "tandem/scheduling/task_model.hpp"
#include "tandem/sim/cell.hpp"
#include "tandem/sim/operator_hand.hpp"
#include "tandem/sim/piecewise_linear.hpp"

namespace tandem::app {

/// Pass/fail limits of a run; a run whose metrics exceed them exits with code 1.
struct ScenarioChecks {
  double max_tcp_error_mm = 5.0;      ///< cartesian_tracking: largest TCP error against the reference
  double min_real_time_factor = 0.0;  ///< 0: not checked (speed depends on the machine)
  double max_playback_error_mm = 1.0;        ///< walkthrough: RMS distance of the played-back TCP path from the taught one
  double max_residual_force_rms = 1.0;       ///< walkthrough: contact estimate while nobody touches, N
  double max_residual_force_peak = 3.0;      ///< N
  double max_oscillation_time = 0.0;         ///< guiding: s an oscillation episode may last (0: not checked)

  template <class V>
  void visit(V& v) {
    v("max_tcp_error_mm", max_tcp_error_mm, Range::positive(), "mm");
    v("min_real_time_factor", min_real_time_factor, Range::non_negative());
    v("max_playback_error_mm", max_playback_error_mm, Range::positive(), "mm");
    v("max_residual_force_rms", max_residual_force_rms, Range::positive(), "N");
    v("max_residual_force_peak", max_residual_force_peak, Range::positive(), "N");
    v("max_oscillation_time", max_oscillation_time, Range::non_negative(), "s");
  }
};

/// Tool identification (type: tool_excitation): an excitation motion of the wrist and arm, the
/// F/T readings and estimated sensor motion logged, the inertial parameters fitted.
struct ExcitationScenario {
  double duration = 10.0;         ///< s
  double amplitude_scale = 1.0;   ///< times the default joint amplitudes (0.3 rad arm, 1.0 rad wrist)
  double max_mass_error_percent = 2.0;
  double max_com_error_mm = 5.0;
  interaction::ContactSensingParams sensing;

  template <class V>
  void visit(V& v) {
    v("duration", duration, Range::closed(1.0, 600.0), "s");
    v("amplitude_scale", amplitude_scale, Range::closed(0.05, 2.0));
    v("max_mass_error_percent", max_mass_error_percent, Range::positive(), "%");
    v("max_com_error_mm", max_com_error_mm, Range::positive(), "mm");
    v.section("sensing", sensing);
  }
};

/// Walk-through programming (type: walkthrough): teach by guiding, pause and re-zero, play back.
struct WalkthroughScenario {
  PaintingParams painting;
  interaction::WalkthroughParams controller;
  motion::PlaybackParams playback;
  double pause_time = 1.0;  ///< s at rest between teaching and playback (re-zeroing happens here)

  WalkthroughScenario() {
    // Painting guidance moves the gun in translation; its orientation stays square to the panel.
    controller.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
  }
  template <class V>
  void visit(V& v) {
    v.section("painting", painting);
    v.section("controller", controller);
    v.section("playback", playback);
    v("pause_time", pause_time, Range::closed(0.2, 60.0), "s");
  }
};

/// Free guiding by a simulated operator with the ch. 3 stability adaptation (type: guiding):
/// the operator does a task (push, brushing, laser_tracking) with an arm that stiffens and
/// relaxes; `duration` is the run length (push) or the time limit (paced tasks).
struct GuidingScenario {
  GuidingTaskParams task;
  interaction::WalkthroughParams controller;
  /// RMS of the TCP velocity above 5 Hz that counts as oscillating (m/s). Guiding itself leaves
  /// 2-6 mm/s there (hand tremor-free, but the coupled hand-robot mass rings a little).
  double oscillation_level = 0.03;

  template <class V>
  void visit(V& v) {
    v.section("task", task);
    v.section("controller", controller);
    v("oscillation_level", oscillation_level, Range::closed(0.001, 1.0), "m/s");
  }
};

/// Simulated production cycles with the two-layer scheduler (type: scheduling, thesis ch. 7):
/// the task model, how many cycles, and how the people and robots on the line behave.
struct SchedulingScenario {
  std::string tasks;           ///< task model file: relative to the scenario's folder, or absolute
  int cycles = 50;             ///< cycles per method (the same random draws for every method)
  int replan_max_nodes = 200;  ///< branch-and-bound nodes per layer-1 re-plan (bounded work)
  scheduling::LineSimParams line;

  template <class V>
  void visit(V& v) {
    v("tasks", tasks);
    v("cycles", cycles, Range::closed(1, 100000));
    v("replan_max_nodes", replan_max_nodes, Range::closed(1, 1e7));
    v.section("line", line);
  }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string type = "cartesian_tracking";  ///< cartesian_tracking, walkthrough, tool_excitation, guiding or scheduling
  double duration = 20.0;           ///< s
  std::string robot = "ur5";        ///< name in models/robots or a file path
  std::string tool = "spray_gun";   ///< name in models/tools, a path, or "none"
  double controller_rate = 1000.0;  ///< Hz
  double record_rate = 500.0;       ///< Hz, rows of the CSV log
  sim::CellParams cell;
  runtime::CellRuntimeParams runtime;  ///< cell.runtime: executor, RSI link, fake RSI controller
  LissajousParams trajectory;          ///< cartesian_tracking
  WalkthroughScenario walkthrough;     ///< walkthrough
  ExcitationScenario excitation;       ///< tool_excitation
  GuidingScenario guiding;             ///< guiding
  SchedulingScenario scheduling;       ///< scheduling (seeds: cell.seed + cycle)
  CoachingScenario coaching;           ///< coaching (thesis ch. 4)
  SafetyScenario safety;               ///< safety (thesis ch. 6; seeds: cell.seed + person)
  PredictionLoopScenario prediction_loop;           ///< prediction_loop (with `safety`; issue 18)
  CellAssemblyScenario cell_assembly;               ///< cell_assembly (with `safety`; issue 18)
  std::optional<scheduling::TaskModel> task_model;  ///< scheduling, cell_assembly: loaded and validated
  bool operator_enabled = false;
  sim::HandBehaviour operator_behaviour;
  /// Hand-intent offset from the reference handle point over time (world frame, m).
  sim::PiecewiseLinear3 operator_push;
  ScenarioChecks checks;

  std::filesystem::path source_file;
  model::RobotDescription robot_description;
  std::optional<model::ToolDescription> tool_description;

  /// The configuration as resolved (every value, defaults included), for the run folder.
  YAML::Node resolved() const;
};

/// Loads and validates a scenario file; throws ConfigError naming file, key, value, allowed.
Scenario load_scenario(const std::filesystem::path& path);

}  // namespace tandem::app
