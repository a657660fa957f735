#pragma once
/// A preallocated recorder of named signals: the channels are declared before the run, the rows
/// go into one buffer sized at start, so recording in the real-time loop never allocates. The
/// buffer is drained after the run (SimExecutor) or by a writer thread into the run folder as
/// CSV: one header row, then one row per sample, values as "%.9g" and "nan" for unset ones
/// (the format app::SignalLog writes, so ported runners keep byte-identical signals.csv).
///
/// One writer (the loop). drain() may run on another thread (the writer thread, see
/// recorder_writer.hpp) while the loop records: it writes only committed rows (each row is
/// committed by the next new_row(), the last one by commit()). The buffer is a ring: a drained
/// row's slot takes a later row, so a long run needs `capacity` rows of memory, not the whole
/// run's; a row that finds every slot holding a row not drained yet is dropped and counted
/// (the loop never waits for the writer). Without a writer that is every row after the first
/// `capacity`, as before. The readers of whole channels (values, write_csv) run after the loop,
/// while every row is still held (nothing overwritten).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace tandem::runtime {

class Recorder {
 public:
  /// Declares the channels and preallocates `capacity` rows (not real-time).
  Recorder(std::vector<std::string> channels, std::size_t capacity);

  // -------- real-time side
  /// Starts a row, every channel NaN until set; false (and the row counted as dropped) when the
  /// buffer is full.
  bool new_row() noexcept;
  /// Sets a channel of the current row; ignored after a dropped new_row or out of range.
  void set(std::size_t channel, double value) noexcept {
    if (writing_ && channel < width_) data_[slot(rows_ - 1) + channel] = value;
  }
  /// A whole row at once (values in channel order, at most width()).
  bool add_row(const double* values, std::size_t n) noexcept;
  /// Commits the row being written (new_row() commits the previous one itself).
  void commit() noexcept { committed_.store(rows_, std::memory_order_release); }

  // -------- after the run (or the writer thread)
  std::size_t rows() const noexcept { return rows_; }  ///< rows recorded (not dropped)
  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t width() const noexcept { return width_; }
  /// Rows refused because the buffer was full (any thread may read it).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  const std::vector<std::string>& channels() const noexcept { return channels_; }
  std::size_t channel(const std::string& name) const;  ///< throws std::out_of_range
  /// A held row: one not drained yet, or any row while nothing was overwritten.
  double at(std::size_t row, std::size_t channel) const noexcept { return data_[slot(row) + channel]; }
  /// Every sample of a channel (for plots). Throws std::logic_error once rows were overwritten.
  std::vector<double> values(const std::string& name) const;
  /// Writes every row to a new CSV file; throws std::runtime_error naming the path on failure,
  /// std::logic_error once rows were overwritten (then the drained CSV is the record).
  void write_csv(const std::filesystem::path& path) const;
  /// Appends the committed rows not written yet to `path` (with the header on the first call)
  /// and marks them drained: for a writer thread at checkpoints, or after the run (commit()
  /// first). Returns the rows written.
  std::size_t drain(const std::filesystem::path& path);
  /// The same into an open stream (no header: write_header() first); marks the rows drained,
  /// which frees their slots for the loop. Returns the rows written.
  std::size_t drain(std::ostream& out);
  void write_header(std::ostream& out) const;
  std::size_t committed() const noexcept { return committed_.load(std::memory_order_acquire); }
  std::size_t drained() const noexcept { return drained_.load(std::memory_order_acquire); }

 private:
  std::size_t slot(std::size_t row) const noexcept { return (row % capacity_) * width_; }
  void check_held(const char* what) const;

  std::vector<std::string> channels_;
  std::size_t width_;
  std::size_t capacity_;
  std::vector<double> data_;
  std::size_t rows_ = 0;  // the loop's count; row k lives in slot k % capacity
  std::atomic<std::size_t> committed_{0};  // rows complete, visible to drain()
  std::atomic<std::size_t> drained_{0};    // rows written out, their slots free for the loop
  std::atomic<std::uint64_t> dropped_{0};
  bool writing_ = false;
};

}  // namespace tandem::runtime
