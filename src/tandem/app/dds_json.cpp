#include "tandem/app/dds_json.hpp"

#include "geometry_msgs.h"
#include "rosgraph_msgs.h"
#include "sensor_msgs.h"
#include "tandem_msgs.h"

namespace tandem::app {

// Named (not anonymous): the unity build puts this file beside others with helpers of their own.
namespace dds_json_detail {
using nlohmann::json;

json j(const builtin_interfaces_msg_dds__Time_& t) {
  return {{"sec", t.sec}, {"nanosec", t.nanosec}};
}
json j(const std_msgs_msg_dds__Header_& h) {
  return {{"stamp", j(h.stamp)}, {"frame_id", h.frame_id != nullptr ? h.frame_id : ""}};
}
json j(const geometry_msgs_msg_dds__Vector3_& v) { return {{"x", v.x}, {"y", v.y}, {"z", v.z}}; }
json j(const geometry_msgs_msg_dds__Point_& v) { return {{"x", v.x}, {"y", v.y}, {"z", v.z}}; }
json j(const geometry_msgs_msg_dds__Quaternion_& q) {
  return {{"x", q.x}, {"y", q.y}, {"z", q.z}, {"w", q.w}};
}
json j(const geometry_msgs_msg_dds__Pose_& p) {
  return {{"position", j(p.position)}, {"orientation", j(p.orientation)}};
}
json j(const geometry_msgs_msg_dds__Wrench_& w) {
  return {{"force", j(w.force)}, {"torque", j(w.torque)}};
}
json j(const geometry_msgs_msg_dds__Twist_& t) {
  return {{"linear", j(t.linear)}, {"angular", j(t.angular)}};
}
json j(const dds_sequence_double& s) {
  json a = json::array();
  for (std::uint32_t i = 0; i < s._length; ++i) a.push_back(s._buffer[i]);
  return a;
}
json j(const dds_sequence_string& s) {
  json a = json::array();
  for (std::uint32_t i = 0; i < s._length; ++i)
    a.push_back(s._buffer[i] != nullptr ? s._buffer[i] : "");
  return a;
}
const char* str(const char* s) { return s != nullptr ? s : ""; }
template <class T, std::size_t N>
json arr(const T (&a)[N]) {
  json out = json::array();
  for (const T& v : a) {
    if constexpr (std::is_arithmetic_v<T>)
      out.push_back(v);
    else
      out.push_back(j(v));
  }
  return out;
}

template <class T>
const T& as(const void* s) {
  return *static_cast<const T*>(s);
}
}  // namespace dds_json_detail

std::optional<nlohmann::json> wire_to_json(std::string_view type, const void* s) {
  using namespace dds_json_detail;
  if (type == "sensor_msgs::msg::dds_::JointState_") {
    const auto& m = as<sensor_msgs_msg_dds__JointState_>(s);
    return json{{"header", j(m.header)},
                {"name", j(m.name)},
                {"position", j(m.position)},
                {"velocity", j(m.velocity)},
                {"effort", j(m.effort)}};
  }
  if (type == "geometry_msgs::msg::dds_::WrenchStamped_") {
    const auto& m = as<geometry_msgs_msg_dds__WrenchStamped_>(s);
    return json{{"header", j(m.header)}, {"wrench", j(m.wrench)}};
  }
  if (type == "geometry_msgs::msg::dds_::PoseStamped_") {
    const auto& m = as<geometry_msgs_msg_dds__PoseStamped_>(s);
    return json{{"header", j(m.header)}, {"pose", j(m.pose)}};
  }
  if (type == "geometry_msgs::msg::dds_::TwistStamped_") {
    const auto& m = as<geometry_msgs_msg_dds__TwistStamped_>(s);
    return json{{"header", j(m.header)}, {"twist", j(m.twist)}};
  }
  if (type == "geometry_msgs::msg::dds_::Wrench_") return j(as<geometry_msgs_msg_dds__Wrench_>(s));
  if (type == "geometry_msgs::msg::dds_::Pose_") return j(as<geometry_msgs_msg_dds__Pose_>(s));
  if (type == "geometry_msgs::msg::dds_::Twist_") return j(as<geometry_msgs_msg_dds__Twist_>(s));
  if (type == "builtin_interfaces::msg::dds_::Time_")
    return j(as<builtin_interfaces_msg_dds__Time_>(s));
  if (type == "std_msgs::msg::dds_::Header_") return j(as<std_msgs_msg_dds__Header_>(s));
  if (type == "rosgraph_msgs::msg::dds_::Clock_")
    return json{{"clock", j(as<rosgraph_msgs_msg_dds__Clock_>(s).clock)}};
  if (type == "tandem_msgs::msg::dds_::SkeletonFused_") {
    const auto& m = as<tandem_msgs_msg_dds__SkeletonFused_>(s);
    return json{{"header", j(m.header)},
                {"position", arr(m.position)},
                {"orientation", arr(m.orientation)},
                {"valid", arr(m.valid)},
                {"known", m.known},
                {"age", m.age}};
  }
  if (type == "tandem_msgs::msg::dds_::BodyCapsules_") {
    const auto& m = as<tandem_msgs_msg_dds__BodyCapsules_>(s);
    return json{{"header", j(m.header)},
                {"a", arr(m.a)},
                {"b", arr(m.b)},
                {"radius", arr(m.radius)},
                {"valid", arr(m.valid)},
                {"known", m.known},
                {"velocity_a", arr(m.velocity_a)},
                {"velocity_b", arr(m.velocity_b)},
                {"acceleration_a", arr(m.acceleration_a)},
                {"acceleration_b", arr(m.acceleration_b)},
                {"age", arr(m.age)},
                {"radius_rate", arr(m.radius_rate)},
                {"radius_acceleration", arr(m.radius_acceleration)},
                {"guarded", arr(m.guarded)},
                {"guarded_parts", m.guarded_parts},
                {"max_growth", m.max_growth},
                {"guard_tripped", m.guard_tripped}};
  }
  if (type == "tandem_msgs::msg::dds_::SimTick_") {
    const auto& m = as<tandem_msgs_msg_dds__SimTick_>(s);
    return json{{"clock", j(m.clock)}, {"time", m.time},   {"index", m.index},
                {"run", m.run},        {"seed", m.seed},   {"true_radii", m.true_radii},
                {"end", m.end}};
  }
  if (type == "tandem_msgs::msg::dds_::SafetyStatus_") {
    const auto& m = as<tandem_msgs_msg_dds__SafetyStatus_>(s);
    return json{{"header", j(m.header)},
                {"clearance", m.clearance},
                {"safety_distance", m.safety_distance},
                {"speed_scale", m.speed_scale},
                {"person_known", m.person_known},
                {"protective_stop", m.protective_stop}};
  }
  if (type == "tandem_msgs::msg::dds_::IntentionDecision_") {
    const auto& m = as<tandem_msgs_msg_dds__IntentionDecision_>(s);
    return json{{"header", j(m.header)},
                {"target", m.target},
                {"probability", m.probability},
                {"pause", m.pause},
                {"handover", m.handover}};
  }
  if (type == "tandem_msgs::msg::dds_::TaskEvent_") {
    const auto& m = as<tandem_msgs_msg_dds__TaskEvent_>(s);
    return json{{"header", j(m.header)},
                {"task", str(m.task)},
                {"worker", str(m.worker)},
                {"kind", m.kind},
                {"method", str(m.method)},
                {"cycle", m.cycle}};
  }
  const auto entry = [](const tandem_msgs_msg_dds__ScheduleEntry_& e) {
    return json{
        {"task", str(e.task)}, {"worker", str(e.worker)}, {"start", e.start}, {"end", e.end}};
  };
  if (type == "tandem_msgs::msg::dds_::ScheduleEntry_")
    return entry(as<tandem_msgs_msg_dds__ScheduleEntry_>(s));
  if (type == "tandem_msgs::msg::dds_::Schedule_") {
    const auto& m = as<tandem_msgs_msg_dds__Schedule_>(s);
    json entries = json::array();
    for (std::uint32_t i = 0; i < m.entries._length; ++i)
      entries.push_back(entry(m.entries._buffer[i]));
    return json{{"header", j(m.header)}, {"revision", m.revision}, {"entries", entries},
                {"method", str(m.method)},         {"cycle", m.cycle}};
  }
  return std::nullopt;
}

}  // namespace tandem::app
