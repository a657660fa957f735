#pragma once
/// A live simulated person at the robot's table (issue 18; DESIGN.md §8): stepped with the cell,
/// it follows a task script — rest the hand on the table, reach for an object on the table, for
/// the robot's tool, come back, rest — and re-targets online: a reach for the tool aims, every
/// step, at the tool's *live* position (from the cell), and a reach whose straight path passes
/// the robot waits for it to move on, then goes round over it.
///
/// Reach laws and person-to-person variation are those of sim/reaching_human (sample_person:
/// duration t0 + k·distance, clamped to 0.5–1.5 s, peak speeds up to ~1 m/s; phase-warp
/// asymmetry |a| ≤ 0.3; a lateral arc of up to 10 % of the distance; 8–12 Hz tremor of
/// 0.3–1.5 mm). The pace also varies within a reach (a second phase warp b·sin(2πτ)·τ(1−τ),
/// |b| ≤ `pace_variation`, keeping the phase monotonic and the end speeds zero) and between
/// reaches (±10 % per reach, the rest and dwell drawn per reach). Corrective sub-movements of
/// reaching_human are not modelled here.
///
/// Body: a sim::HumanMotion standing at the table (postural sway, no scripted reach) gives every
/// joint but the reaching arm; the torso leans in about the hips (minimum-jerk with the reach)
/// just enough that the shoulder–target distance is at most `reach_fraction` of the arm, and
/// the arm is solved analytically (two links, the wrist straight, the elbow down and out).
/// Frames: the robot base frame (z up, table top at z = 0), m, s.

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/sim/human_motion.hpp"
#include "tandem/sim/human_source.hpp"
#include "tandem/sim/reaching_human.hpp"

namespace tandem::sim {

/// Where a reach goes.
enum class LiveTarget : std::uint8_t { home = 0, object, tool };
const char* to_string(LiveTarget t) noexcept;

struct LivePersonParams {
  /// The body at the table: stand (x, y), height_scale, sway, right_hand, seed (replaced by
  /// LivePersonParams::seed). Its own reach is never reached (scheduled after the run).
  HumanMotionParams body;
  Vec3 home{0.62, 0.28, 0.03};  ///< m, where the hand rests on the table (±5 cm per person)
  /// m, objects on the table (each person sees them moved by up to object_jitter). Not in
  /// visit(): a scenario reads them as a list.
  std::vector<Vec3> objects{{0.62, -0.05, 0.05}, {0.55, 0.22, 0.05}};
  /// Task script: −1 the tool, k ≥ 0 object k, each followed by the way home (or, for an
  /// object, a chain to the next entry when that is an object too and chance allows). Empty:
  /// drawn — from home the tool with tool_probability, else an object, uniformly.
  std::vector<int> script;
  /// The script is fed live by a caller (append_script(), e.g. the cell's task dispatch):
  /// nothing is drawn, and the person rests at home once the entries fed so far are done.
  bool on_demand = false;
  double object_jitter = 0.02;              ///< m
  double tool_probability = 0.35;           ///< of reaches leaving home (drawn script)
  double chain_probability = 0.2;           ///< at an object, chance to go on to another one
  double initial_rest = 1.5;                ///< s at home at the start
  double rest_min = 0.8, rest_max = 2.0;    ///< s at home between reaches
  double dwell_min = 0.3, dwell_max = 0.9;  ///< s at a target (holding still)
  /// m: a reach for the tool ends this far short of the tool point (hand joint to TCP, along
  /// the approach): the hand comes up to the gripper, waiting to take a part, and does not push
  /// into it (0.25 m: with the hand's 8 cm and the gripper's ~4 cm radii, ~13 cm between the
  /// surfaces, just beyond the safety layer's D_s of 10 cm).
  double tool_standoff = 0.25;
  /// m/s: the aim of a reach for the tool follows the live tool at most this fast (people
  /// re-target smoothly; a hand that jumped with every tool motion would not be a hand).
  double retarget_speed = 0.5;
  double tempo = 1.0;            ///< scales every duration law (reaching_human's tempo)
  double pace_variation = 0.12;  ///< b of the within-reach phase warp, ≤ 0.15
  /// m: the robot (any of the given points) nearer than this to the straight hand path is in
  /// the way (points as near the start, e.g. the tool the hand leaves, do not count): the
  /// reach waits, at most max_wait, then goes round (arc raised by go_round_height).
  double in_the_way = 0.12;
  double max_wait = 1.0;          ///< s
  double go_round_height = 0.25;  ///< m
  double reach_fraction = 0.9;    ///< shoulder–target distance / arm length, at most
  double max_lean = 0.7;          ///< rad
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v.section("body", body);
    v("on_demand", on_demand);
    v("home", home, Range::closed(-5.0, 5.0), "m");
    v("object_jitter", object_jitter, Range::closed(0.0, 0.2), "m");
    v("tool_probability", tool_probability, Range::closed(0.0, 1.0));
    v("chain_probability", chain_probability, Range::closed(0.0, 1.0));
    v("initial_rest", initial_rest, Range::non_negative(), "s");
    v("rest_min", rest_min, Range::non_negative(), "s");
    v("rest_max", rest_max, Range::non_negative(), "s");
    v("dwell_min", dwell_min, Range::non_negative(), "s");
    v("dwell_max", dwell_max, Range::non_negative(), "s");
    v("tool_standoff", tool_standoff, Range::closed(0.0, 0.5), "m");
    v("retarget_speed", retarget_speed, Range::non_negative(), "m/s");
    v("tempo", tempo, Range::closed(0.5, 2.0));
    v("pace_variation", pace_variation, Range::closed(0.0, 0.15));
    v("in_the_way", in_the_way, Range::closed(0.0, 1.0), "m");
    v("max_wait", max_wait, Range::non_negative(), "s");
    v("go_round_height", go_round_height, Range::closed(0.0, 1.0), "m");
    v("reach_fraction", reach_fraction, Range::closed(0.5, 0.97));
    v("max_lean", max_lean, Range::closed(0.0, 1.2), "rad");
    v("seed", seed, Range::non_negative());
  }
};

