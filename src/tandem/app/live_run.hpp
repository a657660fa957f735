#pragma once
/// `tandem run <scenario> --live`: the live server (live_server.hpp) around a scenario run. The
/// server starts first (its address is the first line printed), optionally waits for clients,
/// then the run streams its channels while it runs, paced to real time (RunOptions::live);
/// afterwards the server's counters and the pacing figures come as one JSON line.

#include <filesystem>
#include <string>

#include "tandem/app/scenario_runner.hpp"

namespace tandem::app {

struct LiveRunOptions {
  int port = 8765;  ///< 0: any free port
  std::string bind = "127.0.0.1";
  bool json = false;             ///< first line {"port","url"} instead of a sentence
  int wait_clients = 0;          ///< wait for this many subscribed clients before the run
  double wait_timeout_s = 60.0;  ///< at most this long (then run anyway)
  double pace = 1.0;             ///< x real time
  /// Latency measurements: write channel, log time and wall time (ns) of every message the
  /// server got to this CSV (empty: none).
  std::filesystem::path tap_times_csv;
};

struct LiveRunResult {
  RunResult run;
  std::string stats_json;  ///< {"live":{pacing...},"server":{counters...}}
};

LiveRunResult run_live(const Scenario& s, RunOptions o, const LiveRunOptions& l);

}  // namespace tandem::app
