#include "tandem/runtime/dds_types.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include "geometry_msgs.h"
#include "rosgraph_msgs.h"
#include "sensor_msgs.h"
#include "tandem_msgs.h"

namespace tandem::runtime {

namespace {
const std::array<const dds_topic_descriptor_t*, 20>& wire_types() {
  static const std::array<const dds_topic_descriptor_t*, 20> t = {
      &builtin_interfaces_msg_dds__Time__desc,     &std_msgs_msg_dds__Header__desc,
      &geometry_msgs_msg_dds__WrenchStamped__desc, &geometry_msgs_msg_dds__PoseStamped__desc,
      &geometry_msgs_msg_dds__TwistStamped__desc,  &geometry_msgs_msg_dds__Wrench__desc,
      &geometry_msgs_msg_dds__Pose__desc,          &geometry_msgs_msg_dds__Twist__desc,
      &sensor_msgs_msg_dds__JointState__desc,      &rosgraph_msgs_msg_dds__Clock__desc,
      &tandem_msgs_msg_dds__SkeletonFused__desc,   &tandem_msgs_msg_dds__BodyCapsules__desc,
      &tandem_msgs_msg_dds__SafetyStatus__desc,    &tandem_msgs_msg_dds__IntentionDecision__desc,
      &tandem_msgs_msg_dds__TaskEvent__desc,       &tandem_msgs_msg_dds__ScheduleEntry__desc,
      &tandem_msgs_msg_dds__Schedule__desc,        &tandem_msgs_msg_dds__SimTick__desc,
      &tandem_msgs_msg_dds__CellReport__desc,      &tandem_msgs_msg_dds__SchedulerAnswer__desc,
  };
  return t;
}
}  // namespace

const dds_topic_descriptor_t* find_wire_type(std::string_view type_name) noexcept {
  for (const dds_topic_descriptor_t* d : wire_types())
    if (type_name == d->m_typename) return d;
  return nullptr;
}

std::vector<std::string> wire_type_names() {
  std::vector<std::string> names;
  for (const dds_topic_descriptor_t* d : wire_types()) names.emplace_back(d->m_typename);
  std::sort(names.begin(), names.end());
  return names;
}

std::string ros_topic_name(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) != 0) return dds_topic;
  std::string out = dds_topic.substr(2);  // "rt/x" -> "/x"
  return out;
}

std::string dds_topic_name(const std::string& name) {
  if (name.empty() || name.front() != '/') return name;
  std::string out(name);
  out.insert(0, "rt");
  return out;
}

}  // namespace tandem::runtime
