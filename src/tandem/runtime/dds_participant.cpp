#include "tandem/runtime/dds_participant.hpp"

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/core/config.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::runtime {

namespace fs = std::filesystem;

namespace {
// RTPS port mapping: 7400 + 250 x domain + offsets must stay below 65536.
constexpr int kMaxDomainId = 232;

// Domains this process created, by id. Never deleted before exit: a domain is shared by every
// participant on its id, and deleting it would delete their entities too.
std::mutex& domains_mutex() {
  static std::mutex m;
  return m;
}
std::map<int, dds_entity_t>& domains() {
  static std::map<int, dds_entity_t> d;
  return d;
}
}  // namespace

fs::path loopback_config() {
  return model::data_dir() / "interfaces" / "cyclonedds" / "loopback.xml";
}

int domain_id_from_env() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > kMaxDomainId)
    throw ConfigError("environment", "ROS_DOMAIN_ID", env,
                      fmt::format("an integer 0..{}", kMaxDomainId));
  return static_cast<int>(v);
}

dds_return_t dds_check(dds_return_t rc, const char* what) {
  if (rc < 0) throw std::runtime_error(fmt::format("{}: {}", what, dds_strretcode(rc)));
  return rc;
}

DdsEntity& DdsEntity::operator=(DdsEntity&& o) noexcept {
  if (this != &o) {
    reset();
    e_ = o.e_;
    o.e_ = 0;
  }
  return *this;
}

void DdsEntity::reset() noexcept {
  if (e_ > 0) dds_delete(e_);
  e_ = 0;
}

DdsParticipant::DdsParticipant(const DdsParams& p) : domain_id_(p.domain_id) {
  if (p.domain_id < 0 || p.domain_id > kMaxDomainId)
    throw ConfigError("", "domain id", std::to_string(p.domain_id),
                      fmt::format("0..{}", kMaxDomainId));
  fs::path file = p.config;
  const char* env = std::getenv("CYCLONEDDS_URI");
  const bool use_env = file.empty() && env != nullptr && *env != '\0';
  if (!use_env && file.empty()) file = loopback_config();
  if (!use_env) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw ConfigError(file.string(), "config", file.string(), "an existing Cyclone DDS XML file");
    file = fs::absolute(file);
    config_ = file.string();
  } else {
    config_ = std::string("CYCLONEDDS_URI=") + env;
  }
  {
    const std::lock_guard<std::mutex> lock(domains_mutex());
    if (!use_env && domains().count(p.domain_id) == 0) {
      const std::string uri = "file://" + file.string();
      const dds_entity_t d =
          dds_create_domain(static_cast<dds_domainid_t>(p.domain_id), uri.c_str());
      // PRECONDITION_NOT_MET: the domain exists already (created by a participant without us).
      if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET)
        throw std::runtime_error(
            fmt::format("Cyclone DDS refused the configuration {} for domain {}: {}", file.string(),
                        p.domain_id, dds_strretcode(d)));
      domains()[p.domain_id] = d;
    }
  }
  const dds_entity_t e =
      dds_create_participant(static_cast<dds_domainid_t>(p.domain_id), nullptr, nullptr);
  if (e < 0)
    throw std::runtime_error(fmt::format("Cyclone DDS: no participant on domain {} ({}): {}",
                                         p.domain_id, config_, dds_strretcode(e)));
  participant_ = DdsEntity(e);
}

}  // namespace tandem::runtime
