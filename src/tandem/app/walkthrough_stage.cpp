#include "tandem/app/walkthrough_stage.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "tandem/app/controller_events.hpp"

namespace tandem::app {

void WalkthroughStage::PlaybackJob::run() {
  try {
    playback = std::make_unique<motion::JointPlayback>(taught_, robot_, params_);
  } catch (const std::exception& e) {  // e.g. a taught sample beyond a joint limit
    error = e.what();
  }
}

WalkthroughStage::WalkthroughStage(const Scenario& s, const PaintingPath& path, double period, runtime::WorkerLane& lane)
    : s_(s),
      path_(path),
      period_(period),
      lane_(lane),
      controller_(s.robot_description, *s.tool_description, s.walkthrough.controller),
      monitor_(s.robot_description, *s.tool_description, s.walkthrough.controller.sensing),
      taught_(s.robot_description.dof()),
      build_(taught_, s.robot_description, s.walkthrough.playback) {
  taught_.reserve(static_cast<std::size_t>(path.duration() / period) + 16);
  last_command_ = s.robot_description.home;
  approach_to_ = s.robot_description.home;
}

void WalkthroughStage::update(runtime::Cycle& c) noexcept {
  using Phase = WalkthroughPhase;
  const double t = c.time;
  const runtime::DriverMeasurement& m = *c.measurement;
  if (first_) {
    controller_.reset(m.q, m.ft);
    first_ = false;
  }
  if (supervisor_ != nullptr && supervisor_->mode() != runtime::SupervisorMode::ok &&
      (phase_ == Phase::approach || phase_ == Phase::playback)) {
    t_phase_ += t - last_t_;  // the phase's clock stands while the robot is held
    ++held_periods_;
  }
  last_t_ = t;
  branch_ = phase_;
  fc_ = fs_ = Vec3::Zero();
  status_ = 0;
  guiding_ = false;
  if (phase_ == Phase::teach) {
    interaction::WalkthroughInput in{m.q, m.ft, m.ft_valid, m.enabling, period_};
    interaction::WalkthroughOutput out;
    const Status st = controller_.update(in, out);
    c.command->q_set = out.q_command;
    post_new_events(controller_, posted_, c.events, kControllerFaultEvent);
    last_command_ = out.q_command;
    status_ = static_cast<int>(st);
    guiding_ = out.guiding;
    if (!first_trip_.set && out.trip != interaction::InterlockTrip::none &&
        out.trip != interaction::InterlockTrip::enabling_released)
      first_trip_ = {true, out.trip, t, out.sensing.wrench_tcp_W.head<3>().norm(), out.sensing.sensor.velocity.norm()};
    if (usable(st))
      taught_.append({t, out.sensing.X_WT, m.q, path_.spray_on(t)});
    else
      ++faults_;
    fc_ = out.sensing.X_WS.rotation() * out.sensing.contact_S.raw.force;
    if (t >= path_.duration()) {
      phase_ = Phase::pause;
      t_phase_ = t;
    }
  } else if (phase_ == Phase::pause) {
    // Released: the robot holds its last set-point. The taught path is final: build the
    // playback meanwhile, off the control period.
    if (build_.state() == runtime::Job::State::idle) lane_.post(build_);
    if (t - t_phase_ >= s_.walkthrough.pause_time && build_.done()) {
      if (build_.playback) {
        // The robot ended teaching near, not at, the taught start: go there first.
        JointVec qd, qdd;
        bool spray = false;
        build_.playback->sample(0.0, approach_to_, qd, qdd, spray);
        phase_ = Phase::approach;
        t_phase_ = t;
      } else {
        phase_ = Phase::done;
      }
    }
  } else if (phase_ == Phase::approach) {
    // A minimum-jerk joint move to the start of the taught path (kApproachTime).
    const double tau = std::clamp((t - t_phase_) / kApproachTime, 0.0, 1.0);
    const double sm = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    c.command->q_set = last_command_ + sm * (approach_to_ - last_command_);
    // At rest at the start: re-zero (eq. 2.7), then play back with nobody touching.
    if (tau >= 1.0 && t - t_phase_ >= kApproachTime + 0.3) {
      monitor_.reset(m.q);
      rezero_ok_ = monitor_.zero(m.q, m.ft) == Status::ok;
      phase_ = Phase::playback;
      t_phase_ = t;
    }
  } else if (phase_ == Phase::playback) {
    const motion::JointPlayback& playback = *build_.playback;
    tp_ = t - t_phase_;
    JointVec q, qd, qdd;
    bool spray = false;
    playback.sample(tp_, q, qd, qdd, spray);
    c.command->q_set = q;
    interaction::ContactReading r;
    monitor_.update(m.q, m.ft, m.ft_valid, period_, r);
    fc_ = r.X_WS.rotation() * r.contact_S.raw.force;
    fs_ = r.X_WS.rotation() * r.static_S.raw.force;
    contact_ = r.contact_S.raw.force.norm();
    contact_static_ = r.static_S.raw.force.norm();
    if (tp_ >= playback.duration() + 0.5) phase_ = Phase::done;
  }
}

std::string WalkthroughStage::first_trip() const {
  if (!first_trip_.set) return "";
  return fmt::format("{} at {:.3f} s (|F| {:.1f} N, speed {:.3f} m/s)", interaction::to_string(first_trip_.trip),
                     first_trip_.time, first_trip_.force, first_trip_.speed);
}

}  // namespace tandem::app
