#pragma once
/// A scripted whole-body human motion around the robot's table (thesis ch. 6, sec. 6.4 and fig.
/// 6.7; DESIGN.md §8): the person walks up to the table, stands still, reaches across the robot's
/// workspace with one arm while leaning in, brings the arm back, steps back, turns and walks away.
///
/// The body is a kinematic tree (root translation and heading, torso lean and sway, head nod,
/// per arm a swing, a spherical shoulder and an elbow, per leg a hip and a knee) whose every
/// degree of freedom follows a scalar trajectory made of minimum-jerk steps (Flash & Hogan 1985)
/// and windowed oscillations (gait, arm swing, idle sway). Every trajectory is C2 (continuous
/// velocity and acceleration), so positions, velocities, accelerations, link orientations,
/// angular velocities and angular accelerations of the 17 skeleton joints are exact, propagated
/// analytically through the tree like the velocities of a serial robot.
///
/// Ranges and sources:
///  - walking: peak speed ≤ 1.6 m/s (ISO 13855's walking speed); comfortable walking 1.2–1.4 m/s
///    with a stride frequency of 0.85–1.0 Hz (Grieve & Gear 1966; Bertram & Ruina 2001); the walk
///    is a minimum-jerk displacement, so its peak speed is 1.875 × the mean speed;
///  - arm swing during gait 0.15–0.35 rad, in anti-phase with the same-side leg (Collins et al.
///    2009); hip flexion ±0.35 rad, knee flexion up to 0.6 rad in swing (Winter 2009, ch. 1);
///  - standing still is never perfectly still: postural sway of 0.5–1.5 cm at 0.2–0.4 Hz (the
///    thesis notes "little movements of the human body even when it is still", sec. 6.5.1);
///  - reaching: a minimum-jerk hand movement of ~1 s; the torso leans in (hip flexion) just
///    enough that the shoulder–target distance is `reach_fraction` of the arm length, at least
///    `min_lean`; the elbow points down and outwards;
///  - bone lengths: models/humans/default.yaml (a 1.75 m adult, Drillis & Contini 1966 via Winter
///    2009), scaled by `height_scale`; default_adult_bone_lengths() holds the same values.
/// Person-to-person variability (timing ±10 %, walking speed −15…+5 %, standing point within
/// 5 cm, sway, gait and swing amplitudes) is drawn from `seed`; the reach target itself is
/// exact: the hand joint passes through it at timeline().reach.
///
/// Frames: everything in the robot base frame R (z up, table top at z = 0, base at the origin).
/// Each joint carries the orientation of its link (model/skeleton.hpp): a frame whose z axis
/// runs along the bone from the joint to the next joint (pelvis→neck, neck→head, shoulder→elbow,
/// elbow→wrist, wrist→hand, hip→knee, knee→ankle); head, hand and ankle carry the frame of the
/// bone that ends at them. The torso frame has x forward and y to the person's left.

#include <array>
#include <cstdint>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/skeleton.hpp"
#include "tandem/sim/human_source.hpp"

namespace tandem::sim {

/// Bone lengths of a generic 1.75 m adult (m), in model::kBones order: the values of
/// models/humans/default.yaml (spine 0.49, neck 0.17, shoulder 0.17, upper arm 0.33, forearm
/// 0.26, hand 0.08, hip 0.10, thigh 0.43, shin 0.43; a test keeps the two equal).
std::array<double, model::kBones.size()> default_adult_bone_lengths() noexcept;

/// The script and the person (defaults: a person walks in from the back right of the table, stands
/// at its far edge, reaches across the robot to a point 35 cm in front of the base, and leaves).
/// Ground points (start, stand, exit) use x and y only (robot frame, m).
struct HumanMotionParams {
  double height_scale = 1.0;    ///< scales every bone length (1 = the given body)
  double floor_height = -0.80;  ///< m, z of the floor in the robot frame (table top at 0)
  double ankle_height = 0.08;   ///< m, ankle joint above the floor (scaled with height)
  Vec3 start{3.2, 1.4, 0.0};    ///< m, where the person appears (x, y)
  Vec3 stand{0.85, 0.10, 0.0};  ///< m, standing point at the table (x, y), ±5 cm per person
  Vec3 exit{2.6, -2.2, 0.0};    ///< m, where the person leaves to (x, y)
  Vec3 reach_target{0.35, 0.15, 0.25};  ///< m, the hand joint passes through this point
  bool right_hand = true;               ///< reach with the right (true) or the left arm
  double walk_speed = 1.3;              ///< m/s, peak walking speed, ≤ 1.6 (ISO 13855)
  double t_start = 0.5;                 ///< s standing at the start before walking in
  double stand_before = 2.5;            ///< s standing still at the table before reaching
  double reach_duration = 1.1;          ///< s, hand out to the target (minimum jerk)
  double hold_duration = 0.4;           ///< s at the target
  double return_duration = 1.0;         ///< s, hand back to rest
  double stand_after = 1.0;             ///< s standing before stepping back
  double step_back = 0.4;               ///< m stepped back from the table
  double step_back_duration = 1.2;      ///< s
  double turn_duration = 1.0;           ///< s to turn towards the exit
  double end_rest = 0.5;                ///< s standing at the exit at the end
  double min_lean = 0.12;               ///< rad, torso lean of every reach ("leans in")
  double max_lean = 0.7;                ///< rad, torso lean limit (the reach fails beyond it)
  double reach_fraction = 0.9;          ///< shoulder–target distance / arm length at the reach
  double sway_amplitude = 0.01;  ///< m, postural sway while standing (per person ×0.5–1.5)
  double variability = 1.0;      ///< scales the drawn person-to-person variations (0: none)
  int seed = 1;                  ///< person and timing variations

