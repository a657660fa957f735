#pragma once
/// The control node's end of the assembly cell's scheduler (`tandem node control` on a
/// cell_assembly scenario with `tandem node scheduler`, docs/distribution.md): the production
/// stage's CellSchedulerLink over DDS. Lock-step (simulated time): exchange() writes the period's
/// report on rt/tandem/cell_report (reliable) and waits for the answer with its period and run on
/// rt/tandem/scheduler_answer, so the run is the in-process one. Waiting is allowed there
/// (simulated time); no answer within NodeOptions::answer_timeout: the link has failed (the
/// production stage holds the robot) and the node reports which period.
/// Real time: the loop only pushes the report into an SPSC ring (a thread writes it) and pops
/// the answers a reader thread put into another (poll()): no DDS call, no wait, no allocation.
/// A watcher thread keeps the scheduler's liveliness (its answer writer's lease, and a reader of
/// the reports matched) every 5 ms: while it is gone no answer comes, so no task is dispatched:
/// the robot and the person finish the tasks they are on and then hold. When it is back the
/// next report carries the cell's state (resync_wanted()).

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "tandem/app/cell_schedule_link.hpp"
#include "tandem/app/node_topics.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/spsc_ring.hpp"
#include "tandem_msgs.h"

namespace tandem::app {

/// QoS of the report and answer topics: reliable (every one, in order), keep last 16 (lock-step)
/// or 4096 (real time), the node's lease.
runtime::DdsQosSpec scheduler_link_qos(const NodeOptions& o);

/// The wire forms (doubles as doubles: the answer's times come back bit for bit).
tandem_msgs_msg_dds__CellReport_ encode(const CellReport& r, int seed, bool end = false) noexcept;
void decode(const tandem_msgs_msg_dds__CellReport_& w, CellReport& r) noexcept;
tandem_msgs_msg_dds__SchedulerAnswer_ encode(const CellAnswer& a, int run) noexcept;
void decode(const tandem_msgs_msg_dds__SchedulerAnswer_& w, CellAnswer& a) noexcept;

class SchedulerNodeLink final : public CellSchedulerLink {
 public:
  /// Creates the report writer and the answer reader. Not owned: participant. `seed`: the run's
  /// (the scheduler node plans with it).
  SchedulerNodeLink(const runtime::DdsParticipant& participant, const NodeOptions& o, int seed);
  ~SchedulerNodeLink() override;  ///< stops the threads
  SchedulerNodeLink(const SchedulerNodeLink&) = delete;
  SchedulerNodeLink& operator=(const SchedulerNodeLink&) = delete;
  bool exchange(const CellReport& r, CellAnswer& a) noexcept override;
  bool poll(CellAnswer& a) noexcept override;
  bool failed() const noexcept override { return failed_; }
  bool resync_wanted(double now) noexcept override;
  /// Waits (up to NodeOptions::wait) for the scheduler node's reader and writer;
  /// std::runtime_error naming what is missing. Real time: then starts the watcher.
  void wait_for_scheduler();
  /// Tells the scheduler node that the runs are over.
  void end();
  std::string failure() const { return failure_.data(); }
  /// {mode, exchanges, ...; lock-step: stale_answers, answer_wait_mean_ms, answer_wait_max_ms
  /// [, failure]; real time: reports_dropped, answers, lost/back events}
  nlohmann::json summary() const;

  /// The scheduler lost or back (real time), in cell time.
  struct Event {
    double time = 0.0;  ///< s, the cell time when the watcher saw it
    bool lost = false;
  };

 private:
  NodeOptions o_;
  int seed_;
  std::unique_ptr<runtime::DdsWriter> reports_;
  std::unique_ptr<runtime::DdsReader> answers_;
  long exchanges_ = 0, stale_ = 0;
  double wait_total_ = 0.0, wait_max_ = 0.0;
  bool failed_ = false;
  std::array<char, 256> failure_{};
  // Real time.
  void write_loop();
  void read_loop();
  void watch_loop();
  std::unique_ptr<runtime::SpscRing<CellReport>> report_ring_;
  std::unique_ptr<runtime::SpscRing<CellAnswer>> answer_ring_;
  std::atomic<std::uint32_t> signal_{0};
  std::atomic<bool> stop_{false}, resync_{false};
  std::atomic<double> last_time_{0.0};
  std::atomic<std::uint64_t> answered_{0}, answer_drops_{0};
  int since_resync_ = -1;  // loop thread
  long resyncs_sent_ = 0;
  std::array<Event, 64> events_{};
  std::atomic<std::size_t> event_count_{0};
  std::thread writer_, reader_, watcher_;
};

}  // namespace tandem::app
