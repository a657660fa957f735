#pragma once
/// Messages of the Foxglove schemas a run's /scene and /tf channels carry, as JSON
/// (foxglove.SceneUpdate, foxglove.FrameTransforms; https://docs.foxglove.dev/docs/sdk/schemas),
/// with our own JSON Schema text for each, written to match the published ones (web/test/mcap
/// validates every message against @foxglove/schemas). Frames REP-103, metres; positions are
/// rounded to 1 µm (the scene is for eyes; the plot channels keep the full values).
/// Not real-time: builds JSON.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/core/types.hpp"
#include "tandem/model/robot_description.hpp"

namespace tandem::app {

struct Rgba {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  ///< each in [0, 1]
};

/// {"sec", "nsec"} of a time in ns (foxglove's time and duration).
nlohmann::json foxglove_time(std::uint64_t ns);

/// One foxglove.SceneEntity: an id, a time and primitives in one frame; lifetime 0 (it stays
/// until an entity of the same id replaces it).
class SceneEntity {
 public:
  SceneEntity(const std::string& id, std::uint64_t time_ns, const std::string& frame_id = "world");
  /// A capsule as Foxglove has none: a cylinder along a-b (its z axis) and a sphere at each end.
  SceneEntity& capsule(const model::Capsule& c, const Rgba& colour);
  SceneEntity& sphere(const Vec3& centre, double radius, const Rgba& colour);
  SceneEntity& line_strip(const std::vector<Vec3>& points, const Rgba& colour, double thickness_m);
  SceneEntity& text(const Vec3& at, const std::string& text, const Rgba& colour, double font_size_px);
  SceneEntity& metadata(const std::string& key, const std::string& value);
  const nlohmann::json& value() const { return j_; }

 private:
  nlohmann::json j_;
};

/// A foxglove.SceneUpdate of these entities (no deletions).
nlohmann::json scene_update(const std::vector<SceneEntity>& entities);

/// One foxglove.FrameTransform: the pose of `child` in `parent`.
struct FrameTransform {
  std::string parent, child;
  Pose X_parent_child;
};
nlohmann::json frame_transforms(std::uint64_t time_ns, const std::vector<FrameTransform>& transforms);

/// Our JSON Schema texts of foxglove.SceneUpdate and foxglove.FrameTransforms.
const std::string& scene_update_schema();
const std::string& frame_transforms_schema();

}  // namespace tandem::app