  template <class V>
  void visit(V& v) {
    v("height_scale", height_scale, Range::closed(0.6, 1.3));
    v("floor_height", floor_height, Range::closed(-1.5, 0.0), "m");
    v("ankle_height", ankle_height, Range::closed(0.0, 0.2), "m");
    v("start", start, Range::closed(-20.0, 20.0), "m");
    v("stand", stand, Range::closed(-20.0, 20.0), "m");
    v("exit", exit, Range::closed(-20.0, 20.0), "m");
    v("reach_target", reach_target, Range::closed(-5.0, 5.0), "m");
    v("right_hand", right_hand);
    v("walk_speed", walk_speed, Range::closed(0.2, 1.6), "m/s");
    v("t_start", t_start, Range::non_negative(), "s");
    v("stand_before", stand_before, Range::non_negative(), "s");
    v("reach_duration", reach_duration, Range::closed(0.3, 5.0), "s");
    v("hold_duration", hold_duration, Range::non_negative(), "s");
    v("return_duration", return_duration, Range::closed(0.3, 5.0), "s");
    v("stand_after", stand_after, Range::non_negative(), "s");
    v("step_back", step_back, Range::closed(0.0, 1.5), "m");
    v("step_back_duration", step_back_duration, Range::closed(0.3, 5.0), "s");
    v("turn_duration", turn_duration, Range::closed(0.2, 5.0), "s");
    v("end_rest", end_rest, Range::non_negative(), "s");
    v("min_lean", min_lean, Range::closed(0.0, 1.0), "rad");
    v("max_lean", max_lean, Range::closed(0.0, 1.2), "rad");
    v("reach_fraction", reach_fraction, Range::closed(0.5, 0.97));
    v("sway_amplitude", sway_amplitude, Range::closed(0.0, 0.05), "m");
    v("variability", variability, Range::closed(0.0, 2.0));
    v("seed", seed, Range::non_negative());
  }
};

/// What the person is doing.
enum class HumanPhase : std::uint8_t {
  waiting,        ///< standing at the start
  walking_in,     ///< walking up to the table
  standing,       ///< standing at the table (still, postural sway only)
  reaching,       ///< hand and torso going out to the target
  holding,        ///< hand at the target
  returning,      ///< hand and torso coming back
  stepping_back,  ///< a step back from the table
  turning,        ///< turning towards the exit
  walking_out,    ///< walking away
  gone,           ///< standing at the exit, end of the script
};
const char* to_string(HumanPhase p) noexcept;

/// Times (s) of the script, after the person's variations.
struct HumanTimeline {
  double walk_in_start = 0.0, arrive = 0.0;  ///< walking in
  double still_start = 0.0;                  ///< standing still from (turned to the table)
  double reach_start = 0.0;                  ///< hand leaves
  double reach = 0.0;                        ///< hand at reach_target
  double return_start = 0.0, return_end = 0.0;
  double step_back_start = 0.0, step_back_end = 0.0;
  double turn_start = 0.0, turn_end = 0.0;
  double walk_out_start = 0.0, walk_out_end = 0.0;
  double end = 0.0;  ///< end of the script (the person stays at the exit after it)
};

/// Ground truth of one joint at one instant, robot frame.
struct HumanJointState {
  Vec3 position{Vec3::Zero()};              ///< m
  Vec3 velocity{Vec3::Zero()};              ///< m/s
  Vec3 acceleration{Vec3::Zero()};          ///< m/s²
  Quat orientation{Quat::Identity()};       ///< link frame (see the file comment)
  Vec3 angular_velocity{Vec3::Zero()};      ///< rad/s of the link, in the robot frame
  Vec3 angular_acceleration{Vec3::Zero()};  ///< rad/s², in the robot frame
};

/// The whole skeleton at one instant.
struct HumanState {
  double t = 0.0;  ///< s
  HumanPhase phase = HumanPhase::waiting;
  std::array<HumanJointState, model::kSkeletonJoints> joints{};

