#pragma once
/// `tandem serve [--replay <run folder>] [--speed X] [--loop] [--port P] [--bind ADDR] [--json]`:
/// the live server (live_server.hpp) with our page (web/) and, with --replay, a finished run
/// streamed from its run.mcap at X times the cell clock once the first client subscribes.
/// Prints where it listens as its first line; on SIGINT/SIGTERM it stops and prints the
/// server's counters as one JSON line. A folder that is not a run folder (no run.mcap or no
/// summary.json) is a ConfigError (exit 2).

#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "tandem/app/live_server.hpp"

namespace tandem::app {

struct ServeOptions {
  std::filesystem::path replay;  ///< run folder; empty: the page only
  double speed = 1.0;            ///< 0: as fast as the server takes them (clients may drop)
  bool loop = false;
  int port = 8765;  ///< Foxglove's default; 0: any free port
  std::string bind = "127.0.0.1";
  bool json = false;
  double exit_after_s = 0.0;  ///< > 0: stop after this long (tests, measurements)
};

/// Checks that `folder` is a run folder (run.mcap and summary.json); ConfigError naming the
/// option otherwise.
void check_run_folder(const std::filesystem::path& folder, const std::string& option);

/// Installs SIGINT/SIGTERM handlers that set a flag; stop_requested() reads it.
void install_stop_signals();
bool stop_requested();

int run_serve(const ServeOptions& o);

void add_serve_command(CLI::App& cli);
std::optional<int> run_serve_command();

}  // namespace tandem::app
