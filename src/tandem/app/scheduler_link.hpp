#pragma once
/// The control node's end of the assembly cell's scheduler (`tandem node control` on a
/// cell_assembly scenario with `tandem node scheduler`, docs/distribution.md): the production
/// stage's CellSchedulerLink over DDS. Lock-step (simulated time): exchange() writes the period's
/// report on rt/tandem/cell_report (reliable) and waits for the answer with its period and run on
/// rt/tandem/scheduler_answer, so the run is the in-process one. Waiting is allowed there
/// (simulated time); no answer within NodeOptions::answer_timeout: the link has failed (the
/// production stage holds the robot) and the node reports which period.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/app/cell_schedule_link.hpp"
#include "tandem/app/node_topics.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem_msgs.h"

namespace tandem::app {

/// Lock-step QoS of the report and answer topics: reliable (every one, in order), keep last 16,
/// the node's lease.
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
  bool exchange(const CellReport& r, CellAnswer& a) noexcept override;
  /// Waits (up to NodeOptions::wait) for the scheduler node's reader and writer;
  /// std::runtime_error naming what is missing.
  void wait_for_scheduler() const;
  /// Tells the scheduler node that the runs are over.
  void end();
  bool failed() const noexcept { return failed_; }
  std::string failure() const { return failure_.data(); }
  /// {mode, exchanges, stale_answers, answer_wait_mean_ms, answer_wait_max_ms[, failure]}
  nlohmann::json summary() const;

 private:
  NodeOptions o_;
  int seed_;
  std::unique_ptr<runtime::DdsWriter> reports_;
  std::unique_ptr<runtime::DdsReader> answers_;
  long exchanges_ = 0, stale_ = 0;
  double wait_total_ = 0.0, wait_max_ = 0.0;
  bool failed_ = false;
  std::array<char, 256> failure_{};
};

}  // namespace tandem::app
