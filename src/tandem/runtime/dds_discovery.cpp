#include "tandem/runtime/dds_discovery.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <fmt/format.h>

namespace tandem::runtime {

namespace {
std::string guid_prefix(const dds_guid_t& g) {
  std::string s;
  for (int i = 0; i < 12; ++i) s += fmt::format("{:02x}", g.v[i]);
  return s;
}
}  // namespace

DdsDiscovery::DdsDiscovery(const DdsParticipant& participant) {
  dds_guid_t own{};
  dds_check(dds_get_guid(participant.handle(), &own), "participant GUID");
  own_ = guid_prefix(own);
  publications_ = DdsEntity(dds_check(
      dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      "reader of DCPSPublication"));
  subscriptions_ = DdsEntity(dds_check(
      dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
      "reader of DCPSSubscription"));
  waitset_ = DdsEntity(dds_check(dds_create_waitset(participant.handle()), "waitset"));
  for (dds_entity_t r : {publications_.get(), subscriptions_.get()}) {
    dds_check(dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS), "status mask");
    dds_check(dds_waitset_attach(waitset_.get(), r, r), "waitset attach");
  }
}

void DdsDiscovery::take(dds_entity_t reader, bool writer) {
  constexpr int kBatch = 32;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      const std::uint64_t key = infos[i].instance_handle;
      const auto it = std::find(keys_.begin(), keys_.end(), key);
      const bool alive = infos[i].instance_state == DDS_IST_ALIVE;
      if (!alive || !infos[i].valid_data) {
        if (!alive && it != keys_.end()) {
          endpoints_.erase(endpoints_.begin() + (it - keys_.begin()));
          keys_.erase(it);
        }
        continue;
      }
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      DdsEndpointInfo info;
      info.topic = e->topic_name != nullptr ? e->topic_name : "";
      info.type = e->type_name != nullptr ? e->type_name : "";
      info.writer = writer;
      info.participant = guid_prefix(e->participant_key);
      if (info.participant == own_) continue;
      dds_reliability_kind_t rel;
      dds_duration_t blocking;
      if (e->qos != nullptr && dds_qget_reliability(e->qos, &rel, &blocking))
        info.reliability = rel == DDS_RELIABILITY_RELIABLE ? DdsReliability::reliable
                                                           : DdsReliability::best_effort;
      dds_durability_kind_t dur;
      if (e->qos != nullptr && dds_qget_durability(e->qos, &dur))
        info.durability = dur == DDS_DURABILITY_VOLATILE ? DdsDurability::volatile_
                                                         : DdsDurability::transient_local;
      if (it != keys_.end()) {
        endpoints_[static_cast<std::size_t>(it - keys_.begin())] = info;
      } else {
        keys_.push_back(key);
        endpoints_.push_back(info);
      }
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

void DdsDiscovery::update(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    take(publications_.get(), true);
    take(subscriptions_.get(), false);
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) return;
    dds_waitset_wait(waitset_.get(), nullptr, 0, static_cast<dds_duration_t>(left * 1e9));
  }
}

std::vector<DdsTopicInfo> DdsDiscovery::topics() const {
  std::map<std::string, DdsTopicInfo> by_name;
  for (const DdsEndpointInfo& e : endpoints_) {
    DdsTopicInfo& t = by_name[e.topic];
    t.topic = e.topic;
    if (std::find(t.types.begin(), t.types.end(), e.type) == t.types.end())
      t.types.push_back(e.type);
    (e.writer ? t.writers : t.readers) += 1;
  }
  std::vector<DdsTopicInfo> out;
  for (auto& [name, t] : by_name) out.push_back(t);
  return out;
}

std::optional<DdsEndpointInfo> DdsDiscovery::wait_for_writer(const std::string& topic,
                                                             double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    for (const DdsEndpointInfo& e : endpoints_)
      if (e.writer && e.topic == topic) return e;
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) return std::nullopt;
    update(std::min(left, 0.05));
  }
}

}  // namespace tandem::runtime