/// One reach, as it happened.
struct LiveReach {
  int index = 0;
  LiveTarget target = LiveTarget::home;
  int object = -1;                    ///< object index (target object)
  double t_request = 0.0;             ///< s, when the person wanted to start
  double t_start = 0.0, t_end = 0.0;  ///< s, hand leaves / arrives
  double dwell_end = 0.0;             ///< s, end of the hold at the target
  double duration = 0.0;              ///< s, t_end − t_start
  Vec3 from{Vec3::Zero()};            ///< m
  Vec3 to{Vec3::Zero()};              ///< m, where the hand arrived (for the tool: re-targeted)
  double peak_speed = 0.0;            ///< m/s, of the hand joint over the steps (tremor included)
  bool waited = false;                ///< the robot was in the way at the start
  bool went_round = false;            ///< it still was after max_wait: the arc went over it
};

/// The live person (see the file comment). Not real-time code (the simulator's).
class LivePerson final : public HumanSource {
 public:
  /// Validates (ConfigError naming the field), draws the person from p.seed.
  explicit LivePerson(
      const LivePersonParams& p,
      const std::array<double, model::kBones.size()>& bone_lengths = default_adult_bone_lengths());

  /// Advances the person to time t (s, increasing): `tool` is the robot's live tool point
  /// (TCP, m), `robot` points on the robot (e.g. capsule end points) for the in-the-way test.
  void step(double t, const Vec3& tool, const std::vector<Vec3>& robot);

  /// on_demand: queues script entries (−1 the tool, k ≥ 0 object k; ConfigError naming
  /// `what` for another value); a person resting for good starts on them at the next step.
  void append_script(const std::vector<int>& entries, const std::string& what);
  /// on_demand: every entry fed so far is done and the person rests at home (after the rest
  /// that ends a reach home).
  bool idle() const noexcept;
  /// The person leaves the cell: the entries not begun are dropped, the reach in progress
  /// ends and the hand comes home, and no entry is taken any more.
  void leave() noexcept;
  bool left() const noexcept { return left_; }

  /// The true skeleton at t, for t within the current step (the plan as re-targeted last).
  model::SkeletonFrame skeleton(double t) const noexcept override;
  /// The reaching hand joint at t (same validity), m.
  Vec3 hand(double t) const noexcept;

  /// Reaches begun so far (the last one may be in progress).
  const std::vector<LiveReach>& reaches() const noexcept { return reaches_; }
  /// True while the hand is moving (a reach in progress).
  bool moving() const noexcept { return phase_ == Phase::reaching; }
  /// The reach in progress or last begun; −1 before the first.
  int current_reach() const noexcept { return static_cast<int>(reaches_.size()) - 1; }
  /// This person's objects (jittered), m.
  const std::vector<Vec3>& objects() const noexcept { return person_.objects; }
  const Vec3& home() const noexcept { return person_.home; }
  const ReachingPerson& style() const noexcept { return person_; }
  model::SkeletonJoint hand_joint() const noexcept;
  const LivePersonParams& params() const noexcept { return p_; }

 private:
  enum class Phase : std::uint8_t { resting, waiting, reaching, dwelling };
  struct Plan {
    Vec3 from{Vec3::Zero()}, to{Vec3::Zero()}, arc{Vec3::Zero()};
    double t0 = 0.0, T = 1.0, asym = 0.0, pace = 0.0;
    double lean_from = 0.0, lean_to = 0.0;
  };
  double phase_of(double t) const noexcept;  // s of the plan's minimum-jerk shape
  Vec3 planned_hand(double t) const noexcept;
  double lean_at(double t) const noexcept;
  double lean_for(const Vec3& target) const noexcept;  // rad, torso lean to reach target
  void next_target();
  void begin_reach(double t, const Vec3& tool, const std::vector<Vec3>& robot);
  bool in_the_way(const Vec3& from, const Vec3& to, const std::vector<Vec3>& robot) const;

  LivePersonParams p_;
  HumanMotion body_;
  ReachingPerson person_;
  std::mt19937_64 rng_;
  Phase phase_ = Phase::resting;
  Plan plan_;
  double phase_until_ = 0.0;  // s: end of the rest, dwell or wait
  double t_ = 0.0;            // s, last step
  double tremor_phase_[3] = {0.0, 0.0, 0.0};
  LiveTarget next_ = LiveTarget::home;
  int next_object_ = -1;
  std::size_t script_at_ = 0;
  std::vector<LiveReach> reaches_;
  Vec3 last_hand_{Vec3::Zero()};
  bool have_last_hand_ = false;
  bool left_ = false;
  double upper_arm_ = 0.0, forearm_hand_ = 0.0, forearm_ = 0.0;
};

}  // namespace tandem::sim
