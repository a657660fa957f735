#include "tandem/app/foxglove_scene.hpp"

#include <cmath>

namespace tandem::app {

using nlohmann::json;

namespace {

double micrometres(double v) { return std::round(v * 1e6) / 1e6; }

json vec3(const Vec3& v) { return {{"x", micrometres(v.x())}, {"y", micrometres(v.y())}, {"z", micrometres(v.z())}}; }
json quat(const Quat& q) { return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }
json pose(const Vec3& p, const Quat& q) { return {{"position", vec3(p)}, {"orientation", quat(q)}}; }
json colour_json(const Rgba& c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

// Schema pieces, the published schemas' structure: titles, properties and required lists.
json object(const std::string& title, json properties, json required) {
  json o = {{"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
  if (!title.empty()) o["title"] = title;
  return o;
}
json number() { return {{"type", "number"}}; }
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json time_schema(bool signed_sec) {
  json sec = {{"type", "integer"}};
  if (!signed_sec) sec["minimum"] = 0;
  return {{"type", "object"},
          {"title", signed_sec ? "duration" : "time"},
          {"properties", {{"sec", sec}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}
json vector3_schema() {
  return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}, {"x", "y", "z"});
}
json point3_schema() {
  return object("foxglove.Point3", {{"x", number()}, {"y", number()}, {"z", number()}}, {"x", "y", "z"});
}
json quaternion_schema() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}},
                {"x", "y", "z", "w"});
}
json pose_schema() {
  return object("foxglove.Pose", {{"position", vector3_schema()}, {"orientation", quaternion_schema()}},
                {"position", "orientation"});
}
json color_schema() {
  return object("foxglove.Color", {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}},
                {"r", "g", "b", "a"});
}
json enum_schema(const std::string& title, const std::vector<std::pair<std::string, int>>& values) {
  json one_of = json::array();
  for (const auto& [name, v] : values) one_of.push_back({{"title", name}, {"const", v}});
  return {{"title", title}, {"oneOf", one_of}};
}

json build_scene_update_schema() {
  const json boolean = {{"type", "boolean"}};
  const json string = {{"type", "string"}};
  const json integer = {{"type", "integer"}, {"minimum", 0}};
  const json arrow = object("foxglove.ArrowPrimitive",
                            {{"pose", pose_schema()}, {"shaft_length", number()}, {"shaft_diameter", number()},
                             {"head_length", number()}, {"head_diameter", number()}, {"color", color_schema()}},
                            {"pose", "shaft_length", "shaft_diameter", "head_length", "head_diameter", "color"});
  const json cube = object("foxglove.CubePrimitive",
                           {{"pose", pose_schema()}, {"size", vector3_schema()}, {"color", color_schema()}},
                           {"pose", "size", "color"});
  const json sphere = object("foxglove.SpherePrimitive",
                             {{"pose", pose_schema()}, {"size", vector3_schema()}, {"color", color_schema()}},
                             {"pose", "size", "color"});
  const json cylinder = object("foxglove.CylinderPrimitive",
                               {{"pose", pose_schema()}, {"size", vector3_schema()}, {"bottom_scale", number()},
                                {"top_scale", number()}, {"color", color_schema()}},
                               {"pose", "size", "bottom_scale", "top_scale", "color"});
  const json line = object(
      "foxglove.LinePrimitive",
      {{"type", enum_schema("foxglove.LineType", {{"LINE_STRIP", 0}, {"LINE_LOOP", 1}, {"LINE_LIST", 2}})},
       {"pose", pose_schema()}, {"thickness", number()}, {"scale_invariant", boolean},
       {"points", array_of(point3_schema())}, {"color", color_schema()}, {"colors", array_of(color_schema())},
       {"indices", array_of(integer)}},
      {"type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"});
  const json triangles = object("foxglove.TriangleListPrimitive",
                                {{"pose", pose_schema()}, {"points", array_of(point3_schema())},
                                 {"color", color_schema()}, {"colors", array_of(color_schema())},
                                 {"indices", array_of(integer)}},
                                {"pose", "points", "color", "colors", "indices"});
  const json text = object("foxglove.TextPrimitive",
                           {{"pose", pose_schema()}, {"billboard", boolean}, {"font_size", number()},
                            {"scale_invariant", boolean}, {"color", color_schema()}, {"text", string}},
                           {"pose", "billboard", "font_size", "scale_invariant", "color", "text"});
  const json model = object("foxglove.ModelPrimitive",
                            {{"pose", pose_schema()}, {"scale", vector3_schema()}, {"color", color_schema()},
                             {"override_color", boolean}, {"url", string}, {"media_type", string},
                             {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}},
                            {"pose", "scale", "color", "override_color", "url", "media_type", "data"});
  const json key_value = object("foxglove.KeyValuePair", {{"key", string}, {"value", string}}, {"key", "value"});
  const json entity = object(
      "foxglove.SceneEntity",
      {{"timestamp", time_schema(false)}, {"frame_id", string}, {"id", string}, {"lifetime", time_schema(true)},
       {"frame_locked", boolean}, {"metadata", array_of(key_value)}, {"arrows", array_of(arrow)},
       {"cubes", array_of(cube)}, {"spheres", array_of(sphere)}, {"cylinders", array_of(cylinder)},
       {"lines", array_of(line)}, {"triangles", array_of(triangles)}, {"texts", array_of(text)},
       {"models", array_of(model)}},
      {"timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows", "cubes", "spheres",
       "cylinders", "lines", "triangles", "texts", "models"});
  const json deletion = object(
      "foxglove.SceneEntityDeletion",
      {{"timestamp", time_schema(false)},
       {"type", enum_schema("foxglove.SceneEntityDeletionType", {{"MATCHING_ID", 0}, {"ALL", 1}})},
       {"id", string}},
      {"timestamp", "type", "id"});
  json s = object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity)}},
                  {"deletions", "entities"});
  s["description"] = "An update to the entities displayed in a 3D scene";
  return s;
}

