#pragma once
/// A received DDS sample of a known wire type (runtime/dds_types.hpp) as JSON, field for field
/// as the ROS 2 message defines it (what `ros2 topic echo` shows, as one JSON object): for
/// `tandem echo`. Doubles keep every digit (nlohmann prints them round-trip exact); NaN and
/// Inf become null.

#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

namespace tandem::app {

/// The sample (a pointer to the idlc struct of `type_name`) as JSON, or nullopt for a type
/// not known here.
std::optional<nlohmann::json> wire_to_json(std::string_view type_name, const void* sample);

}  // namespace tandem::app
