#include "tandem/app/dds_run.hpp"

#include <chrono>
#include <iostream>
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

std::unique_ptr<runtime::CellEventPublisher> make_cell_event_publisher(const runtime::DdsParticipant& participant,
                                                                       const Scenario& s, double lease,
                                                                       bool events, bool schedules) {
  runtime::CellEventPublisherParams p;
  if (s.task_model) {
    for (const auto& t : s.task_model->tasks) p.tasks.push_back(t.name);
    for (const auto& w : s.task_model->workers) p.workers.push_back(w.name);
  }
  p.methods = s.cell_assembly.methods;
  p.lease = lease;
  p.events = events;
  p.schedules = schedules;
  return std::make_unique<runtime::CellEventPublisher>(participant, p);
}

DdsRunPublisher::DdsRunPublisher(const Scenario& s, const DdsRunOptions& o)
    : participant_(dds_params(s, o)),
      kin_(s.robot_description, flange_to_tcp(s)),
      publisher_(participant_, publisher_params(s, o)),
      tap_(publisher_, o.rate, &kin_),
      events_(s.type == "cell_assembly" ? make_cell_event_publisher(participant_, s, o.lease) : nullptr),
      rate_(o.rate),
      linger_(o.linger),
      wait_readers_(o.wait_readers),
      wait_timeout_(o.wait_timeout) {}

void DdsRunPublisher::stop() {
  publisher_.stop();
  if (events_) events_->stop();
}

void DdsRunPublisher::linger() const {
  if (!(linger_ > 0.0)) return;
  std::cerr << fmt::format("dds: lingering {:g} s", linger_) << std::endl;
  std::this_thread::sleep_for(std::chrono::duration<double>(linger_));
}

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
  nlohmann::json j = {{"domain", participant_.domain_id()},     {"rate_hz", rate_},
                      {"states_pushed", publisher_.pushed()},   {"states_published", publisher_.published()},
                      {"states_dropped", publisher_.dropped()}, {"write_errors", publisher_.write_errors()}};
  if (events_) {
    j["events"] = events_->events_published();
    j["schedules"] = events_->schedules_published();
    j["event_drops"] = events_->dropped();
    j["write_errors"] = publisher_.write_errors() + events_->write_errors();
  }
  return j;
}

}  // namespace tandem::app
