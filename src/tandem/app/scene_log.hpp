#pragma once
/// The 3-D channels of a run's log, one frame at a time: /scene (foxglove.SceneUpdate: the
/// robot's link capsules, the tool, each person's 12 body capsules coloured by clearance, the
/// closest approach, the nominal and executed tip paths), /tf (world -> base, world -> tool0)
/// and /capsules (tandem.Capsules, the same geometry as plain data). The robot's capsules are
/// the safety layer's (safety::RobotBody: the description's link capsules plus the tool's
/// covering capsules) at the logged joint angles; a run without joint angles gives its tip
/// position instead. World = the robot's base frame (the cell's). Not real-time.

#include <memory>
#include <vector>

#include "tandem/app/run_log.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/safety/robot_body.hpp"

namespace tandem::app {

class SceneLog {
 public:
  /// `kin` may be null (no robot model: tip positions only; then no /tf). d_s (m) colours the
  /// people (red below d_s, amber below 2 d_s, green above); NaN: no person clearance.
  SceneLog(RunLog& log, const model::Kinematics* kin, const std::vector<safety::RobotCapsuleSpec>& tool,
           double d_s);
  ~SceneLog();
  SceneLog(const SceneLog&) = delete;
  SceneLog& operator=(const SceneLog&) = delete;

  /// The nominal tip path (m, world), drawn as path/nominal.
  void set_nominal_path(std::vector<Vec3> path) { nominal_ = std::move(path); }
  /// One frame at t (s): the robot at q (q empty: the tip at `tip`), the people.
  void add(double t, const JointVec& q, const Vec3& tip, const std::vector<model::HumanBody>& people = {});

 private:
  RunLog& log_;
  const model::Kinematics* kin_;
  std::unique_ptr<safety::RobotBody> body_;
  int tool_capsules_ = 0;
  double d_s_;
  std::vector<Vec3> nominal_, executed_;
  double next_path_ = 0.0;      // s: the path entities are re-sent once a second
  double next_executed_ = 0.0;  // s: the executed path keeps a point every 50 ms
};

}  // namespace tandem::app
