#include "tandem/app/scene_log.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "tandem/app/foxglove_scene.hpp"
#include "tandem/model/capsule_distance.hpp"

namespace tandem::app {

using nlohmann::json;

namespace {

constexpr Rgba kRobot{0.902, 0.624, 0.0, 0.95};  // orange, as the report's scene SVG
constexpr Rgba kTool{0.5, 0.5, 0.5, 0.95};
constexpr Rgba kRed{0.85, 0.1, 0.1, 0.7}, kAmber{1.0, 0.7, 0.0, 0.7}, kGreen{0.1, 0.7, 0.3, 0.6};
constexpr Rgba kPerson{0.0, 0.447, 0.698, 0.6};  // blue, when there is no clearance to colour by
constexpr Rgba kNominal{0.33, 0.33, 0.33, 1.0}, kExecuted{0.835, 0.369, 0.0, 1.0};
constexpr Rgba kClosest{0.0, 0.0, 0.0, 1.0};
constexpr double kPathPeriod = 1.0, kExecutedStep = 0.05;  // s

json point(const Vec3& p) { return json::array({p.x(), p.y(), p.z()}); }
json capsule_json(const std::string& name, const model::Capsule& c) {
  return {{"name", name}, {"a", point(c.a)}, {"b", point(c.b)}, {"radius", c.radius}};
}

}  // namespace

SceneLog::SceneLog(RunLog& log, const model::Kinematics* kin, const std::vector<safety::RobotCapsuleSpec>& tool,
                   double d_s)
    : log_(log), kin_(kin), tool_capsules_(static_cast<int>(tool.size())), d_s_(d_s) {
  if (kin_ != nullptr) body_ = std::make_unique<safety::RobotBody>(*kin_, tool);
  log_.add_channel(log_channel(Topic::scene));
  if (kin_ != nullptr) log_.add_channel(log_channel(Topic::tf));
  log_.add_channel(log_channel(Topic::capsules));
}

SceneLog::~SceneLog() = default;

void SceneLog::add(double t, const JointVec& q, const Vec3& tip_in, const std::vector<model::HumanBody>& people) {
  const std::uint64_t ns = log_time_ns(t);
  std::vector<SceneEntity> entities;
  json robot_caps = json::array();
  std::vector<model::Capsule> robot;
  Vec3 tip = tip_in;
  const bool with_robot = body_ != nullptr && q.size() == kin_->dof();
  if (with_robot) {
    body_->update(q, JointVec::Zero(kin_->dof()));
    SceneEntity links("robot", ns), tool("tool", ns);
    const int own = body_->size() - tool_capsules_;
    int per_link = 0, last_link = -1;
    for (int k = 0; k < body_->size(); ++k) {
      const safety::RobotCapsule& c = body_->capsule(k);
      std::string name;
      if (k < own) {
        per_link = c.link == last_link ? per_link + 1 : 0;
        last_link = c.link;
        name = fmt::format("link_{}", c.link + 1) + (per_link > 0 ? fmt::format("_{}", per_link + 1) : "");
        links.capsule(c.capsule, kRobot);
      } else {
        name = fmt::format("tool_{}", k - own + 1);
        tool.capsule(c.capsule, kTool);
      }
      robot_caps.push_back(capsule_json(name, c.capsule));
      robot.push_back(c.capsule);
    }
    entities.push_back(std::move(links));
    if (tool_capsules_ > 0) entities.push_back(std::move(tool));
    const Pose& X_tip = body_->tip_pose();
    tip = X_tip.position;
    log_.add(Topic::tf, t,
             frame_transforms(ns, {{"world", "base", Pose::identity()}, {"world", "tool0", X_tip}}));
  } else {
    SceneEntity marker("tool", ns);
    marker.sphere(tip, 0.02, kTool);
    entities.push_back(std::move(marker));
  }

  // People, each part coloured by its clearance to the robot; the closest approach of all.
  json people_caps = json::array();
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_robot{Vec3::Zero()}, best_person{Vec3::Zero()};
  for (std::size_t k = 0; k < people.size(); ++k) {
    SceneEntity person(fmt::format("person/{}", k), ns);
    json caps = json::array();
    for (int j = 0; j < model::kBodyParts; ++j) {
      const model::BodyCapsule& part = people[k].parts[static_cast<std::size_t>(j)];
      json c = capsule_json(std::string(model::kBodyPartNames[static_cast<std::size_t>(j)]), part.capsule);
      c["valid"] = part.usable;
      caps.push_back(std::move(c));
      if (!part.usable) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const model::Capsule& r : robot) {
        const model::CapsuleDistance d = model::capsule_distance(r, part.capsule);
        nearest = std::min(nearest, d.distance);
        if (d.distance < best) {
          best = d.distance;
          best_robot = d.point_1 - r.radius * d.normal;  // surface points, along the separating normal
          best_person = d.point_2 + part.capsule.radius * d.normal;
        }
      }
      const Rgba colour = !(d_s_ > 0.0) || robot.empty() ? kPerson
                          : nearest < d_s_               ? kRed
                          : nearest < 2.0 * d_s_         ? kAmber
                                                         : kGreen;
      person.capsule(part.capsule, colour);
    }
    people_caps.push_back(std::move(caps));
    entities.push_back(std::move(person));
  }
  json closest = nullptr;
  if (std::isfinite(best)) {
    SceneEntity line("closest", ns);
    line.line_strip({best_robot, best_person}, kClosest, 0.005);
    line.text(0.5 * (best_robot + best_person), fmt::format("{:.0f} mm", 1e3 * best), kClosest, 14.0);
    entities.push_back(std::move(line));
    closest = {{"robot", point(best_robot)}, {"person", point(best_person)}, {"distance", best}};
  }

  // Tip paths: the executed one keeps a point every 50 ms; both are re-sent once a second
  // (entities stay until replaced, so they need not ride on every frame).
  if (executed_.empty() || t >= next_executed_) {
    executed_.push_back(tip);
    next_executed_ = t + kExecutedStep;
  }
  if (t >= next_path_) {
    if (!nominal_.empty()) {
      SceneEntity nominal("path/nominal", ns);
      nominal.line_strip(nominal_, kNominal, 0.003);
      entities.push_back(std::move(nominal));
    }
    SceneEntity executed("path/executed", ns);
    executed.line_strip(executed_, kExecuted, 0.004);
    entities.push_back(std::move(executed));
    next_path_ = t + kPathPeriod;
  }
  log_.add(Topic::scene, t, scene_update(entities));
  log_.add(Topic::capsules, t,
           {{"t", t},
            {"robot", std::move(robot_caps)},
            {"people", std::move(people_caps)},
            {"closest", std::move(closest)},
            {"d_s", std::isfinite(d_s_) ? json(d_s_) : json(nullptr)}});
}

}  // namespace tandem::app
