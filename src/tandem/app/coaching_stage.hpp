#pragma once
/// The coaching experiment's robot program as one 1 kHz stage (thesis ch. 4): track the
/// nominal path stiffly with the coaching cycle; the F/T state machine switches tracking →
/// correcting → rejoining → tracking; at each release the joined path (eq. 4.30) is built on the
/// worker lane and tracked from the next period on; the executed path goes into the trajectory
/// record with the corrections marked. It sees the robot only through the cycle's measurement
/// and command; the simulated operator and the ground-truth metrics are stages of the runner.

#include <optional>
#include <vector>

#include "tandem/app/coaching_paths.hpp"
#include "tandem/app/controller_events.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/interaction/coaching_controller.hpp"
#include "tandem/motion/trajectory_record.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/runtime/worker_lane.hpp"

namespace tandem::app {

class CoachingStage : public runtime::Stage {
 public:
  /// s.coaching's controller, record and join; `nominal` is the old path. Not owned: s,
  /// nominal, lane.
  CoachingStage(const Scenario& s, const NominalPath& nominal, double period,
                runtime::WorkerLane& lane);
  const char* name() const noexcept override { return "coaching"; }
  void update(runtime::Cycle& c) noexcept override;

  /// What this period did: the cycle's output and status, the reference it tracked, the phase
  /// before and after the update.
  const interaction::CoachingOutput& output() const noexcept { return out_; }
  Status status() const noexcept { return status_; }
  const interaction::CoachingReference& reference() const noexcept { return ref_; }
  interaction::CoachingPhase phase_before() const noexcept { return before_; }
  interaction::CoachingPhase phase() const noexcept { return phase_; }

  const motion::TrajectoryRecord& record() const noexcept { return record_; }
  const interaction::CoachingController& controller() const noexcept { return controller_; }
  /// Every joined path built so far, in release order (read it after the run: the worker lane
  /// appends to it).
  const std::vector<CoachingJoin>& joins() const noexcept { return join_.joins; }
  /// Releases whose join could not be built (the solver threw; the old path stayed the reference).
  long failed_joins() const noexcept { return failed_joins_; }
  /// EventLog kind of the controller's fault events: the one kind of every runner's controller
  /// faults (controller_events.hpp).
  static constexpr const char* kFaultEvent = kControllerFaultEvent;

 private:
  /// Builds the joined path of a release (eq. 4.30; it allocates) off the control period.
  struct JoinJob : runtime::Job {
    JoinJob(const NominalPath& nominal, const CoachingScenario& c, std::size_t releases);
    void run() override;
    const NominalPath& nominal_;
    const CoachingScenario& c_;
    double t_release = 0;  // inputs, set before posting
    Pose release, release_prev;
    std::optional<JoinedReference> reference;  // the result; empty: released at the very end
    double reach_at = 0;              // s: from then on the joined path is on the retained path
    std::vector<CoachingJoin> joins;  // every join built, for plots and checks
  };
  /// A release waiting for the job (busy with the previous one: only with a worker latency).
  struct Request {
    bool set = false;
    double t = 0;
    Pose release, release_prev;
  };
  void post_join(const Request& r) noexcept;

  const CoachingScenario& c_;
  const NominalPath& nominal_;
  double period_;
  runtime::WorkerLane& lane_;
  interaction::CoachingController controller_;
  motion::TrajectoryRecord record_;
  std::vector<Pose> history_;  // set-points of the last periods (ring), for y_cr[N−1]
  JoinJob join_;
  Request pending_;
  interaction::CoachingOutput out_;
  interaction::CoachingReference ref_;
  Status status_ = Status::ok;
  interaction::CoachingPhase phase_ = interaction::CoachingPhase::tracking, before_ = phase_;
  long record_every_ = 10, k_ = 0, failed_joins_ = 0;
  std::size_t logged_ = 0;  // controller events copied to the event log
  bool first_ = true;
};

}  // namespace tandem::app
