#include "tandem/app/frame_queue.hpp"

#include <algorithm>

namespace tandem::app {

FrameQueue::FrameQueue(std::size_t max_frames, std::size_t max_bytes, std::size_t max_control)
    : max_frames_(std::max<std::size_t>(1, max_frames)),
      max_bytes_(std::max<std::size_t>(1, max_bytes)),
      max_control_(std::max<std::size_t>(1, max_control)) {}

void FrameQueue::push(OutFrame f) {
  ++counters_.pushed;
  const std::size_t n = f.size();
  if (f.control) {
    if (control_.size() >= max_control_) {
      ++counters_.dropped;
      return;
    }
    bytes_ += n;
    control_.push_back(std::move(f));
  } else {
    if (n > max_bytes_) {  // could never fit: drop it, keep what waits
      ++counters_.dropped;
      return;
    }
    // Oldest first: a live view would rather show the newest state late than old states.
    while (!data_.empty() && (data_.size() + 1 > max_frames_ || bytes_ + n > max_bytes_)) {
      bytes_ -= data_.front().size();
      data_.pop_front();
      ++counters_.dropped;
    }
    bytes_ += n;
    data_.push_back(std::move(f));
  }
  counters_.max_frames_seen = std::max(counters_.max_frames_seen, frames());
  counters_.max_bytes_seen = std::max(counters_.max_bytes_seen, bytes_);
}

std::optional<OutFrame> FrameQueue::pop() {
  std::deque<OutFrame>& q = control_.empty() ? data_ : control_;
  if (q.empty()) return std::nullopt;
  OutFrame f = std::move(q.front());
  q.pop_front();
  bytes_ -= f.size();
  return f;
}

}  // namespace tandem::app
