#pragma once
/// `tandem study oscillations`: the simulated user study of thesis sec. 3.5.1-3.5.2 and the
/// method comparison of sec. 3.5.3, in the cell.
///
///  1. Threshold: ε tuned by sec. 3.3.3 (α = 0.9999) on a 60 s relaxed guiding log with the
///     study's admittance (three translational DOFs), as a user would tune it.
///  2. Population: `operators` simulated people (operator_population.hpp).
///  3. Laser tracking (scenarios/oscillation-laser.yaml) in control modes 1-3 of the thesis:
///     1 passive adaptation with the tuned ε; 2 the same with ε under-estimated (ε/2, as the
///     thesis's KUKA setup, 0.2 → 0.1); 3 no adaptation, fixed high parameters M = 8 kg,
///     D = 32 N·s/m (thesis sec. 3.5.1). Brushing (scenarios/oscillation-brushing.yaml) in
///     modes 1 and 3, as in the thesis.
///  4. Per run: completion time, velocity zero crossings, force RMS, tracking-error RMS (laser),
///     adaptations, largest inertia, lowest tank energy, faults. Two-way ANOVA (mode ×
///     operator, one run per cell) per measure: the p-values of thesis tables 3.2 and 3.4.
///  5. Comparison on one operator (scenarios/oscillation-push.yaml): none, passive,
///     vibration_index, fft_index.
/// Writes runs/study-oscillations-<time>/: study.csv (every run), anova.csv, comparison.csv,
/// summary.json, boxplots_laser.svg, boxplots_brushing.svg, comparison.svg, report.html.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/app/guiding_runner.hpp"

namespace tandem::app {

struct StudyOptions {
  int operators = 30;
  int seed = 1;
  std::filesystem::path runs_root = "runs";
  bool progress = true;
};

struct StudyRun {
  int op = 0;
  std::string task;  ///< laser_tracking or brushing
  int mode = 0;      ///< 1, 2, 3
  GuidingMetrics metrics;
};

struct StudyResult {
  double threshold = 0;  ///< ε tuned (mode 1)
  std::vector<StudyRun> runs;
  std::filesystem::path folder;
  std::string table;     ///< the terminal report
  nlohmann::json summary;
};

/// Runs the study and writes its folder. Throws ConfigError for bad options or scenario files.
StudyResult run_oscillation_study(const StudyOptions& options);

}  // namespace tandem::app
