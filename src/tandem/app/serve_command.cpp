#include "tandem/app/serve_command.hpp"

#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/replay.hpp"
#include "tandem/core/config.hpp"
#include "tandem/runtime/mcap_reader.hpp"


namespace tandem::app {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int) { g_stop = 1; }

}  // namespace

void check_run_folder(const fs::path& folder, const std::string& option) {
  const char* allowed = "a run folder (runs/<scenario>-<time>/ with run.mcap and summary.json)";
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw ConfigError("command line", option, folder.string(), std::string("an existing folder: ") + allowed);
  for (const char* f : {"run.mcap", "summary.json"})
    if (!fs::is_regular_file(folder / f, ec))
      throw ConfigError("command line", option, folder.string(),
                        fmt::format("{} (it has no {})", allowed, f));
}

void install_stop_signals() {
  g_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop != 0; }

int run_serve(const ServeOptions& o) {
  // Everything is checked and read before the port opens.
  if (!(o.speed >= 0.0) || o.speed > 1000.0)
    throw ConfigError("command line", "--speed", fmt::format("{}", o.speed),
                      "0 (no pacing) or a factor of the cell clock in (0, 1000]");
  ReplayLog log;
  std::string scenario;
  if (!o.replay.empty()) {
    check_run_folder(o.replay, "--replay");
    try {
      const runtime::McapReader reader(o.replay / "run.mcap");
      log.channels = reader.channels();
      log.messages = reader.messages();
      try {
        const auto meta = reader.metadata("tandem");
        if (const auto it = meta.find("scenario"); it != meta.end()) scenario = it->second;
      } catch (const std::exception&) {  // no metadata record: the folder's name says enough
        scenario = o.replay.filename().string();
      }
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const ConfigError*>(&e)) throw;
      throw ConfigError("command line", "--replay", o.replay.string(),
                        std::string("a run folder whose run.mcap reads (") + e.what() + ")");
    }
  }

  LiveServerOptions so;
  so.bind = o.bind;
  so.port = o.port;
  so.roots = default_static_roots(o.replay);
  so.metadata["tandem.mode"] = o.replay.empty() ? "page" : "replay";
  if (!o.replay.empty()) {
    so.metadata["tandem.duration_s"] = fmt::format("{}", log.duration_s());
    so.metadata["tandem.scenario"] = scenario;
    so.metadata["tandem.speed"] = fmt::format("{}", o.speed);
  }
  install_stop_signals();
  LiveServer server(so);
  std::cout << listening_line(server, o.json,
                  o.replay.empty() ? std::string("the page")
                                   : fmt::format("{} ({} messages, {:.2f} s, at {}x)",
                                                 o.replay.string(), log.messages.size(),
                                                 log.duration_s(), o.speed))
            << std::endl;

  ReplayOptions ro;
  ro.speed = o.speed;
  ro.loop = o.loop;
  std::optional<Replayer> replayer;
  std::thread streaming;
  if (!o.replay.empty()) {
    replayer.emplace(log, server, ro);
    server.on_replay_control([&](const ReplayControl& c) { replayer->control(c); });
  }
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  while (!stop_requested() && (o.exit_after_s <= 0.0 || elapsed() < o.exit_after_s)) {
    // The replay starts with the first subscription, so a page opened after `serve` sees it all.
    if (replayer && !streaming.joinable() && server.subscribed() > 0)
      streaming = std::thread([&] { replayer->run(); });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (replayer) replayer->stop();
  if (streaming.joinable()) streaming.join();
  server.on_replay_control({});
  std::cout << live_stats_json(server) << std::endl;
  return 0;
}

namespace {
struct ServeCli {
  CLI::App* cmd = nullptr;
  ServeOptions o;
  std::string replay;
};
ServeCli& serve_cli_state() {
  static ServeCli c;
  return c;
}
}  // namespace

void add_serve_command(CLI::App& cli) {
  ServeCli& c = serve_cli_state();
  c.cmd = cli.add_subcommand(
      "serve",
      "serve the live view: our page (web/) and the Foxglove WebSocket protocol v1 on one port\n"
      "(ws://ADDR:PORT/, subprotocol foxglove.websocket.v1; Foxglove Studio connects too);\n"
      "--replay streams a finished run's run.mcap once a client subscribes (docs/live-view.md)");
  c.cmd->add_option("--replay", c.replay, "run folder to stream (with run.mcap and summary.json)");
  c.cmd->add_option("--speed", c.o.speed, "x the cell clock; 0: no pacing (clients may drop)")
      ->capture_default_str();
  c.cmd->add_flag("--loop", c.o.loop, "start the replay over at its end");
  c.cmd->add_option("--port", c.o.port, "TCP port; 0: any free port (printed first)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  c.cmd->add_option("--bind", c.o.bind,
                    "address to listen on (127.0.0.1: this machine only; 0.0.0.0 exposes it)")
      ->capture_default_str();
  c.cmd->add_flag("--json", c.o.json,
                  "first line {\"port\":N,\"url\":...}, last line the counters (JSON)");
  c.cmd->add_option("--exit-after", c.o.exit_after_s, "stop after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
}

std::optional<int> run_serve_command() {
  ServeCli& c = serve_cli_state();
  if (c.cmd == nullptr || !*c.cmd) return std::nullopt;
  c.o.replay = c.replay;
  return run_serve(c.o);
}

}  // namespace tandem::app
