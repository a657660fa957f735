#include "tandem/app/scene_log.hpp"

#include <unistd.h>

#include <algorithm>

#include <gtest/gtest.h>

#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/runtime/mcap_reader.hpp"

namespace tandem::app {
namespace {

using nlohmann::json;

Vec3 point(const json& p) { return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}; }

// A person as one capsule list: only the torso usable, at a chosen place.
model::HumanBody torso_at(const Vec3& a, const Vec3& b, double radius) {
  model::HumanBody body;
  auto& torso = body.parts[static_cast<std::size_t>(model::index(model::BodyPart::torso))];
  torso.capsule = {a, b, radius};
  torso.usable = true;
  return body;
}

TEST(SceneLog, ClosestApproachAndColoursFollowTheCapsuleDistance) {
  const model::RobotDescription robot = model::load_robot(model::find_robot_file("ur5"));
  const model::Kinematics kin(robot);
  RunLog log;
  SceneLog frames(log, &kin, {}, 0.1);
  const JointVec q = robot.home;
  // Far (green), then 15 cm (amber: below 2 D_s), then 5 cm (red) from the robot's nearest capsule.
  safety::RobotBody body(kin);
  body.update(q, JointVec::Zero(kin.dof()));
  const model::Capsule near = body.capsule(body.size() - 1).capsule;
  const Vec3 side = model::any_perpendicular(near.b - near.a);
  std::vector<double> gaps = {2.0, 0.15, 0.05}, nearest;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const double r = 0.1;
    const Vec3 c = near.b + (near.radius + r + gaps[k]) * side;
    const model::HumanBody person = torso_at(c, c, r);
    frames.add(0.02 * static_cast<double>(k), q, Vec3::Zero(), {person});
    double d = 1e9;  // the clearance over every robot capsule, computed here
    for (int i = 0; i < body.size(); ++i)
      d = std::min(d, model::capsule_distance(body.capsule(i).capsule, person.part(model::BodyPart::torso).capsule).distance);
    nearest.push_back(d);
  }
  const auto file = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_scene_log.mcap");
  log.write_mcap(file);
  const runtime::McapReader reader(file);
  const auto* scene = reader.find_channel("/scene");
  const auto* capsules = reader.find_channel("/capsules");
  ASSERT_TRUE(scene && capsules && reader.find_channel("/tf"));
  std::vector<std::string> colour;  // the torso's colour class per frame
  std::vector<double> distance;
  for (const auto& m : reader.messages()) {
    const json j = json::parse(m.data);
    if (m.channel == scene->id) {
      for (const auto& e : j.at("entities"))
        if (e.at("id") == "person/0") {
          const json& c = e.at("cylinders")[0].at("color");
          const double r = c.at("r").get<double>(), g = c.at("g").get<double>();
          colour.push_back(g < 0.5 ? "red" : r > 0.9 ? "amber" : "green");
        }
    } else if (m.channel == capsules->id) {
      const json& c = j.at("closest");
      distance.push_back(c.at("distance").get<double>());
      // The two points are on the surfaces: their distance is the surface distance.
      EXPECT_NEAR((point(c.at("robot")) - point(c.at("person"))).norm(), std::abs(c.at("distance").get<double>()), 1e-9);
      EXPECT_EQ(j.at("robot").size(), static_cast<std::size_t>(body.size()));
      EXPECT_EQ(j.at("people")[0].size(), static_cast<std::size_t>(model::kBodyParts));
    }
  }
  ASSERT_EQ(distance.size(), 3u);
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    EXPECT_LE(distance[k], gaps[k] + 1e-9);  // another capsule may be nearer than the one placed by
    EXPECT_NEAR(distance[k], nearest[k], 1e-12);
  }
  ASSERT_EQ(colour.size(), 3u);
  // Red below D_s = 0.1 m, amber below 2 D_s, green above, by the clearance of /capsules.
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(colour[k], distance[k] < 0.1 ? "red" : distance[k] < 0.2 ? "amber" : "green") << k;
  EXPECT_EQ(colour[2], "red");
}

}  // namespace
}  // namespace tandem::app
