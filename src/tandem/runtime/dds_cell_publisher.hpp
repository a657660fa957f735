#pragma once
/// Publishes the cell's state on ROS 2 topics from a thread of its own, fed by a bounded queue:
/// the real-time loop only push()es a plain CellState (a copy into an SpscRing and a wake-up of
/// the publisher, no allocation, no lock, no DDS call), and the publisher thread encodes and
/// writes rt/joint_states (sensor_msgs/JointState), rt/ft_sensor/wrench
/// (geometry_msgs/WrenchStamped, when the sample is valid), rt/tcp_pose
/// (geometry_msgs/PoseStamped, when known) and rt/clock (rosgraph_msgs/Clock, the cell clock in
/// simulation). State QoS: best effort, keep last 1. A full queue drops the newest state and
/// counts it (the loop never waits for the network).

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "tandem/core/types.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/dds_wire.hpp"
#include "tandem/runtime/spsc_ring.hpp"

namespace tandem::runtime {

/// One period's state as the loop pushes it. Robot base frame for the TCP; the wrench in the
/// F/T sensor frame, load convention (robot_driver.hpp).
struct CellState {
  double time = 0.0;  ///< s, cell clock
  JointVec q;         ///< rad, measured
  JointVec qd;        ///< rad/s
  Wrench ft;
  bool ft_valid = false;
  Pose tcp;
  bool has_tcp = false;
};

struct CellStatePublisherParams {
  std::vector<std::string> joint_names;    ///< one per joint, the robot description's
  std::string base_frame = "base_link";    ///< frame_id of rt/tcp_pose
  std::string sensor_frame = "ft_sensor";  ///< frame_id of rt/ft_sensor/wrench
  bool clock = true;                       ///< publish rt/clock (simulation's cell clock)
  std::size_t queue = 64;                  ///< states waiting for the publisher, >= 1
  /// QoS of the four topics; the cell's is DdsQosSpec::state() (a measurement of reliable
  /// delivery sets reliable with a deeper history).
  DdsQosSpec qos = DdsQosSpec::state();
};

class CellStatePublisher {
 public:
  /// Creates the topics and writers (not real-time; std::runtime_error if Cyclone refuses)
  /// and starts the thread.
  CellStatePublisher(const DdsParticipant& participant, const CellStatePublisherParams& p);
  ~CellStatePublisher();  ///< stop()
  CellStatePublisher(const CellStatePublisher&) = delete;
  CellStatePublisher& operator=(const CellStatePublisher&) = delete;

  /// Real-time side (one producer thread): queues the state; false (and counted) when full.
  bool push(const CellState& s) noexcept;
  /// Publishes what is queued, then ends the thread. Idempotent.
  void stop();

  /// Encodes and writes one state on the caller's thread (benchmarks; not with the thread
  /// running concurrently on the same publisher).
  void publish(const CellState& s) noexcept;

  std::uint64_t pushed() const noexcept { return pushed_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  /// States written (all their topics), errors of any write.
  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  std::uint64_t write_errors() const noexcept { return errors_.load(std::memory_order_relaxed); }
  const DdsWriter& joint_states() const noexcept { return joints_; }

 private:
  void run();

  CellStatePublisherParams p_;
  JointStateEncoder encoder_;
  DdsWriter joints_, wrench_, pose_;
  std::unique_ptr<DdsWriter> clock_;
  SpscRing<CellState> ring_;
  std::atomic<std::uint32_t> signal_{0};  // bumped by push() and stop(): the thread waits on it
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> pushed_{0}, published_{0}, errors_{0};
  std::thread thread_;
};

}  // namespace tandem::runtime
