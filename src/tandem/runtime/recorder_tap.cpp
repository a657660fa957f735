#include "tandem/runtime/recorder_tap.hpp"

#include <chrono>
#include <cmath>
#include <string>

#include "tandem/core/config.hpp"

namespace tandem::runtime {

RecorderTap::RecorderTap(const Recorder& recorder, OnRow on_row, double interval)
    : recorder_(recorder), on_row_(std::move(on_row)), interval_(interval) {
  if (!(interval > 0.0) || !std::isfinite(interval))
    throw ConfigError("RecorderTap", "interval", std::to_string(interval), "> 0 s");
}

RecorderTap::~RecorderTap() { stop(); }

void RecorderTap::start() {
  stop_.store(false);
  thread_ = std::thread([this] {
    const auto every = std::chrono::duration<double>(interval_);
    while (!stop_.load(std::memory_order_relaxed)) {
      take();
      std::this_thread::sleep_for(every);
    }
  });
}

void RecorderTap::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true);
  thread_.join();
  take();
}

void RecorderTap::take() noexcept {
  const std::size_t committed = recorder_.committed();
  std::size_t k = next_.load(std::memory_order_relaxed);
  for (; k < committed; ++k) {
    try {
      on_row_(recorder_, k);
    } catch (...) {  // a failing encoder loses its row, not the run
    }
  }
  next_.store(k, std::memory_order_relaxed);
}

}  // namespace tandem::runtime
