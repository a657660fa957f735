#include "tandem/app/foxglove_scene.hpp"

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

using nlohmann::json;

Vec3 vec(const json& j) { return {j.at("x").get<double>(), j.at("y").get<double>(), j.at("z").get<double>()}; }

TEST(FoxgloveScene, CapsuleIsACylinderAlongItsAxisAndTwoSpheres) {
  model::Capsule c;
  c.a = {0.1, 0.2, 0.3};
  c.b = {0.1, 0.5, 0.7};  // length 0.5 along (0, 0.6, 0.8)
  c.radius = 0.04;
  SceneEntity e("robot", 1'500'000'000u);
  e.capsule(c, {1, 0, 0, 1});
  const json& j = e.value();
  EXPECT_EQ(j.at("timestamp").at("sec"), 1);
  EXPECT_EQ(j.at("timestamp").at("nsec"), 500'000'000);
  ASSERT_EQ(j.at("cylinders").size(), 1u);
  ASSERT_EQ(j.at("spheres").size(), 2u);
  const json& cyl = j.at("cylinders")[0];
  EXPECT_NEAR((vec(cyl.at("pose").at("position")) - Vec3(0.1, 0.35, 0.5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(cyl.at("size").at("x").get<double>(), 0.08, 1e-9);
  EXPECT_NEAR(cyl.at("size").at("z").get<double>(), 0.5, 1e-6);
  const json& o = cyl.at("pose").at("orientation");
  const Quat q(o.at("w").get<double>(), o.at("x").get<double>(), o.at("y").get<double>(), o.at("z").get<double>());
  // Foxglove's cylinder runs along its local z: the pose must turn z onto the capsule's axis.
  EXPECT_NEAR((q * Vec3::UnitZ() - Vec3(0.0, 0.6, 0.8)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((vec(j.at("spheres")[0].at("pose").at("position")) - c.a).norm(), 0.0, 1e-6);
  EXPECT_NEAR((vec(j.at("spheres")[1].at("pose").at("position")) - c.b).norm(), 0.0, 1e-6);
  EXPECT_NEAR(j.at("spheres")[1].at("size").at("y").get<double>(), 0.08, 1e-9);
}

TEST(FoxgloveScene, EntitiesCarryEveryFieldOurSchemaRequires) {
  const json schema = json::parse(scene_update_schema());
  const json& entity_schema = schema.at("properties").at("entities").at("items");
  EXPECT_EQ(entity_schema.at("title"), "foxglove.SceneEntity");
  SceneEntity e("path", 0);
  e.line_strip({Vec3::Zero(), Vec3::UnitX()}, {}, 0.01).text(Vec3::Zero(), "12 mm", {}, 12).metadata("k", "v");
  const json update = scene_update({e});
  for (const auto& key : schema.at("required")) EXPECT_TRUE(update.contains(key.get<std::string>())) << key;
  for (const auto& key : entity_schema.at("required"))
    EXPECT_TRUE(update.at("entities")[0].contains(key.get<std::string>())) << key;
  const json& line_schema = entity_schema.at("properties").at("lines").at("items");
  for (const auto& key : line_schema.at("required"))
    EXPECT_TRUE(update.at("entities")[0].at("lines")[0].contains(key.get<std::string>())) << key;
  EXPECT_EQ(update.at("entities")[0].at("lines")[0].at("points").size(), 2u);
}

TEST(FoxgloveScene, FrameTransformsNameParentAndChild) {
  Pose X;
  X.position = {0.4, 0.0, 0.3};
  X.orientation = Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ()));
  const json j = frame_transforms(20'000'000u, {{"world", "tool0", X}});
  ASSERT_EQ(j.at("transforms").size(), 1u);
  const json& t = j.at("transforms")[0];
  EXPECT_EQ(t.at("parent_frame_id"), "world");
  EXPECT_EQ(t.at("child_frame_id"), "tool0");
  EXPECT_EQ(t.at("timestamp").at("nsec"), 20'000'000);
  EXPECT_NEAR(t.at("rotation").at("z").get<double>(), std::sin(0.25), 1e-12);
  const json schema = json::parse(frame_transforms_schema());
  for (const auto& key : schema.at("properties").at("transforms").at("items").at("required"))
    EXPECT_TRUE(t.contains(key.get<std::string>())) << key;
}

}  // namespace
}  // namespace tandem::app
