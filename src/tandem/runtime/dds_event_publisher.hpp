#pragma once
/// Publishes the cell's task events on rt/tandem/events (tandem_msgs/TaskEvent) and the
/// schedule in force on rt/tandem/schedule (tandem_msgs/Schedule) from a thread of its own:
/// reliable, transient local (DdsQosSpec::event()), so a node that joins late gets the newest
/// schedule and the last events (docs/distribution.md). The 1 kHz loop only push()es plain
/// records (indices, times) into two SPSC rings, as CellStatePublisher's loop side does: no
/// allocation, no lock, no DDS call; the thread turns the indices into the names it was given
/// at construction. A full ring drops the record and counts it.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem_msgs.h"
#include "tandem/runtime/spsc_ring.hpp"

namespace tandem::runtime {

inline constexpr const char* kEventsTopic = "rt/tandem/events";
inline constexpr const char* kScheduleTopic = "rt/tandem/schedule";

/// TaskEvent.kind.
enum class TaskEventKind : std::uint8_t { started = 0, ended = 1, failed = 2, replanned = 3 };

struct TaskEventRecord {
  double time = 0.0;  ///< s, cell time
  int task = -1;      ///< index into the task names; -1: none (a re-plan)
  int worker = -1;    ///< index into the worker names; -1: none
  TaskEventKind kind = TaskEventKind::started;
  int method = 0;     ///< index into the method names
  int cycle = 0;      ///< production cycle, from 1
};

struct ScheduleRecord {
  static constexpr int kMaxEntries = 64;
  struct Entry {
    int task = -1, worker = -1;
    double start = 0.0, end = 0.0;  ///< s, cell time
  };
  double time = 0.0;  ///< s, cell time at which it came into force
  std::uint32_t revision = 0;
  int method = 0, cycle = 0;
  int count = 0;  ///< entries used
  std::array<Entry, kMaxEntries> entries{};
};

struct CellEventPublisherParams {
  std::vector<std::string> tasks, workers, methods;  ///< the names the indices refer to
  std::size_t queue = 256;                           ///< records waiting per ring, >= 1
  int event_depth = 64;     ///< events a late reader gets (transient local, keep last)
  int schedule_depth = 1;   ///< schedules a late reader gets: the one in force
  double lease = 0.0;       ///< s, the writers' liveliness lease (0: infinite)
  /// Which writers to create: a process of the split cell writes one of the two (the control
  /// node the events, the scheduler node the schedules).
  bool events = true, schedules = true;
};

class CellEventPublisher {
 public:
  /// Creates the topics and writers and starts the thread (not real-time; std::runtime_error
  /// if Cyclone refuses).
  CellEventPublisher(const DdsParticipant& participant, const CellEventPublisherParams& p);
  ~CellEventPublisher();  ///< stop()
  CellEventPublisher(const CellEventPublisher&) = delete;
  CellEventPublisher& operator=(const CellEventPublisher&) = delete;

  /// Real-time side (one producer thread per ring): false (and counted) when full or an index
  /// is out of range.
  bool push(const TaskEventRecord& e) noexcept;
  bool push(const ScheduleRecord& s) noexcept;
  /// Publishes what is queued, then ends the thread. Idempotent. The writers stay (a late
  /// reader still gets the transient-local samples until the publisher is destroyed).
  void stop();

  std::uint64_t events_published() const noexcept { return events_.load(std::memory_order_relaxed); }
  std::uint64_t schedules_published() const noexcept { return schedules_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const noexcept;
  std::uint64_t write_errors() const noexcept { return errors_.load(std::memory_order_relaxed); }
  /// Null when not asked for (CellEventPublisherParams::events, schedules).
  const DdsWriter* event_writer() const noexcept { return event_writer_.get(); }
  const DdsWriter* schedule_writer() const noexcept { return schedule_writer_.get(); }

 private:
  void run();
  void publish(const TaskEventRecord& e) noexcept;
  void publish(const ScheduleRecord& s) noexcept;
  const char* name(const std::vector<std::string>& names, int i) const noexcept;

  CellEventPublisherParams p_;
  std::unique_ptr<DdsWriter> event_writer_, schedule_writer_;
  SpscRing<TaskEventRecord> event_ring_;
  SpscRing<ScheduleRecord> schedule_ring_;
  std::vector<tandem_msgs_msg_dds__ScheduleEntry_> entries_;  // sized for kMaxEntries (thread)
  std::atomic<std::uint64_t> bad_{0};
  std::atomic<std::uint32_t> signal_{0};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> events_{0}, schedules_{0}, errors_{0};
  std::thread thread_;
};

}  // namespace tandem::runtime
