#pragma once
/// What is on the DDS domain, from Cyclone's built-in discovery topics (DCPSPublication,
/// DCPSSubscription): every writer and reader of every participant seen, with its topic, type
/// and QoS, Tandem's own processes or not (a Fast DDS or ROS 2 node too), except the asking
/// participant's own (its discovery readers). Not real-time.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tandem/runtime/dds_participant.hpp"
#include "tandem/runtime/dds_qos.hpp"

namespace tandem::runtime {

struct DdsEndpointInfo {
  std::string topic;   ///< DDS topic name, e.g. rt/joint_states
  std::string type;    ///< DDS type name, e.g. sensor_msgs::msg::dds_::JointState_
  bool writer = true;  ///< false: a reader
  DdsReliability reliability = DdsReliability::best_effort;
  DdsDurability durability = DdsDurability::volatile_;
  std::string participant;  ///< the participant's GUID prefix, hex
};

/// One topic: its type (the first endpoint's; differing types are listed in `types`) and the
/// number of writers and readers.
struct DdsTopicInfo {
  std::string topic;
  std::vector<std::string> types;
  int writers = 0;
  int readers = 0;
};

class DdsDiscovery {
 public:
  explicit DdsDiscovery(const DdsParticipant& participant);
  /// Takes what discovery has reported so far (alive endpoints only), waiting up to `seconds`
  /// for news.
  void update(double seconds);
  const std::vector<DdsEndpointInfo>& endpoints() const noexcept { return endpoints_; }
  /// By topic name, sorted.
  std::vector<DdsTopicInfo> topics() const;
  /// The first writer of `topic` seen, after waiting up to `seconds` for one.
  std::optional<DdsEndpointInfo> wait_for_writer(const std::string& topic, double seconds);

 private:
  void take(dds_entity_t reader, bool writer);
  DdsEntity publications_, subscriptions_, waitset_;
  std::vector<DdsEndpointInfo> endpoints_;
  std::vector<std::uint64_t> keys_;  // one per endpoint, to replace on news and drop on disposal
  std::string own_;                  // our participant's GUID prefix: its endpoints are left out
};

}  // namespace tandem::runtime
