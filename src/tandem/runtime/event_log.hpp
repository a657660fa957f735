#pragma once
/// A fixed-size log of the cell's events (faults, mode changes, overruns, watchdog stops),
/// written from the real-time loop without allocating: each event is a time, a kind, a value and
/// a static text. Once full, later events are counted but not stored (the first ones are the
/// ones that explain a run). One writer thread; read it after the run or from the same thread.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tandem::runtime {

struct Event {
  double time = 0.0;          ///< s, cell time (a controller's fault: its own clock, app/controller_events.hpp)
  const char* kind = "";      ///< static string: "driver_fault", "overrun", "watchdog_stop", ...
  const char* detail = "";    ///< static string: e.g. the fault's name
  double value = 0.0;         ///< a number that goes with it (e.g. the overrun in s)
};

class EventLog {
 public:
  /// Storage for `capacity` events, allocated here (not in the loop).
  explicit EventLog(std::size_t capacity = 1024);
  /// Real-time safe: stores the event, or only counts it when the log is full.
  void add(double time, const char* kind, const char* detail = "", double value = 0.0) noexcept;
  std::size_t size() const noexcept { return size_; }        ///< events stored
  std::uint64_t total() const noexcept { return total_; }    ///< events added, stored or not
  std::uint64_t dropped() const noexcept { return total_ - size_; }
  const Event& operator[](std::size_t i) const noexcept { return events_[i]; }
  /// Stored events of this kind.
  std::size_t count(const char* kind) const noexcept;
  void clear() noexcept { size_ = 0, total_ = 0; }
  /// events.csv of a run folder: time (s), kind, detail, value; the events added but not stored
  /// are counted in a last "dropped" row. Not real-time; std::runtime_error naming the path.
  void write_csv(const std::filesystem::path& path) const;
  /// The first `most` stored events of this kind as "detail at t s, ..." (3 decimals), for a
  /// run's failed-check line. Not real-time.
  std::string first(const char* kind, std::size_t most) const;

 private:
  std::vector<Event> events_;
  std::size_t size_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace tandem::runtime
