#include "tandem/app/log_channels.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/app/foxglove_scene.hpp"

namespace tandem::app {

using nlohmann::json;

namespace {

const json kNumber = {{"type", "number"}};
const json kNullableNumber = {{"type", {"number", "null"}}};
const json kString = {{"type", "string"}};

json object_schema(const std::string& title, const std::string& description, json properties,
                   json required) {
  return {{"$schema", "http://json-schema.org/draft-07/schema#"},
          {"title", title},
          {"description", description},
          {"type", "object"},
          {"properties", std::move(properties)},
          {"required", std::move(required)}};
}

json point_schema() {
  return {{"type", "array"}, {"items", kNullableNumber}, {"minItems", 3}, {"maxItems", 3}};  // null: an untracked joint
}

json capsule_schema(bool with_valid) {
  json p = {{"name", kString}, {"a", point_schema()}, {"b", point_schema()}, {"radius", kNumber}};
  json req = {"name", "a", "b", "radius"};
  if (with_valid) {
    p["valid"] = {{"type", "boolean"}};
    req.push_back("valid");
  }
  return {{"type", "object"}, {"properties", p}, {"required", req}};
}

std::string schema_of(Topic topic) {
  switch (topic) {
    case Topic::scene:
      return scene_update_schema();
    case Topic::tf:
      return frame_transforms_schema();
    case Topic::capsules:
      return object_schema(
                 "tandem.Capsules",
                 "Robot and person capsules (m, world frame) and the closest approach",
                 {{"t", kNumber},
                  {"robot", {{"type", "array"}, {"items", capsule_schema(false)}}},
                  {"people", {{"type", "array"}, {"items", {{"type", "array"}, {"items", capsule_schema(true)}}}}},
                  {"closest",
                   {{"type", {"object", "null"}},
                    {"properties", {{"robot", point_schema()}, {"person", point_schema()}, {"distance", kNumber}}},
                    {"required", {"robot", "person", "distance"}}}},
                  {"d_s", kNullableNumber}},
                 {"t", "robot", "people"})
          .dump();
    case Topic::safety_plot:
      return object_schema("tandem.SafetyPlot",
                           "A control sample of the safety run: the trace-<method>.csv row (m, s)",
                           {{"t", kNumber},
                            {"clearance_m", kNullableNumber},
                            {"clearance_mujoco_m", kNullableNumber},
                            {"d_s_m", kNumber},
                            {"rate", kNullableNumber},
                            {"mode", kNullableNumber}},
                           {"t", "clearance_m", "clearance_mujoco_m", "d_s_m", "rate", "mode"})
          .dump();
    case Topic::interaction:
      return object_schema("tandem.InteractionPlot",
                           "Interaction signals of a signals.csv row; fields a run does not have are absent",
                           {{"t", kNumber},
                            {"psi", kNullableNumber},
                            {"epsilon", kNullableNumber},
                            {"tank_j", kNullableNumber},
                            {"tank_min_j", kNullableNumber},
                            {"inertia", kNullableNumber},
                            {"stiffness", kNullableNumber}},
                           {"t"})
          .dump();
    case Topic::intention:
      return object_schema("tandem.Intention", "An intention decision",
                           {{"t", kNumber},
                            {"decision", kString},
                            {"command", kString},
                            {"pause", kNumber},
                            {"probability", kNullableNumber}},
                           {"t", "decision"})
          .dump();
    case Topic::schedule: {
      const json task = {{"type", "object"},
                         {"properties",
                          {{"id", kString},
                           {"worker", kString},
                           {"start", kNumber},
                           {"end", kNumber},
                           {"predicted_end", kNullableNumber}}},
                         {"required", {"id", "worker", "start", "end"}}};
      return object_schema("tandem.Schedule", "The current schedule (s since the run's start)",
                           {{"t", kNumber}, {"tasks", {{"type", "array"}, {"items", task}}}}, {"t", "tasks"})
          .dump();
    }
    case Topic::events:
      return object_schema("tandem.Event", "An events.csv row",
                           {{"t", kNumber}, {"kind", kString}, {"text", kString}}, {"t", "kind", "text"})
          .dump();
    case Topic::signals:
      break;
  }
  throw std::invalid_argument("log_channel: no fixed schema for this topic (signals: use signals_channel)");
}

}  // namespace

runtime::LogChannel log_channel(Topic topic) {
  struct Name {
    const char* topic;
    const char* schema;
  };
  auto name = [&]() -> Name {
    switch (topic) {
      case Topic::scene: return {"/scene", "foxglove.SceneUpdate"};
      case Topic::tf: return {"/tf", "foxglove.FrameTransforms"};
      case Topic::capsules: return {"/capsules", "tandem.Capsules"};
      case Topic::safety_plot: return {"/plot/safety", "tandem.SafetyPlot"};
      case Topic::interaction: return {"/plot/interaction", "tandem.InteractionPlot"};
      case Topic::intention: return {"/plot/intention", "tandem.Intention"};
      case Topic::schedule: return {"/schedule", "tandem.Schedule"};
      case Topic::events: return {"/events", "tandem.Event"};
      case Topic::signals: return {"/plot/signals", "tandem.Signals"};
    }
    return {"", ""};
  }();
  runtime::LogChannel c;
  c.id = static_cast<std::uint16_t>(topic);
  c.topic = name.topic;
  c.schema_name = name.schema;
  c.schema = schema_of(topic);
  return c;
}

runtime::LogChannel signals_channel(const std::vector<std::string>& columns) {
  json props = json::object();
  for (const auto& c : columns) props[c] = kNullableNumber;
  runtime::LogChannel ch;
  ch.id = static_cast<std::uint16_t>(Topic::signals);
  ch.topic = "/plot/signals";
  ch.schema_name = "tandem.Signals";
  ch.schema = object_schema("tandem.Signals", "A signals.csv row, by column name (SI units, as the CSV)",
                            std::move(props), columns)
                  .dump();
  return ch;
}

std::uint64_t log_time_ns(double t_s) {
  if (!(t_s > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

json csv_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::strtod(fmt::format("{:.9g}", v).c_str(), nullptr);
}

json safety_plot_message(double t_s, double clearance_m, double clearance_mujoco_m, double d_s_m, double rate,
                         double mode) {
  return {{"t", csv_number(t_s)},
          {"clearance_m", csv_number(clearance_m)},
          {"clearance_mujoco_m", csv_number(clearance_mujoco_m)},
          {"d_s_m", csv_number(d_s_m)},
          {"rate", csv_number(rate)},
          {"mode", csv_number(mode)}};
}

json event_message(double t_s, const std::string& kind, const std::string& text) {
  // events.csv prints the time with 6 decimals.
  return {{"t", std::strtod(fmt::format("{:.6f}", t_s).c_str(), nullptr)}, {"kind", kind}, {"text", text}};
}

}  // namespace tandem::app
