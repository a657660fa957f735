#pragma once
/// Streams a finished run's log (its channels and messages, in log-time order) into a LogSink
/// at X times the cell clock, the way `tandem serve --replay` feeds the live server. Controls
/// (the page's `tandem.replay` message) pause, resume, step (20 ms of cell time while paused)
/// and seek (keeps paused or playing; a paused seek sends the 20 ms at the new time). At the end
/// it waits for a seek, or starts over with `loop`.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

#include "tandem/app/live_server.hpp"
#include "tandem/runtime/log_channel.hpp"

namespace tandem::app {

struct ReplayLog {
  std::vector<runtime::LogChannel> channels;
  std::vector<runtime::LogMessage> messages;  ///< sorted by log_time_ns
  double duration_s() const;                  ///< log time of the last message, s
};

struct ReplayOptions {
  double speed = 1.0;  ///< x cell time; 0: no pacing at all (as fast as the sink takes them)
  bool loop = false;   ///< start over at the end
  double step_s = 0.02;  ///< what one step sends while paused, s of cell time
};

class Replayer {
 public:
  /// Neither owned; both must outlive the replayer. Adds the channels to the sink.
  Replayer(const ReplayLog& log, runtime::LogSink& sink, ReplayOptions options);

  /// Streams until stop(); blocks. Call once, from the thread that streams.
  void run();
  void stop();
  /// From any thread (the server's io thread).
  void control(const ReplayControl& c);

  std::uint64_t written() const;  ///< messages written so far
  bool at_end() const;           ///< the last message written (and not looping)

 private:
  void reanchor_locked();
  std::uint64_t log_time_at_locked() const;

  const ReplayLog& log_;
  runtime::LogSink& sink_;
  ReplayOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t pos_ = 0;
  bool paused_ = false, stopping_ = false;
  std::uint64_t step_until_ns_ = 0;  ///< paused: write messages before this log time
  bool stepping_ = false;
  std::int64_t anchor_wall_ns_ = 0;  ///< steady clock when anchor_log_ns_ is due
  std::uint64_t anchor_log_ns_ = 0;
  std::uint64_t written_ = 0;
};

}  // namespace tandem::app
