#pragma once
/// `tandem topics` and `tandem echo <topic>`: inspect a running cell (or any DDS / ROS 2
/// system on the domain) over Cyclone DDS. topics lists what discovery sees (topic, type,
/// writers, readers); echo waits for a writer of the topic, subscribes with its reliability
/// and durability, and prints each sample as one JSON line (the ROS 2 message's fields).
/// Both take --domain (default ROS_DOMAIN_ID, else 0) and --dds-config (default
/// CYCLONEDDS_URI, else the shipped loopback configuration). Exit codes: 0 ok, 1 nothing
/// (or too little) received in time, 2 bad input.

#include <optional>

#include <CLI/CLI.hpp>

namespace tandem::app {

void add_dds_commands(CLI::App& cli);
/// After parsing: runs the chosen DDS command and returns its exit code, or nullopt.
std::optional<int> run_dds_command();

}  // namespace tandem::app
