#pragma once
/// `tandem node tracking <scenario>` and `tandem node control <scenario>`: the safety cell as
/// two processes on DDS (tracking_node.hpp, control_node.hpp; docs/distribution.md). Both take
/// --seed, --lockstep, --domain, --dds-config, --lease, --wait; control also --out, --json,
/// --duration. Exit codes: 0 ok, 1 the run's checks failed or the other node was missing or
/// went away (lock-step), 2 bad input.

#include <optional>

#include <CLI/CLI.hpp>

namespace tandem::app {

void add_node_commands(CLI::App& cli);
/// After parsing: runs the chosen node and returns its exit code, or nullopt.
std::optional<int> run_node_command();

}  // namespace tandem::app
