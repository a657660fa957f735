#pragma once
/// The live view's server (`tandem serve`, `tandem run --live`): HTTP and WebSocket on one
/// port, speaking the Foxglove WebSocket protocol v1 (subprotocol `foxglove.websocket.v1`,
/// github.com/foxglove/ws-protocol docs/spec.md): `serverInfo` and `advertise` on connect,
/// client `subscribe`/`unsubscribe`, binary message data frames (opcode 0x01, subscription id
/// u32 LE, log time u64 LE ns, payload), `status` for what it ignored. HTTP GET serves the web
/// root and `/run/<file>` of the served run folder (static_files.hpp: everything else 404).
///
/// It is a runtime::LogSink: write() never waits for a client. Each client has a bounded
/// queue (frame_queue.hpp, oldest data dropped and counted), so a client that stops reading
/// costs at most its bound and never stalls the writer. One io thread does all the network
/// work. Boost.Beast lives in live_server.cpp only (its compile cost, deps.md).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tandem/app/static_files.hpp"
#include "tandem/runtime/log_channel.hpp"

namespace tandem::app {

struct LiveServerOptions {
  std::string bind = "127.0.0.1";  ///< listen address; --bind to expose beyond this machine
  int port = 0;                    ///< 0: any free port (port() tells which)
  StaticRoots roots;               ///< web root and served run folder
  std::string name = "tandem";     ///< serverInfo name
  std::map<std::string, std::string> metadata;  ///< serverInfo metadata
  std::size_t client_queue_frames = 4096;       ///< data frames waiting per client, at most
  std::size_t client_queue_bytes = 8u << 20;    ///< bytes waiting per client, at most
  std::size_t max_client_message = 1u << 20;    ///< a bigger client frame closes that client
  /// Keep the wall-clock time (system clock, ns) of every write() with its channel and log
  /// time, for latency measurements (tap_times()); off in normal runs.
  bool keep_tap_times = false;
};

/// `{"op":"tandem.replay","action":"pause|resume|step|seek","time":s}` from a client.
struct ReplayControl {
  enum class Action : std::uint8_t { pause, resume, step, seek };
  Action action = Action::pause;
  double time_s = 0.0;  ///< seek: cell time to go to, s
};

struct LiveClientStats {
  std::string address;
  std::uint64_t sent = 0;     ///< frames written to the socket
  std::uint64_t dropped = 0;  ///< frames dropped from its queue
  std::size_t max_queued_bytes = 0, max_queued_frames = 0;
  bool open = true;
};

struct LiveServerCounters {
  std::uint64_t clients_accepted = 0;
  std::uint64_t malformed = 0;        ///< client text frames that are not a valid message
  std::uint64_t unknown_ops = 0;      ///< valid JSON with an op this server does not handle
  std::uint64_t unknown_channels = 0; ///< subscribe to a channel id never advertised
  std::uint64_t unknown_subscriptions = 0;  ///< unsubscribe of an id the client never used
  std::uint64_t binary_ignored = 0;   ///< client binary frames (no clientPublish capability)
  std::uint64_t oversized_closed = 0; ///< clients closed for a frame over max_client_message
  std::uint64_t http_requests = 0, http_not_found = 0;
  std::uint64_t frames_sent = 0, frames_dropped = 0;  ///< over all clients
  std::uint64_t messages_written = 0;                 ///< write() calls
};

struct TapTime {
  std::uint16_t channel;
  std::uint64_t log_time_ns;
  std::int64_t wall_ns;  ///< system clock at write()
};

class LiveServer final : public runtime::LogSink {
 public:
  /// Binds and starts the io thread. ConfigError (key `--bind` or `--port`) if it cannot.
  explicit LiveServer(LiveServerOptions options);
  ~LiveServer() override;
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const;
  std::string url() const;  ///< http://ADDR:PORT/

  /// Advertises the channel to every client (and to clients that connect later); the same
  /// channel again is ignored, a changed one advertised again.
  void add_channel(const runtime::LogChannel& channel) override;
  /// Queues the message for every client subscribed to its channel; never waits.
  void write(const runtime::LogMessage& message) override;
  /// Where `tandem.replay` messages go (called on the io thread). Without one they count as
  /// unknown ops.
  void on_replay_control(std::function<void(const ReplayControl&)> handler);

  /// Clients connected now / with at least one subscription.
  std::size_t connected() const;
  std::size_t subscribed() const;
  LiveServerCounters counters() const;
  std::vector<LiveClientStats> clients() const;  ///< every client seen, closed ones too
  std::vector<TapTime> tap_times() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The first line `serve` and `run --live` print: {"port":N,"url":"http://..."} with json, else
/// "serving <what> at <url> (Ctrl-C to stop)".
std::string listening_line(const LiveServer& server, bool json, const std::string& what);

/// The counters and clients as one JSON object text (the final line of `serve` and `--live`).
std::string live_stats_json(const LiveServer& server);

}  // namespace tandem::app
