#pragma once
/// The topics and QoS between `tandem node tracking` and `tandem node control`
/// (docs/distribution.md): the tracking node's fused skeleton and body capsules, and in
/// lock-step the control node's tick. Real-time mode: state QoS (best effort, keep last 1), the
/// control node reads the newest; lock-step: reliable (every period's answer arrives, in
/// order). Every writer declares the node's liveliness lease.

#include <optional>
#include <string>

#include "tandem/runtime/dds_participant.hpp"
#include "tandem/runtime/dds_qos.hpp"

namespace tandem::app {

inline constexpr const char* kNodeSkeletonTopic = "rt/tandem/skeleton_fused";
inline constexpr const char* kNodeCapsulesTopic = "rt/tandem/body_capsules";
/// The same capsules with the person's true radii (what SSM takes, it allows for the error itself).
inline constexpr const char* kNodeTrueRadiiTopic = "rt/tandem/body_capsules_true_radii";
inline constexpr const char* kNodeTickTopic = "rt/tandem/sim_tick";
inline constexpr const char* kNodeBaseFrame = "base_link";
/// The assembly cell's control node (the cell) and scheduler node, lock-step: a report per
/// period that needs the scheduler, its answer (tandem_msgs/CellReport, SchedulerAnswer).
inline constexpr const char* kNodeCellReportTopic = "rt/tandem/cell_report";
inline constexpr const char* kNodeSchedulerAnswerTopic = "rt/tandem/scheduler_answer";

/// What both nodes are told on the command line.
struct NodeOptions {
  std::optional<int> domain;  ///< default: ROS_DOMAIN_ID, else 0
  std::string config;         ///< Cyclone XML; default: CYCLONEDDS_URI, else the loopback one
  bool lockstep = false;      ///< simulated time, every period answered (else the wall clock)
  double lease = 0.3;         ///< s, liveliness lease of the node's writers
  double wait = 30.0;         ///< s to wait for the other node at the start
  /// s, lock-step: the longest the control node waits for one period's answer before it gives
  /// up (the tracking node is gone); the tracking node's wait for the next tick.
  double answer_timeout = 10.0;
  double state_rate = 200.0;  ///< Hz of cell time, real-time control node's rt/clock and state
  /// x real time, the real-time control node's pace of the assembly cell's production (tests
  /// run it faster than the wall clock).
  double pace = 1.0;
};

/// ConfigError naming the option for a bad lease, wait, timeout or rate.
void check(const NodeOptions& o);
runtime::DdsParams node_dds_params(const NodeOptions& o);
/// The QoS of the node topics for a mode, with the lease.
runtime::DdsQosSpec node_qos(const NodeOptions& o);

}  // namespace tandem::app
