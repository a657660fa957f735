#pragma once
/// Seeded populations of simulated operators for the ch. 3 user study (thesis sec. 3.5.1-3.5.2):
/// each operator has their own relaxed and co-contracted arm stiffness, arm damping, pace and
/// patience, drawn from literature-typical ranges (DESIGN.md §8: relaxed a few hundred N/m,
/// co-contracted several thousand; damping tens of N·s/m). The same operator is used for every
/// control mode, so mode and operator effects can be separated (two-way ANOVA).

#include <vector>

#include "tandem/app/scenario.hpp"

namespace tandem::app {

struct SimulatedOperator {
  int id = 0;
  double relaxed_stiffness = 600;   ///< N/m
  double firm_stiffness = 8000;     ///< N/m: the firm grip of the fast approach (laser task)
  double mid_task_stiffness = 0;    ///< N/m: a stiffening while tracking (0: none)
  double mid_task_time = 0;         ///< s after the path starts
  double brushing_stiffness = 3000; ///< N/m: the strong grip of the brushing task, throughout
  double arm_damping = 30;          ///< N·s/m
  double approach_time = 0.8;       ///< s
  double path_time = 3.0;           ///< s, laser path one way
  double stroke_time = 1.0;         ///< s per brushing stroke
  double pacing_lag = 0.03;         ///< m
  double wander = 0.003;            ///< m, imprecision of the person's own path (intent wander)
  double hand_mass = 0.5;           ///< kg
};

/// `n` operators from `seed` (the same seed gives the same people).
std::vector<SimulatedOperator> make_population(int n, int seed);

/// The base scenario (oscillation-laser.yaml or oscillation-brushing.yaml) with this operator's
/// arm, pace and hand; the cell seed is the operator's id (own sensor noise).
Scenario with_operator(const Scenario& base, const SimulatedOperator& op);

}  // namespace tandem::app
