#include "tandem/runtime/dds_wire.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tandem::runtime {

namespace {
constexpr std::uint32_t kNanoPerSecond = 1'000'000'000u;

bool finite(const double* v, std::uint32_t n) noexcept {
  for (std::uint32_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
bool finite(const geometry_msgs_msg_dds__Vector3_& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const geometry_msgs_msg_dds__Point_& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
// A unit quaternion within 1e-3 (a publisher's rounding, not a wrong convention).
bool unit(const geometry_msgs_msg_dds__Quaternion_& q) noexcept {
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  return std::isfinite(n) && std::abs(n - 1.0) <= 1e-3;
}
Vec3 vec(const geometry_msgs_msg_dds__Vector3_& v) noexcept { return {v.x, v.y, v.z}; }
Vec3 vec(const geometry_msgs_msg_dds__Point_& v) noexcept { return {v.x, v.y, v.z}; }
Quat quat(const geometry_msgs_msg_dds__Quaternion_& q) noexcept {
  return Quat(q.w, q.x, q.y, q.z).normalized();
}
geometry_msgs_msg_dds__Vector3_ wire_vec(const Vec3& v) noexcept { return {v.x(), v.y(), v.z()}; }
geometry_msgs_msg_dds__Point_ wire_point(const Vec3& v) noexcept { return {v.x(), v.y(), v.z()}; }
geometry_msgs_msg_dds__Quaternion_ wire_quat(const Quat& q) noexcept {
  return {q.x(), q.y(), q.z(), q.w()};
}
// The C structs take char*; Cyclone's write only reads it.
char* c_str(const std::string& s) noexcept { return const_cast<char*>(s.c_str()); }
}  // namespace

builtin_interfaces_msg_dds__Time_ to_ros_time(double t) noexcept {
  if (!(t > 0.0)) return {0, 0};
  if (t >= 2147483647.0) return {2147483647, kNanoPerSecond - 1};
  double whole = std::floor(t);
  auto ns = static_cast<std::int64_t>(std::llround((t - whole) * 1e9));
  if (ns >= kNanoPerSecond) {  // 0.9999999999 rounds up into the next second
    whole += 1.0;
    ns -= kNanoPerSecond;
  }
  return {static_cast<std::int32_t>(whole), static_cast<std::uint32_t>(ns)};
}

double from_ros_time(const builtin_interfaces_msg_dds__Time_& t) noexcept {
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
}

const char* to_string(WireCheck c) noexcept {
  switch (c) {
    case WireCheck::ok:
      return "ok";
    case WireCheck::wrong_sizes:
      return "wrong_sizes";
    case WireCheck::too_many_joints:
      return "too_many_joints";
    case WireCheck::not_finite:
      return "not_finite";
    case WireCheck::bad_stamp:
      return "bad_stamp";
    case WireCheck::bad_quaternion:
      return "bad_quaternion";
  }
  return "unknown";
}

WireCheck decode(const sensor_msgs_msg_dds__JointState_& w, JointStateSample& out) noexcept {
  if (w.header.stamp.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  const std::uint32_t n = w.position._length;
  if (w.name._length != n && w.name._length != 0) return WireCheck::wrong_sizes;
  if (w.velocity._length != n && w.velocity._length != 0) return WireCheck::wrong_sizes;
  if (w.effort._length != n && w.effort._length != 0) return WireCheck::wrong_sizes;
  if (n > static_cast<std::uint32_t>(kMaxJoints)) return WireCheck::too_many_joints;
  if (!finite(w.position._buffer, n) || !finite(w.velocity._buffer, w.velocity._length) ||
      !finite(w.effort._buffer, w.effort._length))
    return WireCheck::not_finite;
  out.stamp = from_ros_time(w.header.stamp);
  const auto copy = [](const dds_sequence_double& s, JointVec& v) {
    v.resize(static_cast<Eigen::Index>(s._length));
    for (std::uint32_t i = 0; i < s._length; ++i) v[i] = s._buffer[i];
  };
  copy(w.position, out.position);
  copy(w.velocity, out.velocity);
  copy(w.effort, out.effort);
  return WireCheck::ok;
}

WireCheck decode(const geometry_msgs_msg_dds__WrenchStamped_& w, WrenchSample& out) noexcept {
  if (w.header.stamp.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  if (!finite(w.wrench.force) || !finite(w.wrench.torque)) return WireCheck::not_finite;
  out.stamp = from_ros_time(w.header.stamp);
  out.wrench.force = vec(w.wrench.force);
  out.wrench.torque = vec(w.wrench.torque);
  return WireCheck::ok;
}

WireCheck decode(const geometry_msgs_msg_dds__PoseStamped_& w, PoseSample& out) noexcept {
  if (w.header.stamp.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  if (!finite(w.pose.position)) return WireCheck::not_finite;
  if (!unit(w.pose.orientation)) return WireCheck::bad_quaternion;
  out.stamp = from_ros_time(w.header.stamp);
  out.pose.position = vec(w.pose.position);
  out.pose.orientation = quat(w.pose.orientation);
  return WireCheck::ok;
}

WireCheck decode(const tandem_msgs_msg_dds__SkeletonFused_& w, SkeletonSample& out) noexcept {
  if (w.header.stamp.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  if (!std::isfinite(w.age)) return WireCheck::not_finite;
  for (int j = 0; j < model::kSkeletonJoints; ++j) {
    if (!w.valid[j]) continue;
    if (!finite(w.position[j])) return WireCheck::not_finite;
    if (!unit(w.orientation[j])) return WireCheck::bad_quaternion;
  }
  out.stamp = from_ros_time(w.header.stamp);
  for (int j = 0; j < model::kSkeletonJoints; ++j) {
    out.valid[j] = w.valid[j];
    out.position[j] = w.valid[j] ? vec(w.position[j]) : Vec3::Zero();
    out.orientation[j] = w.valid[j] ? quat(w.orientation[j]) : Quat::Identity();
  }
  out.known = w.known;
  out.age = w.age;
  return WireCheck::ok;
}

WireCheck decode(const tandem_msgs_msg_dds__BodyCapsules_& w, BodyCapsulesSample& out) noexcept {
  if (w.header.stamp.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  if (w.guarded_parts < 0 || w.guarded_parts > model::kBodyParts) return WireCheck::wrong_sizes;
  if (!std::isfinite(w.max_growth)) return WireCheck::not_finite;
  for (int i = 0; i < model::kBodyParts; ++i) {
    if (std::isnan(w.age[i])) return WireCheck::not_finite;
    if (!w.valid[i]) continue;
    if (!finite(w.a[i]) || !finite(w.b[i]) || !std::isfinite(w.radius[i]) || w.radius[i] < 0.0 ||
        !finite(w.velocity_a[i]) || !finite(w.velocity_b[i]) || !finite(w.acceleration_a[i]) ||
        !finite(w.acceleration_b[i]) || !std::isfinite(w.radius_rate[i]) ||
        !std::isfinite(w.radius_acceleration[i]))
      return WireCheck::not_finite;
  }
  out.stamp = from_ros_time(w.header.stamp);
  out.body.stamp = out.stamp;
  for (int i = 0; i < model::kBodyParts; ++i) {
    model::BodyCapsule& p = out.body.parts[static_cast<std::size_t>(i)];
    p.capsule.a = vec(w.a[i]);
    p.capsule.b = vec(w.b[i]);
    p.capsule.radius = w.radius[i];
    p.usable = w.valid[i];
    p.velocity_a = vec(w.velocity_a[i]);
    p.velocity_b = vec(w.velocity_b[i]);
    p.acceleration_a = vec(w.acceleration_a[i]);
    p.acceleration_b = vec(w.acceleration_b[i]);
    p.age = w.age[i];
    p.radius_rate = w.radius_rate[i];
    p.radius_acceleration = w.radius_acceleration[i];
    p.guarded = w.guarded[i];
  }
  out.known = w.known;
  out.guarded_parts = w.guarded_parts;
  out.max_growth = w.max_growth;
  out.guard_tripped = w.guard_tripped;
  return WireCheck::ok;
}

WireCheck decode(const tandem_msgs_msg_dds__SimTick_& w, SimTickSample& out) noexcept {
  if (w.clock.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  if (!std::isfinite(w.time)) return WireCheck::not_finite;
  if (w.time < 0.0 || std::abs(w.time - from_ros_time(w.clock)) > 1e-6) return WireCheck::bad_stamp;
  out.time = w.time;
  out.index = w.index;
  out.run = w.run;
  out.seed = w.seed;
  out.true_radii = w.true_radii;
  out.end = w.end;
  return WireCheck::ok;
}

WireCheck decode(const rosgraph_msgs_msg_dds__Clock_& w, ClockSample& out) noexcept {
  if (w.clock.nanosec >= kNanoPerSecond) return WireCheck::bad_stamp;
  out.stamp = from_ros_time(w.clock);
  return WireCheck::ok;
}

JointStateEncoder::JointStateEncoder(std::vector<std::string> names, std::string frame_id)
    : names_(std::move(names)), frame_id_(std::move(frame_id)) {
  if (names_.size() > static_cast<std::size_t>(kMaxJoints))
    throw std::invalid_argument("JointStateEncoder: more joint names than kMaxJoints");
  for (const std::string& n : names_) name_ptrs_.push_back(c_str(n));
  const auto n = static_cast<std::uint32_t>(names_.size());
  msg_.header.frame_id = c_str(frame_id_);
  msg_.name = {n, n, name_ptrs_.data(), false};
  msg_.position = {n, 0, position_.data(), false};
  msg_.velocity = {n, 0, velocity_.data(), false};
  msg_.effort = {n, 0, effort_.data(), false};
}

const sensor_msgs_msg_dds__JointState_& JointStateEncoder::encode(
    const JointStateSample& s) noexcept {
  const auto n = static_cast<std::uint32_t>(names_.size());
  const auto fill = [n](const JointVec& v, std::array<double, kMaxJoints>& buf,
                        dds_sequence_double& seq) {
    const auto len = std::min<std::uint32_t>(n, static_cast<std::uint32_t>(v.size()));
    for (std::uint32_t i = 0; i < len; ++i) buf[i] = v[i];
    seq._length = len;
  };
  msg_.header.stamp = to_ros_time(s.stamp);
  fill(s.position, position_, msg_.position);
  fill(s.velocity, velocity_, msg_.velocity);
  fill(s.effort, effort_, msg_.effort);
  return msg_;
}

std_msgs_msg_dds__Header_ make_header(double stamp, const std::string& frame_id) noexcept {
  return {to_ros_time(stamp), c_str(frame_id)};
}

geometry_msgs_msg_dds__WrenchStamped_ encode(const WrenchSample& s,
                                             const std::string& frame_id) noexcept {
  return {make_header(s.stamp, frame_id), {wire_vec(s.wrench.force), wire_vec(s.wrench.torque)}};
}

geometry_msgs_msg_dds__PoseStamped_ encode(const PoseSample& s,
                                           const std::string& frame_id) noexcept {
  return {make_header(s.stamp, frame_id),
          {wire_point(s.pose.position), wire_quat(s.pose.orientation)}};
}

tandem_msgs_msg_dds__SkeletonFused_ encode(const SkeletonSample& s,
                                           const std::string& frame_id) noexcept {
  tandem_msgs_msg_dds__SkeletonFused_ w{};
  w.header = make_header(s.stamp, frame_id);
  for (int j = 0; j < model::kSkeletonJoints; ++j) {
    w.position[j] = wire_point(s.position[j]);
    w.orientation[j] = wire_quat(s.orientation[j]);
    w.valid[j] = s.valid[j];
  }
  w.known = s.known;
  w.age = s.age;
  return w;
}

rosgraph_msgs_msg_dds__Clock_ encode_clock(double t) noexcept { return {to_ros_time(t)}; }

tandem_msgs_msg_dds__BodyCapsules_ encode(const BodyCapsulesSample& s,
                                          const std::string& frame_id) noexcept {
  tandem_msgs_msg_dds__BodyCapsules_ w{};
  w.header = make_header(s.stamp, frame_id);
  for (int i = 0; i < model::kBodyParts; ++i) {
    const model::BodyCapsule& p = s.body.parts[static_cast<std::size_t>(i)];
    w.a[i] = wire_point(p.capsule.a);
    w.b[i] = wire_point(p.capsule.b);
    w.radius[i] = p.capsule.radius;
    w.valid[i] = p.usable;
    w.velocity_a[i] = wire_vec(p.velocity_a);
    w.velocity_b[i] = wire_vec(p.velocity_b);
    w.acceleration_a[i] = wire_vec(p.acceleration_a);
    w.acceleration_b[i] = wire_vec(p.acceleration_b);
    w.age[i] = p.age;
    w.radius_rate[i] = p.radius_rate;
    w.radius_acceleration[i] = p.radius_acceleration;
    w.guarded[i] = p.guarded;
  }
  w.known = s.known;
  w.guarded_parts = s.guarded_parts;
  w.max_growth = s.max_growth;
  w.guard_tripped = s.guard_tripped;
  return w;
}

tandem_msgs_msg_dds__SimTick_ encode(const SimTickSample& s) noexcept {
  return {to_ros_time(s.time), s.time, s.index, s.run, s.seed, s.true_radii, s.end};
}

}  // namespace tandem::runtime
