#include "tandem/app/operator_population.hpp"

#include <gtest/gtest.h>

#include "tandem/model/data_paths.hpp"

namespace tandem::app {
namespace {

TEST(OperatorPopulation, IsSeededAndWithinTheStatedRanges) {
  const auto a = make_population(30, 1), b = make_population(30, 1), c = make_population(30, 2);
  ASSERT_EQ(a.size(), 30u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].firm_stiffness, b[i].firm_stiffness);
    EXPECT_NE(a[i].firm_stiffness, c[i].firm_stiffness);
    EXPECT_EQ(a[i].id, int(i) + 1);
    EXPECT_GE(a[i].relaxed_stiffness, 400);
    EXPECT_LE(a[i].relaxed_stiffness, 900);
    EXPECT_GE(a[i].firm_stiffness, 3000);
    EXPECT_LE(a[i].firm_stiffness, 12000);
    EXPECT_GE(a[i].arm_damping, 20);
    EXPECT_LE(a[i].arm_damping, 40);
  }
}

TEST(OperatorPopulation, LaserOperatorsGripFirmlyForTheApproachAndRelaxAfter) {
  const Scenario base = load_scenario(model::data_dir() / "scenarios/oscillation-laser.yaml");
  const auto op = make_population(1, 5).front();
  const Scenario s = with_operator(base, op);
  const double t0 = s.guiding.task.start_time;
  EXPECT_DOUBLE_EQ(s.operator_behaviour.arm_stiffness(t0 + 0.5 * op.approach_time), op.firm_stiffness);
  EXPECT_DOUBLE_EQ(s.operator_behaviour.arm_stiffness(0.0), op.relaxed_stiffness);
  EXPECT_DOUBLE_EQ(s.operator_behaviour.arm_stiffness(t0 + op.approach_time + 0.6), op.relaxed_stiffness);
  EXPECT_EQ(s.cell.seed, op.id);
}

}  // namespace
}  // namespace tandem::app
