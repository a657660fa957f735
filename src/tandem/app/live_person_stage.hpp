#pragma once
/// The live person (sim::LivePerson) as the first 1 kHz stage: each period it is stepped with
/// the robot's true posture from the SimProbe (the live tool point it re-targets at, the capsule
/// end points for its in-the-way test), then gives the cameras and the metrics its true
/// skeleton and capsules. Simulation only: no control stage reads it.

#include <vector>

#include "tandem/app/safety_person_stage.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/runtime/sim_probe.hpp"
#include "tandem/safety/robot_body.hpp"
#include "tandem/sim/live_person.hpp"

namespace tandem::app {

class LivePersonStage final : public PersonStage {
 public:
  /// Not owned (must outlive the stage): model, kin, probe.
  LivePersonStage(const sim::LivePersonParams& p, const model::HumanModel& model,
                  const model::Kinematics& kin, const std::vector<safety::RobotCapsuleSpec>& tool,
                  const runtime::SimProbe& probe);
  const char* name() const noexcept override { return "live_person"; }
  void update(runtime::Cycle& c) noexcept override;

  const sim::LivePerson& person() const noexcept { return person_; }
  /// The cell's task dispatch feeds the person its script (cell_production_stage.hpp).
  sim::LivePerson& person() noexcept { return person_; }
  const sim::HumanSource& source() const noexcept override { return person_; }
  /// Joints with velocities and accelerations by finite differences over the period.
  const sim::HumanState& state() const noexcept override { return state_; }
  const model::SkeletonFrame& frame() const noexcept override { return frame_; }
  const model::HumanBody& body() const noexcept override { return body_; }

 private:
  sim::LivePerson person_;
  const model::HumanModel& model_;
  const runtime::SimProbe& probe_;
  safety::RobotBody robot_;
  std::vector<Vec3> robot_points_;
  sim::HumanState state_;
  model::SkeletonFrame frame_;
  model::HumanBody body_;
  bool first_ = true;
};

}  // namespace tandem::app
