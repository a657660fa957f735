#include "tandem/app/operator_population.hpp"

#include <random>

namespace tandem::app {

std::vector<SimulatedOperator> make_population(int n, int seed) {
  std::vector<SimulatedOperator> out;
  for (int i = 0; i < n; ++i) {
    std::mt19937 rng(static_cast<std::uint32_t>(seed) * 7919u + static_cast<std::uint32_t>(i));
    const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    SimulatedOperator op;
    op.id = i + 1;
    op.relaxed_stiffness = u(400, 900);
    op.firm_stiffness = u(3000, 12000);
    op.brushing_stiffness = u(1500, 5000);
    op.arm_damping = u(20, 40);
    op.approach_time = u(0.6, 1.0);
    op.path_time = u(2.5, 4.0);
    op.stroke_time = u(0.8, 1.2);
    op.pacing_lag = u(0.02, 0.04);
    op.hand_mass = u(0.4, 0.6);
    op.wander = u(0.001, 0.006);
    if (u(0, 1) < 0.4) {  // some people tense up while tracking, too
      op.mid_task_stiffness = u(3000, 10000);
      op.mid_task_time = u(0.5, 2.0);
    }
    out.push_back(op);
  }
  return out;
}

Scenario with_operator(const Scenario& base, const SimulatedOperator& op) {
  Scenario s = base;
  s.cell.seed = op.id;
  s.cell.hand.mass = op.hand_mass;
  auto& task = s.guiding.task;
  task.pacing_lag = op.pacing_lag;
  task.intent_wander = op.wander;
  task.wander_seed = op.id;
  const double K0 = op.relaxed_stiffness, t0 = task.start_time;
  std::vector<std::pair<double, double>> k;
  if (task.task == "laser_tracking") {
    task.approach_time = op.approach_time;
    task.path_time = op.path_time;
    // Firm grip from just before the approach to just after it, relaxed while tracking.
    const double a = std::max(0.05, t0 - 0.2), b = t0 + op.approach_time + 0.2;
    k = {{0.0, K0}, {a, K0}, {a + 0.2, op.firm_stiffness}, {b, op.firm_stiffness}, {b + 0.3, K0}};
    if (op.mid_task_stiffness > 0) {
      const double c = b + 0.3 + op.mid_task_time;
      k.insert(k.end(), {{c, K0}, {c + 0.2, op.mid_task_stiffness}, {c + 1.2, op.mid_task_stiffness}, {c + 1.5, K0}});
    }
  } else {
    task.stroke_time = op.stroke_time;
    const double a = std::max(0.05, t0 - 0.2);
    k = {{0.0, K0}, {a, K0}, {a + 0.3, op.brushing_stiffness}};
  }
  s.operator_behaviour.arm_stiffness = sim::PiecewiseLinear(k);
  s.operator_behaviour.arm_damping = sim::PiecewiseLinear(op.arm_damping);
  return s;
}

}  // namespace tandem::app
