#include "tandem/runtime/recorder_writer.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "tandem/core/config.hpp"

namespace tandem::runtime {

RecorderWriter::RecorderWriter(Recorder& recorder, std::filesystem::path csv, double interval)
    : recorder_(recorder), path_(std::move(csv)), interval_(interval) {
  if (!(interval_ > 0.0) || !std::isfinite(interval_))
    throw ConfigError("RecorderWriter", "interval", std::to_string(interval_), "> 0 s");
}

RecorderWriter::~RecorderWriter() { stop(); }

void RecorderWriter::start() {
  if (running()) return;
  out_.open(path_, std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
  recorder_.write_header(out_);
  out_.flush();
  // A wake-up left over from the last stop() (the thread was draining when it came).
  while (wake_.try_acquire()) {
  }
  stop_ = false;
  failed_ = false;
  error_.clear();
  const auto every = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(interval_));
  thread_ = std::thread([this, every] {
    while (!stop_.load(std::memory_order_acquire)) {
      (void)wake_.try_acquire_for(every);  // woken early by stop()
      drain_once();
    }
  });
}

void RecorderWriter::drain_once() noexcept {
  if (failed_.load(std::memory_order_relaxed)) return;
  try {
    const std::size_t n = recorder_.drain(out_);
    out_.flush();
    if (!out_) throw std::runtime_error("error while writing " + path_.string());
    rows_.fetch_add(n, std::memory_order_relaxed);
    drains_.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true, std::memory_order_relaxed);
  }
}

void RecorderWriter::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  wake_.release();
  thread_.join();
  recorder_.commit();  // the loop has ended: its last row is complete
  drain_once();
  out_.close();
}

}  // namespace tandem::runtime
