#pragma once
/// The wire types Tandem knows, by their DDS type name (what discovery reports): the ROS 2
/// ones of interfaces/idl/ and tandem_msgs. For `tandem echo` and `tandem topics`.

#include <dds/dds.h>

#include <string>
#include <string_view>
#include <vector>

namespace tandem::runtime {

/// The idlc descriptor of a type name such as "sensor_msgs::msg::dds_::JointState_", or null.
const dds_topic_descriptor_t* find_wire_type(std::string_view type_name) noexcept;
/// Every known type name, sorted.
std::vector<std::string> wire_type_names();

/// ROS 2 topic name of a DDS topic ("rt/joint_states" -> "/joint_states"); other names as
/// they are.
std::string ros_topic_name(const std::string& dds_topic);
/// The DDS topic of a name given either way ("/joint_states" or "rt/joint_states").
std::string dds_topic_name(const std::string& name);

}  // namespace tandem::runtime
