#pragma once
/// RecorderTap: a non-real-time thread that hands each row a Recorder commits to a callback
/// while the loop records (the live view's tap: the callback encodes the row and writes it to
/// the live server). The loop is untouched: it records as always, and the tap only reads rows
/// already committed (Recorder's release/acquire on committed()), every `interval`. Rows must
/// stay held while the tap reads them: a Recorder with room for the whole run and no
/// RecorderWriter (the runners' traces). A slow callback delays the tap, never the loop.

#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>

#include "tandem/runtime/recorder.hpp"

namespace tandem::runtime {

class RecorderTap {
 public:
  using OnRow = std::function<void(const Recorder&, std::size_t row)>;
  /// Not owned; `recorder` must outlive the tap. interval: s between looks, > 0 (ConfigError).
  RecorderTap(const Recorder& recorder, OnRow on_row, double interval = 0.005);
  ~RecorderTap();
  RecorderTap(const RecorderTap&) = delete;
  RecorderTap& operator=(const RecorderTap&) = delete;

  void start();
  /// Joins the thread, then hands over the rows committed since its last look. Call after the
  /// loop has committed its last row (or not: that row is then left out). Idempotent.
  void stop();
  std::size_t rows_tapped() const noexcept { return next_.load(std::memory_order_relaxed); }

 private:
  void take() noexcept;

  const Recorder& recorder_;
  OnRow on_row_;
  double interval_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> next_{0};
};

}  // namespace tandem::runtime
