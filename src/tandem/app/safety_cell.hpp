#pragma once
/// The robot side of the ch. 6 cell as the safety runners set it up from a scenario: the
/// kinematics to the TCP, the tool's capsules on the last link, the person model (true, and as
/// the safety layer assumes it with the tracking margins), and the start above the pick point.

#include <vector>

#include "tandem/app/scenario.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/safety/robot_body.hpp"

namespace tandem::app {

struct SafetyCell {
  /// Throws ConfigError (safety.path.pick) when the robot cannot reach the path's start.
  explicit SafetyCell(const Scenario& s);
  model::Kinematics kin;
  /// The tool's shapes as capsules on the last link, for the barrier and the capsule figure.
  std::vector<safety::RobotCapsuleSpec> tool;
  model::HumanModel human;           ///< the person's model
  model::HumanModel seen;            ///< radii + tracking margin (none with perfect tracking)
  model::HumanModel seen_one_camera;  ///< radii + the one-camera margin
  /// Above the pick point with the home orientation turned about the base's z axis towards it
  /// (a gripper pointing down for the UR5), from the home posture turned likewise.
  Pose X_start;
  JointVec q_start;
};

}  // namespace tandem::app
