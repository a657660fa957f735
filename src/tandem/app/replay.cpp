#include "tandem/app/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace tandem::app {

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

double ReplayLog::duration_s() const {
  return messages.empty() ? 0.0 : static_cast<double>(messages.back().log_time_ns) * 1e-9;
}

Replayer::Replayer(const ReplayLog& log, runtime::LogSink& sink, ReplayOptions options)
    : log_(log), sink_(sink), options_(options) {
  for (const runtime::LogChannel& c : log_.channels) sink_.add_channel(c);
}

std::uint64_t Replayer::log_time_at_locked() const {
  if (pos_ < log_.messages.size()) return log_.messages[pos_].log_time_ns;
  return log_.messages.empty() ? 0 : log_.messages.back().log_time_ns + 1;
}

void Replayer::reanchor_locked() {
  anchor_wall_ns_ = steady_now_ns();
  anchor_log_ns_ = log_time_at_locked();
}

void Replayer::run() {
  std::unique_lock lock(mutex_);
  reanchor_locked();
  const std::size_t n = log_.messages.size();
  while (!stopping_) {
    if (pos_ >= n && options_.loop && n > 0) {
      pos_ = 0;
      reanchor_locked();
      continue;
    }
    const bool may_write = paused_ ? stepping_ && pos_ < n &&
                                         log_.messages[pos_].log_time_ns < step_until_ns_
                                   : pos_ < n;
    if (!may_write) {
      stepping_ = false;
      cv_.wait(lock);  // a control or stop() wakes it
      continue;
    }
    const runtime::LogMessage& m = log_.messages[pos_];
    if (!paused_ && options_.speed > 0.0) {
      const double ahead_ns =
          static_cast<double>(static_cast<std::int64_t>(m.log_time_ns - anchor_log_ns_)) /
          options_.speed;
      const std::int64_t due = anchor_wall_ns_ + std::llround(ahead_ns);
      if (steady_now_ns() < due) {
        cv_.wait_until(lock, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due)));
        continue;  // re-check: a control may have moved pos_
      }
    }
    ++pos_;
    ++written_;
    lock.unlock();
    sink_.write(m);  // outside the lock: the sink may take its own
    lock.lock();
  }
}

void Replayer::stop() {
  std::lock_guard g(mutex_);
  stopping_ = true;
  cv_.notify_all();
}

void Replayer::control(const ReplayControl& c) {
  std::lock_guard g(mutex_);
  switch (c.action) {
    case ReplayControl::Action::pause:
      paused_ = true;
      stepping_ = false;
      break;
    case ReplayControl::Action::resume:
      paused_ = false;
      stepping_ = false;
      reanchor_locked();
      break;
    case ReplayControl::Action::step:
      if (paused_) {
        step_until_ns_ = log_time_at_locked() + static_cast<std::uint64_t>(options_.step_s * 1e9);
        stepping_ = true;
      }
      break;
    case ReplayControl::Action::seek: {
      const auto t = static_cast<std::uint64_t>(std::llround(std::max(0.0, c.time_s) * 1e9));
      const auto it = std::lower_bound(
          log_.messages.begin(), log_.messages.end(), t,
          [](const runtime::LogMessage& m, std::uint64_t x) { return m.log_time_ns < x; });
      pos_ = static_cast<std::size_t>(it - log_.messages.begin());
      reanchor_locked();
      if (paused_) {
        step_until_ns_ = t + static_cast<std::uint64_t>(options_.step_s * 1e9);
        stepping_ = true;
      }
      break;
    }
  }
  cv_.notify_all();
}

std::uint64_t Replayer::written() const {
  std::lock_guard g(mutex_);
  return written_;
}

bool Replayer::at_end() const {
  std::lock_guard g(mutex_);
  return !options_.loop && pos_ >= log_.messages.size();
}

}  // namespace tandem::app
