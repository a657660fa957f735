#pragma once
/// A stage is one step of a rate group's fixed order: it wraps an algorithm's real-time
/// update(in, out) and reads the cycle's measurement and writes into its command. The executor
/// (SimExecutor in lock-step with the MuJoCo cell, RealtimeExecutor on a real clock or a
/// driver's packets) runs, every period: driver.read → stages in order → driver.write.

#include <cstdint>
#include <vector>

#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/robot_driver.hpp"

namespace tandem::runtime {

/// What a stage sees in one period. In a rate group's cycle (rate_group.hpp) index and period
/// are the group's own, and measurement and command are null: the driver is the base loop's.
struct Cycle {
  std::int64_t index = 0;                     ///< periods since start
  /// s since start. SimExecutor: the cell's clock. RealtimeExecutor: index x period when clock-
  /// paced; driver-paced, the controller's stamps (RSI's IPOC), so a lost packet advances it
  /// by two periods, offset to start at 0; a read with no data leaves it standing, and a
  /// repeated stamp, a restart or a jump beyond DriverInfo::max_stamp_gap go on one period.
  double time = 0.0;
  double period = 0.001;                      ///< s
  Status read_status = Status::ok;            ///< of this period's driver.read
  DriverFault fault = DriverFault::none;      ///< the driver's fault when read_status is not ok
  const DriverMeasurement* measurement = nullptr;
  DriverCommand* command = nullptr;           ///< starts as the last period's command
  EventLog* events = nullptr;
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual const char* name() const noexcept = 0;
  /// Real-time safe: no allocation, no exception, no I/O, no lock.
  virtual void update(Cycle& c) noexcept = 0;
};

/// The stages of one rate group, in their fixed order (no graph: the order is the wiring).
class Pipeline {
 public:
  /// Not owned; must outlive the pipeline. Not real-time (may allocate).
  void add(Stage& s) { stages_.push_back(&s); }
  void run(Cycle& c) noexcept {
    for (Stage* s : stages_) s->update(c);
  }
  std::size_t size() const noexcept { return stages_.size(); }
  Stage& operator[](std::size_t i) const noexcept { return *stages_[i]; }

 private:
  std::vector<Stage*> stages_;
};

}  // namespace tandem::runtime
