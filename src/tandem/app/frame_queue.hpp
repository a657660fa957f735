#pragma once
/// One live client's outgoing frames, bounded: at most `max_frames` frames and `max_bytes`
/// payload bytes wait. Data frames (the channels' messages) are dropped oldest first when a
/// new one does not fit, and counted; control frames (serverInfo, advertise, status) are never
/// dropped for data but have their own small bound, past which they are dropped and counted
/// too. So a client that stops reading costs at most the bound, and push() never waits.
/// Not thread-safe: the live server guards each queue with its lock.

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace tandem::app {

struct OutFrame {
  bool binary = false;  ///< websocket binary (message data) or text (JSON control) frame
  bool control = false;
  std::array<unsigned char, 13> header{};  ///< binary message data: opcode, sub id, log time
  std::size_t header_size = 0;
  std::shared_ptr<const std::string> payload;  ///< shared by every client that gets it
  std::uint64_t tap_ns = 0;  ///< steady clock when the sink got the message (latency checks)
  std::size_t size() const { return header_size + (payload ? payload->size() : 0); }
};

struct FrameQueueCounters {
  std::uint64_t pushed = 0;
  std::uint64_t dropped = 0;  ///< frames dropped (data and control)
  std::size_t max_frames_seen = 0, max_bytes_seen = 0;
};

class FrameQueue {
 public:
  /// Bounds below 1 count as 1.
  FrameQueue(std::size_t max_frames, std::size_t max_bytes, std::size_t max_control = 256);

  /// Queues `f`; drops the oldest data frames until it fits (or `f` itself if it cannot).
  void push(OutFrame f);
  /// The next frame to send: control frames first, then data in order.
  std::optional<OutFrame> pop();
  bool empty() const { return control_.empty() && data_.empty(); }
  std::size_t frames() const { return control_.size() + data_.size(); }
  std::size_t bytes() const { return bytes_; }
  const FrameQueueCounters& counters() const { return counters_; }

 private:
  std::size_t max_frames_, max_bytes_, max_control_;
  std::deque<OutFrame> control_, data_;
  std::size_t bytes_ = 0;
  FrameQueueCounters counters_;
};

}  // namespace tandem::app