  const HumanJointState& joint(model::SkeletonJoint j) const noexcept {
    return joints[static_cast<std::size_t>(model::index(j))];
  }
  /// The true skeleton as a SkeletonFrame (robot frame, camera = -1, every joint valid).
  model::SkeletonFrame frame() const noexcept;
};

/// A scripted, seeded person (see the file comment). Immutable after construction; evaluate()
/// may be called at any time, in any order (before 0 and after the end the pose is held).
class HumanMotion final : public HumanSource {
 public:
  /// Builds the script: validates `p` (ConfigError naming the field), draws the person's
  /// variations from p.seed, solves the torso lean and the arm configuration so that the hand
  /// joint is at p.reach_target at timeline().reach. Throws ConfigError when the target cannot be
  /// reached from the standing point within max_lean, or is too close to the shoulder.
  /// `bone_lengths` (m, model::kBones order) are scaled by p.height_scale.
  explicit HumanMotion(
      const HumanMotionParams& p,
      const std::array<double, model::kBones.size()>& bone_lengths = default_adult_bone_lengths());

  /// Ground truth at time t (s). Allocation-free.
  void evaluate(double t, HumanState& out) const noexcept;
  HumanState state(double t) const noexcept;
  /// The true skeleton at t (robot frame, camera = -1, all valid).
  model::SkeletonFrame skeleton(double t) const noexcept override;
  HumanPhase phase(double t) const noexcept;

  const HumanTimeline& timeline() const noexcept { return timeline_; }
  double duration() const noexcept { return timeline_.end; }
  /// Bone lengths of this person (m, model::kBones order), constant over the motion.
  const std::array<double, model::kBones.size()>& bone_lengths() const noexcept { return bones_; }
  /// Torso lean at the reach (rad), as solved.
  double lean() const noexcept { return lean_; }
  /// Elbow flexion at the reach (rad, 0 = straight arm), as solved.
  double elbow_flexion() const noexcept { return elbow_; }
  /// Peak walking speed of the pelvis actually scripted (m/s, ≤ 1.6).
  double peak_walk_speed() const noexcept { return walk_speed_; }
  const HumanMotionParams& params() const noexcept { return p_; }

  // The trajectory building blocks, public for their tests.
  /// A minimum-jerk step of `delta` from t0 over T.
  struct Step {
    double t0 = 0.0, T = 1.0, delta = 0.0;
  };
  /// amp · w(τ) · (offset + sin(2π freq t + phase)), τ = (t − t0)/T, w = 64 τ³ (1 − τ)³ on
  /// [0, 1] and 0 outside: an oscillation faded in and out with a C2 window.
  struct Wave {
    double t0 = 0.0, T = 1.0, amp = 0.0, freq = 1.0, phase = 0.0, offset = 0.0;
  };
  /// One degree of freedom: base + Σ steps + Σ waves, with its first two derivatives.
  struct Channel {
    double base = 0.0;
    std::vector<Step> steps;
    std::vector<Wave> waves;
    void eval(double t, double& q, double& qd, double& qdd) const noexcept;
  };

 private:
  enum class NodeType : std::uint8_t { fixed, revolute, prismatic };
  /// One frame of the tree: offset (parent frame), fixed rotation, then the degree of freedom.
  struct Node {
    int parent = -1;
    Vec3 offset{Vec3::Zero()};
    Mat3 fixed_rotation{Mat3::Identity()};
    NodeType type = NodeType::fixed;
    Vec3 axis{Vec3::UnitZ()};  ///< in the node frame after the fixed rotation
    int channel = -1;
  };
  struct NodeState {
    Mat3 R{Mat3::Identity()};
    Vec3 p{Vec3::Zero()}, v{Vec3::Zero()}, a{Vec3::Zero()};
    Vec3 w{Vec3::Zero()}, dw{Vec3::Zero()};
  };
  static constexpr int kMaxNodes = 32;
  using NodeStates = std::array<NodeState, kMaxNodes>;

  int add_node(const Node& n);
  int add_channel(double base);
  void forward(double t, NodeStates& s) const noexcept;
  void build(const HumanMotionParams& p);
  void solve_reach();

  HumanMotionParams p_;
  std::array<double, model::kBones.size()> bones_{};
  HumanTimeline timeline_;
  std::vector<Node> nodes_;
  std::vector<Channel> channels_;
  /// Per skeleton joint: the node giving its position and the node giving its link orientation.
  std::array<int, model::kSkeletonJoints> position_node_{};
  std::array<int, model::kSkeletonJoints> orientation_node_{};
  // Channels and nodes the reach solver changes.
  int ch_lean_ = -1, ch_nod_ = -1, ch_reach_ = -1, ch_elbow_ = -1;
  int node_reach_ = -1, node_swing_ = -1;
  double lean_ = 0.0, elbow_ = 0.0, elbow_rest_ = 0.0, walk_speed_ = 0.0;
  double arm_length_ = 0.0, upper_arm_ = 0.0, forearm_hand_ = 0.0;
};

}  // namespace tandem::sim
