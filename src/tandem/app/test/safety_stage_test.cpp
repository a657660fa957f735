// The safety stage judges the tracked person by its age: tracking that runs at its own rate and
// stalls must not leave the robot moving against a frozen body.
#include "tandem/app/safety_stage.hpp"

#include <gtest/gtest.h>

#include "tandem/app/scenario.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/kinematics.hpp"

namespace tandem::app {
namespace safety_stage_test {

TEST(SafetyStage, ATrackedPersonOlderThanTheMaxAgeIsUnknownAndStopsTheRobot) {
  const Scenario s = load_scenario(model::data_dir() / "scenarios/safety-lost-hand.yaml");
  const SafetyScenario& sc = s.safety;
  const model::Kinematics kin(s.robot_description);
  const model::HumanModel human = model::load_human(model::find_human_file("default"));
  // A person 3 m behind the robot, known: far from every barrier.
  TrackedPerson far;
  Pose X;
  X.position = Vec3(3.0, 0.0, -0.8);
  model::build_human_body(human, model::standing_skeleton(human, X), nullptr, far.body);
  far.known = true;
  far.time = 0.0;
  runtime::Latest<TrackedPerson> tracked;
  tracked.write(far);
  const JointVec q0 = s.robot_description.home;
  PickPlaceSource source(sc.path, kin.fk(q0).orientation, sc.filter.period);
  SafetyStage safety(sc, SafetyMethod::cbf, kin, {}, source, tracked, far.body, q0);

  runtime::DriverCommand command{q0, false};
  runtime::Cycle c;
  c.period = sc.filter.period;
  c.command = &command;
  const auto mode_at = [&](double t) {
    c.time = t;
    source.update(c);
    safety.update(c);
    return safety.mode();
  };
  const auto stopping = safety::SafetyMode::stopping;
  EXPECT_NE(mode_at(0.0), stopping);
  EXPECT_NE(mode_at(SafetyStage::kMaxTrackedAge - 0.001), stopping);
  EXPECT_EQ(mode_at(SafetyStage::kMaxTrackedAge + 0.001), stopping);  // frozen: unknown
  far.time = SafetyStage::kMaxTrackedAge + 0.002;  // tracking came back
  tracked.write(far);
  EXPECT_NE(mode_at(SafetyStage::kMaxTrackedAge + 0.002), stopping);
}

}  // namespace safety_stage_test
}  // namespace tandem::app
