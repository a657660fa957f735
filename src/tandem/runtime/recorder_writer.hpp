#pragma once
/// RecorderWriter: the non-real-time thread that drains a Recorder into the run's CSV while the
/// loop records, every `interval`, so a long run holds only the Recorder's ring of rows in
/// memory. The loop never waits for it: when the writer falls behind (a slow disk, a stalled
/// thread) and the ring fills, the loop drops rows and counts them (Recorder::dropped(); the
/// RealtimeExecutor logs a "recorder_drop" event when drops start). The file is the format of
/// Recorder::write_csv (header, then "%.9g"/"nan" rows), so it equals what write_csv would
/// have written had every row fitted.
///
/// RealtimeExecutor::add_recorder() starts and stops one with the executor; standalone:
/// start() before the loop, stop() after it (the loop's thread joined: stop() commits the last
/// row). Not real-time.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <semaphore>
#include <string>
#include <thread>

#include "tandem/runtime/recorder.hpp"

namespace tandem::runtime {

class RecorderWriter {
 public:
  /// Not owned; `recorder` must outlive the writer. interval: s between drains, > 0
  /// (ConfigError otherwise).
  RecorderWriter(Recorder& recorder, std::filesystem::path csv, double interval = 0.05);
  ~RecorderWriter();
  RecorderWriter(const RecorderWriter&) = delete;
  RecorderWriter& operator=(const RecorderWriter&) = delete;

  /// Creates (truncates) the CSV, writes the header and starts the thread; throws
  /// std::runtime_error naming the path if the file cannot be written.
  void start();
  /// Wakes and joins the thread, then commits the recorder's last row and drains the rest, and
  /// closes the file. Call it after the loop that records has ended. Idempotent.
  void stop();
  bool running() const noexcept { return thread_.joinable(); }

  Recorder& recorder() noexcept { return recorder_; }
  const std::filesystem::path& path() const noexcept { return path_; }
  /// Rows in the file so far (any thread may read it).
  std::uint64_t rows_written() const noexcept { return rows_.load(std::memory_order_relaxed); }
  std::uint64_t drains() const noexcept { return drains_.load(std::memory_order_relaxed); }
  /// Empty, or why writing failed (after stop()); the thread then stops draining.
  const std::string& error() const noexcept { return error_; }

 private:
  void drain_once() noexcept;

  Recorder& recorder_;
  std::filesystem::path path_;
  double interval_;
  std::ofstream out_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::binary_semaphore wake_{0};
  std::atomic<std::uint64_t> rows_{0}, drains_{0};
  std::atomic<bool> failed_{false};
  std::string error_;
};

}  // namespace tandem::runtime
