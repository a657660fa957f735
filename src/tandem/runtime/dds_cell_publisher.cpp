#include "tandem/runtime/dds_cell_publisher.hpp"

#include <memory>

namespace tandem::runtime {

CellStatePublisher::CellStatePublisher(const DdsParticipant& participant,
                                       const CellStatePublisherParams& p)
    : p_(p),
      encoder_(p.joint_names),
      joints_(participant, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", p.qos),
      wrench_(participant, geometry_msgs_msg_dds__WrenchStamped__desc, "rt/ft_sensor/wrench",
              p.qos),
      pose_(participant, geometry_msgs_msg_dds__PoseStamped__desc, "rt/tcp_pose", p.qos),
      ring_(p.queue) {
  if (p.clock)
    clock_ = std::make_unique<DdsWriter>(participant, rosgraph_msgs_msg_dds__Clock__desc,
                                         "rt/clock", p.qos);
  thread_ = std::thread([this] { run(); });
}

CellStatePublisher::~CellStatePublisher() { stop(); }

bool CellStatePublisher::push(const CellState& s) noexcept {
  pushed_.fetch_add(1, std::memory_order_relaxed);
  const bool ok = ring_.push(s);
  // A futex wake only when the publisher sleeps on it: never blocks, never allocates.
  signal_.fetch_add(1, std::memory_order_release);
  signal_.notify_one();
  return ok;
}

void CellStatePublisher::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  signal_.fetch_add(1, std::memory_order_release);
  signal_.notify_one();
  thread_.join();
}

void CellStatePublisher::publish(const CellState& s) noexcept {
  bool ok = true;
  JointStateSample js;
  js.stamp = s.time;
  js.position = s.q;
  js.velocity = s.qd;
  ok = joints_.write(&encoder_.encode(js)) && ok;
  if (s.ft_valid) {
    const auto w = encode(WrenchSample{s.time, s.ft}, p_.sensor_frame);
    ok = wrench_.write(&w) && ok;
  }
  if (s.has_tcp) {
    const auto w = encode(PoseSample{s.time, s.tcp}, p_.base_frame);
    ok = pose_.write(&w) && ok;
  }
  if (clock_) {
    const auto w = encode_clock(s.time);
    ok = clock_->write(&w) && ok;
  }
  published_.fetch_add(1, std::memory_order_relaxed);
  if (!ok) errors_.fetch_add(1, std::memory_order_relaxed);
}

void CellStatePublisher::run() {
  CellState s;
  for (;;) {
    // Read the signal before draining: a push after the drain changes it, so wait() returns.
    const std::uint32_t seen = signal_.load(std::memory_order_acquire);
    while (ring_.pop(s)) publish(s);
    if (stop_.load(std::memory_order_acquire)) {
      while (ring_.pop(s)) publish(s);
      return;
    }
    signal_.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace tandem::runtime
