#pragma once
/// The control node's end of the tracking (tandem node control): the safety runner's tracking
/// stage replaced by one that takes the tracking node's output over DDS
/// (rt/tandem/body_capsules, rt/tandem/skeleton_fused, rt/tandem/body_capsules_true_radii)
/// into the safety stage's mailbox.
///  - Real-time mode: DdsMailbox subscriptions (a reader thread each); the 1 kHz stage only
///    reads them wait-free and reads an atomic the liveliness watcher thread keeps. The person
///    is unknown (the safety layer stops) while the tracking node's writers are not alive
///    (their lease ran out) or the newest capsules are older than the fusion's camera timeout.
///  - Lock-step: each period the stage sends the cell time (rt/tandem/sim_tick, reliable) and
///    waits for the answers stamped with it (simulated time: waiting is allowed), so the run
///    is the in-process run. No answer within the timeout: the link has failed, the person is
///    unknown for the rest of the run and the node reports it.

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "tandem/app/node_topics.hpp"
#include "tandem/app/safety_scenario.hpp"
#include "tandem/app/safety_tracking_source.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/dds_mailbox.hpp"

namespace tandem::app {

using CapsulesMailbox =
    runtime::DdsMailbox<tandem_msgs_msg_dds__BodyCapsules_, runtime::BodyCapsulesSample>;

/// The person lost or back (real-time mode), in cell time.
struct TrackingLinkEvent {
  double time = 0.0;        ///< s, the period it changed in
  bool lost = false;        ///< true: became unknown; false: known again
  double last_stamp = 0.0;  ///< s, the newest capsules' stamp then (NaN: none yet)
  bool writers_alive = false;
};

class TrackingLink final : public SafetyTrackingSource {
 public:
  /// Creates the readers (and the tick writer in lock-step). Not owned: participant, s.
  TrackingLink(const runtime::DdsParticipant& participant, const SafetyScenario& s,
               const NodeOptions& o);
  ~TrackingLink() override;
  TrackingLink(const TrackingLink&) = delete;
  TrackingLink& operator=(const TrackingLink&) = delete;

  std::unique_ptr<runtime::Stage> make_stage(const SafetyRunInfo& run,
                                             runtime::Latest<TrackedPerson>& out) override;
  /// Waits (up to NodeOptions::wait) until the tracking node's writers (and in lock-step its
  /// tick reader) have matched; std::runtime_error naming what is missing.
  void wait_for_tracking() const;
  /// Lock-step: tells the tracking node that the runs are over.
  void end();
  /// Lock-step: a period went unanswered (the message says which).
  bool failed() const noexcept { return failed_; }
  std::string failure() const { return failure_.data(); }
  /// {mode, samples used, late/stale samples, malformed, events (real-time), answer wait}
  nlohmann::json summary() const;

 private:
  class LockstepStage;
  class RealtimeStage;
  void add_event(const TrackingLinkEvent& e) noexcept;

  const SafetyScenario& s_;
  NodeOptions o_;
  // Real-time mode.
  std::unique_ptr<CapsulesMailbox> capsules_, true_radii_;
  std::unique_ptr<runtime::SkeletonMailbox> skeleton_;
  std::atomic<std::uint32_t> alive_{0};
  std::atomic<bool> stop_{false};
  std::thread watcher_;
  std::array<TrackingLinkEvent, 64> events_{};
  std::size_t event_count_ = 0, events_dropped_ = 0;
  // Lock-step.
  std::unique_ptr<runtime::DdsWriter> tick_;
  std::unique_ptr<runtime::DdsReader> capsules_reader_, true_radii_reader_, skeleton_reader_;
  bool failed_ = false;
  std::array<char, 200> failure_{};  // written in the loop: no allocation
  std::uint64_t answers_ = 0, stale_ = 0, malformed_ = 0;
  double wait_total_ = 0.0, wait_max_ = 0.0;  // s of wall time waiting for answers
};

}  // namespace tandem::app