json build_frame_transforms_schema() {
  const json string = {{"type", "string"}};
  const json transform = object("foxglove.FrameTransform",
                                {{"timestamp", time_schema(false)}, {"parent_frame_id", string},
                                 {"child_frame_id", string}, {"translation", vector3_schema()},
                                 {"rotation", quaternion_schema()}},
                                {"timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"});
  json s = object("foxglove.FrameTransforms", {{"transforms", array_of(transform)}}, {"transforms"});
  s["description"] = "An array of FrameTransform messages";
  return s;
}

}  // namespace

json foxglove_time(std::uint64_t ns) { return {{"sec", ns / 1'000'000'000u}, {"nsec", ns % 1'000'000'000u}}; }

SceneEntity::SceneEntity(const std::string& id, std::uint64_t time_ns, const std::string& frame_id) {
  j_ = {{"timestamp", foxglove_time(time_ns)},
        {"frame_id", frame_id},
        {"id", id},
        {"lifetime", {{"sec", 0}, {"nsec", 0}}},
        {"frame_locked", false}};
  for (const char* k : {"metadata", "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    j_[k] = json::array();
}

SceneEntity& SceneEntity::capsule(const model::Capsule& c, const Rgba& colour) {
  const Vec3 axis = c.b - c.a;
  const double length = axis.norm();
  // The cylinder's axis is its z axis.
  const Quat q = length > 0.0 ? Quat::FromTwoVectors(Vec3::UnitZ(), axis) : Quat::Identity();
  const double d = 2.0 * c.radius;
  j_["cylinders"].push_back({{"pose", pose(0.5 * (c.a + c.b), q)},
                             {"size", vec3({d, d, length})},
                             {"bottom_scale", 1.0},
                             {"top_scale", 1.0},
                             {"color", colour_json(colour)}});
  sphere(c.a, c.radius, colour);
  return sphere(c.b, c.radius, colour);
}

SceneEntity& SceneEntity::sphere(const Vec3& centre, double radius, const Rgba& colour) {
  const double d = 2.0 * radius;
  j_["spheres"].push_back(
      {{"pose", pose(centre, Quat::Identity())}, {"size", vec3({d, d, d})}, {"color", colour_json(colour)}});
  return *this;
}

SceneEntity& SceneEntity::line_strip(const std::vector<Vec3>& points, const Rgba& colour, double thickness_m) {
  json pts = json::array();
  for (const Vec3& p : points) pts.push_back(vec3(p));
  j_["lines"].push_back({{"type", 0},
                         {"pose", pose(Vec3::Zero(), Quat::Identity())},
                         {"thickness", thickness_m},
                         {"scale_invariant", false},
                         {"points", std::move(pts)},
                         {"color", colour_json(colour)},
                         {"colors", json::array()},
                         {"indices", json::array()}});
  return *this;
}

SceneEntity& SceneEntity::text(const Vec3& at, const std::string& text, const Rgba& colour, double font_size_px) {
  j_["texts"].push_back({{"pose", pose(at, Quat::Identity())},
                         {"billboard", true},
                         {"font_size", font_size_px},
                         {"scale_invariant", true},
                         {"color", colour_json(colour)},
                         {"text", text}});
  return *this;
}

SceneEntity& SceneEntity::metadata(const std::string& key, const std::string& value) {
  j_["metadata"].push_back({{"key", key}, {"value", value}});
  return *this;
}

json scene_update(const std::vector<SceneEntity>& entities) {
  json e = json::array();
  for (const auto& x : entities) e.push_back(x.value());
  return {{"deletions", json::array()}, {"entities", std::move(e)}};
}

json frame_transforms(std::uint64_t time_ns, const std::vector<FrameTransform>& transforms) {
  json out = json::array();
  for (const auto& t : transforms)
    out.push_back({{"timestamp", foxglove_time(time_ns)},
                   {"parent_frame_id", t.parent},
                   {"child_frame_id", t.child},
                   {"translation", vec3(t.X_parent_child.position)},
                   {"rotation", quat(t.X_parent_child.orientation.normalized())}});
  return {{"transforms", std::move(out)}};
}

const std::string& scene_update_schema() {
  static const std::string s = build_scene_update_schema().dump();
  return s;
}

const std::string& frame_transforms_schema() {
  static const std::string s = build_frame_transforms_schema().dump();
  return s;
}

}  // namespace tandem::app
