#pragma once
/// QoS of the cell's topics (docs/distribution.md): state streams are best effort, keep last 1,
/// volatile (a late sample is worth less than the next one); events and the schedule are
/// reliable and transient local (a node that joins late gets the last ones). The same policies
/// are what a ROS 2 node asks for with the sensor-data and transient-local profiles, so
/// `ros2 topic echo` matches them. Not real-time.

#include <dds/dds.h>

#include <cstdint>

namespace tandem::runtime {

enum class DdsReliability : std::uint8_t { best_effort, reliable };
enum class DdsDurability : std::uint8_t { volatile_, transient_local };

struct DdsQosSpec {
  DdsReliability reliability = DdsReliability::best_effort;
  DdsDurability durability = DdsDurability::volatile_;
  int depth = 1;  ///< keep last N, >= 1
  /// s: declared liveliness lease (automatic); 0: infinite. A reader notices a writer's
  /// process gone within it.
  double lease = 0.0;

  /// Best effort, keep last 1, volatile: joint states, wrenches, poses, skeletons, the clock.
  static DdsQosSpec state() { return {}; }
  /// Reliable, transient local, keep last `depth`: events, the schedule.
  static DdsQosSpec event(int depth = 32) {
    return {DdsReliability::reliable, DdsDurability::transient_local, depth, 0.0};
  }
};

/// Owns a dds_qos_t made from a spec.
class DdsQos {
 public:
  explicit DdsQos(const DdsQosSpec& spec);
  ~DdsQos();
  DdsQos(const DdsQos&) = delete;
  DdsQos& operator=(const DdsQos&) = delete;
  const dds_qos_t* get() const noexcept { return q_; }

 private:
  dds_qos_t* q_;
};

}  // namespace tandem::runtime
