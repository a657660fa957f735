#pragma once
/// The cell's plain samples and their ROS 2 wire structs (the idlc-generated C types of
/// interfaces/idl/): encoding for the publishers and checked decoding for the subscribers.
/// Plain samples copy without allocating (mailboxes, rings); the encoders keep the wire
/// struct's buffers (names, sequences) inside, so encoding allocates nothing either. A decoded
/// sample that is malformed (sequence sizes that disagree, more joints than kMaxJoints,
/// NaN/Inf, a time stamp out of range) is refused with the reason, never half-used.
/// Times: s of the cell clock, as ROS 2 Time (sec, nanosec).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry_msgs.h"
#include "rosgraph_msgs.h"
#include "sensor_msgs.h"
#include "tandem/core/types.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/skeleton.hpp"
#include "tandem_msgs.h"

namespace tandem::runtime {

/// Cell time (s) as ROS 2 Time: whole seconds and the nanoseconds rounded; NaN and negative
/// times give 0 (the cell clock starts at 0).
builtin_interfaces_msg_dds__Time_ to_ros_time(double t) noexcept;
/// s; nanosec is taken as it is (decode_* check it is below 1e9).
double from_ros_time(const builtin_interfaces_msg_dds__Time_& t) noexcept;

/// sensor_msgs/JointState of one robot: rad (m), rad/s, N m.
struct JointStateSample {
  double stamp = 0.0;  ///< s, cell clock
  JointVec position;   ///< size = joints
  JointVec velocity;   ///< size = joints, or 0 when not sent
  JointVec effort;     ///< size = joints, or 0 when not sent
};

/// geometry_msgs/WrenchStamped: N, N m, in the frame of frame_id (the F/T sensor's).
struct WrenchSample {
  double stamp = 0.0;
  Wrench wrench;
};

/// geometry_msgs/PoseStamped: m, unit quaternion, in the frame of frame_id (the robot base).
struct PoseSample {
  double stamp = 0.0;
  Pose pose;
};

/// tandem_msgs/SkeletonFused: robot base frame, m.
struct SkeletonSample {
  double stamp = 0.0;
  std::array<Vec3, model::kSkeletonJoints> position{};
  std::array<Quat, model::kSkeletonJoints> orientation{};
  std::array<bool, model::kSkeletonJoints> valid{};
  bool known = false;
  double age = 0.0;  ///< s
};

/// tandem_msgs/BodyCapsules: the tracking's output as the safety layer takes it (robot base
/// frame, m; body.stamp = stamp). The same capsules in-process and across processes: every
/// field the barrier reads is on the wire, as the double it is.
struct BodyCapsulesSample {
  double stamp = 0.0;  ///< s, cell clock (ns on the wire)
  model::HumanBody body;
  bool known = false;
  int guarded_parts = 0;
  double max_growth = 0.0;  ///< m
  bool guard_tripped = false;
};

/// tandem_msgs/SimTick: one period of a lock-step simulation (tandem_msgs.idl).
struct SimTickSample {
  double time = 0.0;  ///< s, the cell clock's exact value
  std::int64_t index = 0;
  std::uint32_t run = 0;
  int seed = 0;
  bool true_radii = false;
  bool end = false;
};

/// rosgraph_msgs/Clock.
struct ClockSample {
  double stamp = 0.0;  ///< s
};

/// Why a received sample was refused.
enum class WireCheck : std::uint8_t {
  ok,
  wrong_sizes,      ///< a sequence's length disagrees with the others (or names)
  too_many_joints,  ///< more than kMaxJoints
  not_finite,       ///< a NaN or Inf value
  bad_stamp,        ///< nanosec >= 1e9
  bad_quaternion,   ///< an orientation far from unit length
};
const char* to_string(WireCheck c) noexcept;

/// Checks and copies. JointState: position and name of one length n <= kMaxJoints (an empty
/// name list is accepted), velocity and effort of length n or 0, every value finite.
WireCheck decode(const sensor_msgs_msg_dds__JointState_& w, JointStateSample& out) noexcept;
WireCheck decode(const geometry_msgs_msg_dds__WrenchStamped_& w, WrenchSample& out) noexcept;
/// The quaternion must have a norm within 1e-3 of 1 (it is normalised on the way in).
WireCheck decode(const geometry_msgs_msg_dds__PoseStamped_& w, PoseSample& out) noexcept;
/// Positions and orientations are checked for the joints marked valid only.
WireCheck decode(const tandem_msgs_msg_dds__SkeletonFused_& w, SkeletonSample& out) noexcept;

/// Usable capsules must be finite (ends, radius >= 0, motions); ages may be +inf (never
/// measured), not NaN; guarded_parts 0..12.
WireCheck decode(const tandem_msgs_msg_dds__BodyCapsules_& w, BodyCapsulesSample& out) noexcept;
/// The time must be finite and not negative, and agree with clock (to 1 us).
WireCheck decode(const tandem_msgs_msg_dds__SimTick_& w, SimTickSample& out) noexcept;
WireCheck decode(const rosgraph_msgs_msg_dds__Clock_& w, ClockSample& out) noexcept;

/// Fills a JointState wire struct from samples, pointing into buffers of its own (the names,
/// the frame id and up to kMaxJoints values per sequence): encode() allocates nothing. The
/// struct stays valid until the next encode() or the encoder's end.
class JointStateEncoder {
 public:
  /// names: one per joint (<= kMaxJoints); frame_id of the header (ROS 2 leaves it empty for
  /// joint states).
  JointStateEncoder(std::vector<std::string> names, std::string frame_id = "");
  JointStateEncoder(const JointStateEncoder&) = delete;
  JointStateEncoder& operator=(const JointStateEncoder&) = delete;
  /// Sizes beyond the names' count are cut to it; velocity and effort of size 0 are sent empty.
  const sensor_msgs_msg_dds__JointState_& encode(const JointStateSample& s) noexcept;
  std::size_t joints() const noexcept { return names_.size(); }

 private:
  std::vector<std::string> names_;
  std::vector<char*> name_ptrs_;
  std::string frame_id_;
  std::array<double, kMaxJoints> position_{}, velocity_{}, effort_{};
  sensor_msgs_msg_dds__JointState_ msg_{};
};

/// Header with the stamp and a frame id that must outlive the returned struct.
std_msgs_msg_dds__Header_ make_header(double stamp, const std::string& frame_id) noexcept;
geometry_msgs_msg_dds__WrenchStamped_ encode(const WrenchSample& s,
                                             const std::string& frame_id) noexcept;
geometry_msgs_msg_dds__PoseStamped_ encode(const PoseSample& s,
                                           const std::string& frame_id) noexcept;
tandem_msgs_msg_dds__SkeletonFused_ encode(const SkeletonSample& s,
                                           const std::string& frame_id) noexcept;
rosgraph_msgs_msg_dds__Clock_ encode_clock(double t) noexcept;
/// By value (fixed arrays, about 2 kB; the frame id must outlive the struct).
tandem_msgs_msg_dds__BodyCapsules_ encode(const BodyCapsulesSample& s,
                                          const std::string& frame_id) noexcept;
tandem_msgs_msg_dds__SimTick_ encode(const SimTickSample& s) noexcept;

}  // namespace tandem::runtime
