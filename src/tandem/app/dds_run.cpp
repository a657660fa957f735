#include "tandem/app/dds_run.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "tandem/core/config.hpp"

namespace tandem::app {

namespace {
runtime::DdsParams dds_params(const Scenario& s, const DdsRunOptions& o) {
  if (s.type == "scheduling")
    throw ConfigError("--dds", "scenario type", s.type,
                      "a scenario with a robot loop (not scheduling)");
  if (!(o.rate > 0.0)) throw ConfigError("--dds-rate", "rate", fmt::format("{}", o.rate), "> 0 Hz");
  runtime::DdsParams p;
  p.domain_id = o.domain ? *o.domain : runtime::domain_id_from_env();
  p.config = o.config;
  return p;
}

Pose flange_to_tcp(const Scenario& s) {
  return s.robot_description.flange_to_tool_mount() *
         (s.tool_description ? s.tool_description->tcp : Pose());
}

runtime::CellStatePublisherParams publisher_params(const Scenario& s, const DdsRunOptions& o) {
  runtime::CellStatePublisherParams p;
  p.qos.lease = o.lease;
  for (const auto& j : s.robot_description.joints) p.joint_names.push_back(j.name);
  p.queue = 256;
  return p;
}
}  // namespace

DdsRunPublisher::DdsRunPublisher(const Scenario& s, const DdsRunOptions& o)
    : participant_(dds_params(s, o)),
      kin_(s.robot_description, flange_to_tcp(s)),
      publisher_(participant_, publisher_params(s, o)),
      tap_(publisher_, o.rate, &kin_),
      rate_(o.rate),
      wait_readers_(o.wait_readers),
      wait_timeout_(o.wait_timeout) {}

void DdsRunPublisher::wait_for_readers() const {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_timeout_);
  while (publisher_.joint_states().matched() < static_cast<std::uint32_t>(wait_readers_)) {
    if (std::chrono::steady_clock::now() > end)
      throw std::runtime_error(
          fmt::format("--dds-wait-readers: {} of {} readers of rt/joint_states within {:g} s",
                      publisher_.joint_states().matched(), wait_readers_, wait_timeout_));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

nlohmann::json DdsRunPublisher::summary() const {
  return {{"domain", participant_.domain_id()},     {"rate_hz", rate_},
          {"states_pushed", publisher_.pushed()},   {"states_published", publisher_.published()},
          {"states_dropped", publisher_.dropped()}, {"write_errors", publisher_.write_errors()}};
}

}  // namespace tandem::app
