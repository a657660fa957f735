#include "tandem/app/dds_commands.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/dds_json.hpp"
#include "tandem/core/config.hpp"
#include "tandem/runtime/dds_discovery.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/dds_types.hpp"

namespace tandem::app {

namespace {

struct DdsCli {
  CLI::App* topics = nullptr;
  CLI::App* echo = nullptr;
  std::optional<int> domain;
  std::string config;
  double wait = 1.0;
  bool json = false;
  std::string topic;
  long count = 0;
  double timeout = 0.0;
};
DdsCli& dds_cli() {
  static DdsCli c;
  return c;
}

void add_common(CLI::App* cmd, DdsCli& c) {
  cmd->add_option("--domain", c.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--dds-config", c.config,
                  "Cyclone DDS XML configuration (default: CYCLONEDDS_URI, else the shipped\n"
                  "interfaces/cyclonedds/loopback.xml)");
}

runtime::DdsParams params(const DdsCli& c) {
  runtime::DdsParams p;
  p.domain_id = c.domain ? *c.domain : runtime::domain_id_from_env();
  p.config = c.config;
  return p;
}

const char* qos_name(runtime::DdsReliability r) {
  return r == runtime::DdsReliability::reliable ? "reliable" : "best_effort";
}

int run_topics(const DdsCli& c) {
  const runtime::DdsParticipant participant(params(c));
  runtime::DdsDiscovery discovery(participant);
  discovery.update(c.wait);
  const auto topics = discovery.topics();
  if (c.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& t : topics)
      list.push_back({{"topic", t.topic},
                      {"ros_name", runtime::ros_topic_name(t.topic)},
                      {"types", t.types},
                      {"writers", t.writers},
                      {"readers", t.readers}});
    std::cout << nlohmann::json{{"domain", participant.domain_id()}, {"topics", list}}.dump()
              << std::endl;
    return 0;
  }
  std::cout << fmt::format("domain {} ({}): {} topics after {:g} s of discovery\n",
                           participant.domain_id(), participant.config(), topics.size(), c.wait);
  for (const auto& t : topics) {
    std::string types;
    for (const auto& ty : t.types) types += (types.empty() ? "" : ", ") + ty;
    std::cout << fmt::format("  {:<32} {:<44} {} writer(s), {} reader(s)\n", t.topic, types,
                             t.writers, t.readers);
  }
  return 0;
}

int run_echo(const DdsCli& c) {
  const std::string topic = runtime::dds_topic_name(c.topic);
  const runtime::DdsParticipant participant(params(c));
  const auto start = std::chrono::steady_clock::now();
  const double limit = c.timeout > 0.0 ? c.timeout : 1e9;  // 0: no limit
  const auto left = [&] {
    return limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  runtime::DdsDiscovery discovery(participant);
  const auto writer = discovery.wait_for_writer(topic, limit);
  if (!writer) {
    std::cerr << fmt::format("echo: no writer of {} on domain {} within {:g} s\n", topic,
                             participant.domain_id(), c.timeout);
    return 1;
  }
  const dds_topic_descriptor_t* type = runtime::find_wire_type(writer->type);
  if (type == nullptr) {
    std::cerr << fmt::format(
        "echo: {} has type {}, which tandem does not know (see interfaces/idl/)\n", topic,
        writer->type);
    return 1;
  }
  // The writer's reliability and durability: a reliable, transient-local topic (events) gives
  // its history to a late reader too.
  runtime::DdsQosSpec qos;
  qos.reliability = writer->reliability;
  qos.durability = writer->durability;
  qos.depth = 64;
  runtime::DdsReader reader(participant, *type, topic, qos);
  std::cerr << fmt::format("echo: {} ({}, {}) on domain {}\n", topic, writer->type,
                           qos_name(qos.reliability), participant.domain_id());
  long received = 0;
  while ((c.count == 0 || received < c.count) && left() > 0.0) {
    reader.take(
        [&](const void* sample) {
          if (c.count != 0 && received >= c.count) return;
          const auto j = wire_to_json(writer->type, sample);
          std::cout << (j ? j->dump() : std::string("null")) << '\n' << std::flush;
          ++received;
        },
        std::min(left(), 0.1));
  }
  if (c.count != 0 && received < c.count) {
    std::cerr << fmt::format("echo: {} of {} samples of {} within {:g} s\n", received, c.count,
                             topic, c.timeout);
    return 1;
  }
  return 0;
}

}  // namespace

void add_dds_commands(CLI::App& cli) {
  DdsCli& c = dds_cli();
  c.topics = cli.add_subcommand(
      "topics",
      "list the DDS topics of the domain (a running cell's, a ROS 2 system's): name, type,\n"
      "writers and readers, after --wait s of discovery");
  add_common(c.topics, c);
  c.topics->add_option("--wait", c.wait, "s of discovery before listing")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  c.topics->add_flag("--json", c.json, "print one JSON object on stdout");

  c.echo = cli.add_subcommand(
      "echo",
      "print the samples of one DDS topic as JSON lines (the ROS 2 message's fields), e.g.\n"
      "`tandem echo /joint_states --count 10` (a ROS 2 name /x is the DDS topic rt/x)");
  c.echo->add_option("topic", c.topic, "topic, DDS (rt/joint_states) or ROS 2 (/joint_states) name")
      ->required();
  add_common(c.echo, c);
  c.echo->add_option("--count", c.count, "stop after N samples (0: no limit)")
      ->capture_default_str()
      ->check(CLI::Range(0L, 1'000'000'000L));
  c.echo
      ->add_option("--timeout", c.timeout,
                   "give up after s, waiting for the writer included (0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
}

std::optional<int> run_dds_command() {
  const DdsCli& c = dds_cli();
  if (c.topics != nullptr && *c.topics) return run_topics(c);
  if (c.echo != nullptr && *c.echo) return run_echo(c);
  return std::nullopt;
}

}  // namespace tandem::app
