#pragma once
/// `tandem run <scenario> --dds`: the run publishes the cell's state on ROS 2 topics while it
/// runs (rt/joint_states, rt/ft_sensor/wrench, rt/tcp_pose, rt/clock), stamped with the cell
/// clock, from the recorder-tap position of the 1 kHz pipeline (runtime::DdsStateTap appended
/// to the runner's stages): the runners and their results are unchanged, and the loop only
/// pushes plain structs to the publisher's thread. A simulated run goes as fast as it can (its
/// real-time factor): subscribers follow rt/clock (use_sim_time in ROS 2).

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/app/scenario.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/runtime/dds_cell_publisher.hpp"
#include "tandem/runtime/dds_event_publisher.hpp"
#include "tandem/runtime/dds_participant.hpp"
#include "tandem/runtime/dds_state_tap.hpp"

namespace tandem::app {

struct DdsRunOptions {
  bool enabled = false;
  std::optional<int> domain;  ///< default: ROS_DOMAIN_ID, else 0
  std::string config;         ///< Cyclone XML; default: CYCLONEDDS_URI, else the loopback one
  double rate = 100.0;        ///< Hz of the state topics (cell time)
  /// Before the run starts, wait (up to wait_timeout s) until this many readers of
  /// rt/joint_states have matched: a fast simulated run is over before discovery otherwise.
  int wait_readers = 0;
  double wait_timeout = 10.0;
  /// s, liveliness lease the state writers declare (0: infinite); `tandem node control` sets it.
  double lease = 0.0;
  /// s to keep the writers after the run (a reader that joins late still gets the transient-local
  /// events and schedule), printed as one line "dds: lingering S s" on stderr first.
  double linger = 0.0;
};

/// The publisher of a cell-assembly scenario's task events and schedules, with its model's task
/// and worker names and its methods.
std::unique_ptr<runtime::CellEventPublisher> make_cell_event_publisher(const runtime::DdsParticipant& participant,
                                                                       const Scenario& s, double lease = 0.0,
                                                                       bool events = true, bool schedules = true);

class DdsRunPublisher {
 public:
  /// ConfigError for a scenario without a robot loop (scheduling) or a bad rate/domain.
  DdsRunPublisher(const Scenario& s, const DdsRunOptions& o);
  runtime::Stage& tap() noexcept { return tap_; }
  /// Cell-assembly scenarios: the task events and schedules (rt/tandem/events,
  /// rt/tandem/schedule); null for the others.
  runtime::CellEventPublisher* events() noexcept { return events_.get(); }
  /// Waits for DdsRunOptions::wait_readers matched readers; std::runtime_error naming the
  /// topic when they do not come within wait_timeout.
  void wait_for_readers() const;
  /// Publishes what is still queued and ends the publisher's threads.
  void stop();
  /// Waits DdsRunOptions::linger s (the writers stay).
  void linger() const;
  /// {domain, rate_hz, states_pushed, states_published, states_dropped, write_errors; events,
  /// schedules, event_drops (cell assembly)}
  nlohmann::json summary() const;

 private:
  runtime::DdsParticipant participant_;
  model::Kinematics kin_;
  runtime::CellStatePublisher publisher_;
  runtime::DdsStateTap tap_;
  std::unique_ptr<runtime::CellEventPublisher> events_;
  double rate_, linger_;
  int wait_readers_;
  double wait_timeout_;
};

}  // namespace tandem::app
