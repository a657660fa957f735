#include "tandem/app/live_person_stage.hpp"

namespace tandem::app {

LivePersonStage::LivePersonStage(const sim::LivePersonParams& p, const model::HumanModel& model,
                                 const model::Kinematics& kin,
                                 const std::vector<safety::RobotCapsuleSpec>& tool,
                                 const runtime::SimProbe& probe)
    : person_(p, model.bone_length), model_(model), probe_(probe), robot_(kin, tool) {
  robot_points_.reserve(3 * static_cast<std::size_t>(robot_.size()));
}

void LivePersonStage::update(runtime::Cycle& c) noexcept {
  const double t = c.time;
  robot_.update(probe_.true_q(), JointVec::Zero(robot_.dof()));
  robot_points_.clear();
  for (int k = 0; k < robot_.size(); ++k) {
    const model::Capsule& cap = robot_.capsule(k).capsule;
    robot_points_.push_back(cap.a);
    robot_points_.push_back(cap.b);
    robot_points_.push_back(0.5 * (cap.a + cap.b));
  }
  // The simulator's person may allocate a reach record; it is not a control stage.
  person_.step(t, robot_.tip_pose().position, robot_points_);
  frame_ = person_.skeleton(t);
  const double dt = c.period;
  for (int j = 0; j < model::kSkeletonJoints; ++j) {
    sim::HumanJointState& js = state_.joints[j];
    const Vec3 v = first_ ? Vec3::Zero() : Vec3((frame_.position[j] - js.position) / dt);
    js.acceleration = first_ ? Vec3::Zero() : Vec3((v - js.velocity) / dt);
    js.velocity = v;
    js.position = frame_.position[j];
    js.orientation = frame_.orientation[j];
  }
  state_.t = t;
  first_ = false;
  model::build_human_body(model_, frame_, nullptr, body_);
}

}  // namespace tandem::app
