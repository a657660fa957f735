#include "tandem/app/coaching_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::app {

using interaction::CoachingPhase;

CoachingStage::JoinJob::JoinJob(const NominalPath& nominal, const CoachingScenario& c,
                                std::size_t releases)
    : nominal_(nominal), c_(c) {
  joins.reserve(releases);
}

void CoachingStage::JoinJob::run() {
  reference.reset();
  std::optional<CoachingJoin> j = join_at_release(nominal_, c_, t_release, release, release_prev);
  if (!j) return;
  reach_at =
      j->reach_time >= 0 ? t_release + j->reach_time : std::numeric_limits<double>::infinity();
  reference.emplace(j->joined, t_release, c_.join_period);
  joins.push_back(std::move(*j));
}

CoachingStage::CoachingStage(const Scenario& s, const NominalPath& nominal, double period,
                             runtime::WorkerLane& lane)
    : c_(s.coaching),
      nominal_(nominal),
      period_(period),
      lane_(lane),
      controller_(s.robot_description, *s.tool_description, s.coaching.controller),
      record_(static_cast<std::size_t>(s.duration * s.coaching.record_rate) + 16,
              std::max<std::size_t>(1, s.coaching.corrections.size())),
      history_(static_cast<std::size_t>(std::lround(s.coaching.join_period / period)) + 2),
      join_(nominal, s.coaching, s.coaching.corrections.size() + 1) {
  record_every_ = std::max(1L, std::lround(1.0 / (s.coaching.record_rate * period)));
}

void CoachingStage::post_join(const Request& r) noexcept {
  join_.reset();  // done → idle: its old result is no longer the reference
  join_.t_release = r.t;
  join_.release = r.release;
  join_.release_prev = r.release_prev;
  lane_.post(join_);
}

void CoachingStage::update(runtime::Cycle& c) noexcept {
  const double t = c.time;
  const runtime::DriverMeasurement& m = *c.measurement;
  if (first_) {
    controller_.reset(m.q, m.ft);
    first_ = false;
  }
  // A release that came while the job was still busy with the previous one gets it now.
  if (pending_.set && !join_.busy()) {
    if (join_.failed()) ++failed_joins_;
    post_join(pending_);
    pending_.set = false;
  }
  if (join_.done() && join_.failed()) {
    ++failed_joins_;
    join_.reset();
  }
  // The reference: the joined path after a release (it is the new path to track, to its end:
  // no jump where it meets the retained path), else the old (nominal) path. While the worker
  // lane builds the join (only with a modelled latency), the release point at rest, where the
  // joined path starts.
  bool on_path = true;
  const JoinedReference* joined = join_.done() && join_.reference ? &*join_.reference : nullptr;
  if ((pending_.set || join_.busy()) && phase_ != CoachingPhase::correcting) {
    ref_ = interaction::CoachingReference{};
    ref_.pose = pending_.set ? pending_.release : join_.release;
    on_path = false;
  } else if (joined && t <= joined->end_time() && phase_ != CoachingPhase::correcting) {
    ref_ = joined->at(t);
    on_path = t >= join_.reach_at;
  } else {
    ref_ = nominal_.at(t);
  }

  before_ = phase_;
  interaction::CoachingInput in{m.q, m.ft, m.ft_valid, ref_, on_path, period_};
  status_ = controller_.update(in, out_);
  c.command->q_set = out_.q_command;
  const auto& co = out_.coaching;
  phase_ = co.phase;
  // The controller's fault events into the cell's event log (each once; names are static).
  post_new_events(controller_, logged_, c.events, kFaultEvent);
  history_[static_cast<std::size_t>(k_) % history_.size()] = co.admittance.setpoint;

  if (k_ % record_every_ == 0 && usable(status_)) record_.record(t, out_.sensing.X_WT);
  if (co.events.grasped && record_.size() > 0 && !record_.correcting())
    record_.mark_correction_start();
  if (co.events.released) {
    if (record_.correcting()) record_.mark_correction_end();
    // Eq. 4.30 from the release point with the step of the last join_period, built on the
    // worker lane. With the simulated lane's default latency of 0 it runs right after this
    // period's stages and is ready for the next period's, the first one that used the join
    // when it was built inside the tick: so the run is unchanged (bit-identical summaries).
    const auto back = static_cast<std::size_t>(std::lround(c_.join_period / period_));
    const std::size_t n = history_.size();
    const Request r{true, t, co.release_pose,
                    history_[(static_cast<std::size_t>(k_) + n - back) % n]};
    if (join_.busy())
      pending_ = r;
    else
      post_join(r);
  }
  ++k_;
}

}  // namespace tandem::app
