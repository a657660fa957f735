#include "tandem/app/safety_cell.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "tandem/app/pick_place_path.hpp"
#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/model/capsule_cover.hpp"

namespace tandem::app {

namespace {

Pose flange_to_tcp(const Scenario& s) {
  return s.robot_description.flange_to_tool_mount() *
         (s.tool_description ? s.tool_description->tcp : Pose());
}

}  // namespace

SafetyCell::SafetyCell(const Scenario& s) : kin(s.robot_description, flange_to_tcp(s)) {
  const SafetyScenario& sc = s.safety;
  const model::RobotDescription& robot = s.robot_description;
  if (s.tool_description)
    for (const auto& c :
         model::covering_capsules(*s.tool_description, robot.flange * robot.flange_to_tool_mount()))
      tool.push_back({kin.dof() - 1, c});
  SafetyHumanModels models = safety_human_models(sc);
  human = std::move(models.human);
  seen = std::move(models.seen);
  seen_one_camera = std::move(models.seen_one_camera);
  const PickPlacePath path(sc.path);
  const Pose X_home = kin.fk(robot.home);
  const double turn = std::atan2(path.start().y(), path.start().x()) -
                      std::atan2(X_home.position.y(), X_home.position.x());
  JointVec q_seed = robot.home;
  q_seed[0] += std::remainder(turn, 2.0 * M_PI);
  X_start = Pose{
      path.start(),
      (Eigen::AngleAxisd(std::remainder(turn, 2.0 * M_PI), Vec3::UnitZ()) * X_home.orientation)
          .normalized()};
  const model::IkResult ik = kin.ik(X_start, q_seed);
  if (ik.status != Status::ok)
    throw ConfigError(s.source_file.string(), "safety.path.pick",
                      fmt::format("[{:.3f}, {:.3f}, {:.3f}]", sc.path.pick.x(), sc.path.pick.y(),
                                  sc.path.pick.z()),
                      "a pick point (plus lift) the robot reaches with its home orientation");
  q_start = ik.q;
}

}  // namespace tandem::app
