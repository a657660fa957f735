#pragma once
/// A Cyclone DDS domain participant (C API) and the configuration it starts from. The cell's
/// traffic stays on loopback unless told otherwise: without an explicit config file and without
/// CYCLONEDDS_URI, the shipped interfaces/cyclonedds/loopback.xml is used (127.0.0.1 only, no
/// multicast, unicast discovery to 127.0.0.1). Not real-time: everything here may allocate and
/// throw.

#include <dds/dds.h>

#include <filesystem>
#include <string>

namespace tandem::runtime {

/// DDS domain and Cyclone configuration of a process.
struct DdsParams {
  /// 0..232 (RTPS maps it to UDP ports 7400 + 250 x id ...), ROS_DOMAIN_ID's meaning.
  int domain_id = 0;
  /// Cyclone XML configuration file. Empty: CYCLONEDDS_URI when set, else loopback_config().
  std::filesystem::path config;
};

/// interfaces/cyclonedds/loopback.xml under the data directory (model::data_dir()).
std::filesystem::path loopback_config();

/// The domain id of ROS_DOMAIN_ID if set (ConfigError naming it for a bad value), else 0.
int domain_id_from_env();

/// Throws std::runtime_error("<what>: <Cyclone's text>") when rc is a negative return code;
/// returns rc otherwise (entity handles are positive).
dds_return_t dds_check(dds_return_t rc, const char* what);

/// Owns one Cyclone entity (deleted, with its children, on destruction). Movable.
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(dds_entity_t e) noexcept : e_(e) {}
  DdsEntity(DdsEntity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  DdsEntity& operator=(DdsEntity&& o) noexcept;
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;
  ~DdsEntity() { reset(); }
  void reset() noexcept;
  dds_entity_t get() const noexcept { return e_; }
  explicit operator bool() const noexcept { return e_ > 0; }

 private:
  dds_entity_t e_ = 0;
};

class DdsParticipant {
 public:
  /// Creates the domain with the configuration (once per process and domain id: a second
  /// participant on the same id shares it) and a participant on it. ConfigError for a domain
  /// id outside 0..232 or a missing config file; std::runtime_error when Cyclone refuses (the
  /// configuration's own errors are printed by Cyclone on stderr).
  explicit DdsParticipant(const DdsParams& p);
  dds_entity_t handle() const noexcept { return participant_.get(); }
  int domain_id() const noexcept { return domain_id_; }
  /// The configuration in use: a file, or "CYCLONEDDS_URI=..." when the environment's was taken.
  const std::string& config() const noexcept { return config_; }

 private:
  int domain_id_;
  std::string config_;
  DdsEntity participant_;
};

}  // namespace tandem::runtime
