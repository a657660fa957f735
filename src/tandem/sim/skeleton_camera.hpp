#pragma once
/// A simulated RGB-D skeleton tracker (thesis sec. 6.4.1; a Kinect v2 / RealSense-class camera with
/// a body-tracking SDK; DESIGN.md §8): it looks at the true skeleton and reports, at 30 Hz with
/// its own phase, a model::SkeletonFrame in its own optical frame, late, noisy and imperfect.
///
/// What it gets wrong, each seeded and switchable (ranges from the literature on Kinect-class body
/// tracking: Wang et al. 2015, Otte et al. 2016, Shotton et al. 2013):
///  - calibration: the camera's true pose differs from its nominal pose (the one a calibration
///    would give, X_RC) by `calibration_error_translation` (m) and `calibration_error_rotation`
///    (rad) in seeded directions; it sees the world from the true pose;
///  - timing: capture every `period` from `phase`, stamped with the capture time plus a small
///    stamp noise, delivered `latency` (+ jitter) later;
///  - noise: per joint, lateral std a + b·z and depth std c + d·z² (z = depth, m), times
///    `noise_scale`; orientation noise (a random rotation of std `orientation_noise` per axis);
///  - bone-length jitter: every bone's far joint slides along the bone by a slowly varying
///    fraction (two sinusoids of 0.2–1 Hz per bone, RMS `bone_jitter`): the tracker's links
///    change length (what the skeleton-bones correction of sec. 6.4.3 corrects);
///  - field of view and range: joints outside the frustum are lost; a frame without a visible
///    joint is not published (no body);
///  - dropouts (whole frames), per-joint losses (valid = false, NaN position), rare NaN positions
///    flagged valid (a faulty driver), outliers: one joint jumping 0.15–0.5 m, the whole skeleton
///    jumping, or a link orientation flipped by 180° (for one frame each);
///  - occlusion episodes: scheduled intervals where the camera sees nothing (no frames) or only
///    loses given joints; optionally it first keeps sending the last frame, frozen, with new
///    stamps (the behaviour seen in the thesis's fig. 6.15).
///
/// Frames: the camera frame C is an optical frame (z along the optical axis = depth, x right,
/// y down); poses X_RC map camera points to the robot base frame R (z up).

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/skeleton.hpp"

namespace tandem::sim {

class HumanSource;

/// The optical-frame pose of a camera at `eye` looking at `target` (robot frame, m), with the
/// image's "up" towards +z of the robot frame. Throws ConfigError if eye == target or the view
/// is vertical.
Pose look_at(const Vec3& eye, const Vec3& target);

/// An interval in which the camera loses sight of the person (all joints, or those in `hidden`).
struct OcclusionEpisode {
  double begin = 0.0;                                 ///< s
  double end = 0.0;                                   ///< s
  bool all_joints = true;                             ///< the camera sees nothing
  std::array<bool, model::kSkeletonJoints> hidden{};  ///< joints lost when !all_joints
  /// s: with all_joints, the tracker first keeps sending its last frame, frozen, for this long.
  double freeze = 0.0;
};

/// One camera. Defaults: the primary camera K_A of the simulated cell (2.2 m from the person at
/// the table, above the robot's left), Kinect v2 field of view and range.
struct SkeletonCameraParams {
  int id = 0;                     ///< 0 = primary (K_A), 1 = secondary (K_B): SkeletonFrame::camera
  Vec3 position{-0.9, 1.3, 1.0};  ///< m, nominal optical centre (robot frame)
  Vec3 target{0.7, 0.1, 0.2};     ///< m, nominal point on the optical axis
  double period = 1.0 / 30.0;     ///< s
  double phase = -1.0;            ///< s, first capture time in [0, period); < 0: drawn from seed
  double latency = 0.05;          ///< s, capture to delivery
  double latency_jitter = 0.003;  ///< s, std of the extra delivery delay (|N|)
  double stamp_noise = 0.0005;    ///< s, std of the stamp error
  double horizontal_fov = 1.23;   ///< rad (70.6°, Kinect v2 depth)
  double vertical_fov = 1.05;     ///< rad (60°)
  double min_depth = 0.5;         ///< m
  double max_depth = 4.5;         ///< m
  double lateral_noise = 0.002;   ///< m, a of the lateral std a + b z
  double lateral_noise_per_metre = 0.001;    ///< b, m/m
  double depth_noise = 0.002;                ///< m, c of the depth std c + d z²
  double depth_noise_per_metre2 = 0.002;     ///< d, m/m²
  double orientation_noise = 0.03;           ///< rad, std per axis
  double noise_scale = 1.0;                  ///< multiplies every noise std
  double bone_jitter = 0.02;                 ///< RMS relative bone-length change
  double dropout_probability = 0.02;         ///< per frame: not published
  double joint_loss_probability = 0.01;      ///< per joint and frame: valid = false, NaN
  double nan_probability = 0.001;            ///< per joint and frame: NaN position flagged valid
  double outlier_probability = 0.01;         ///< per frame: one joint jumps
  double skeleton_jump_probability = 0.005;  ///< per frame: every joint jumps together
  double flip_probability = 0.005;           ///< per frame: one link orientation flips 180°
  double outlier_min = 0.15, outlier_max = 0.5;  ///< m, size of a jump
  /// m, true vs nominal pose (a marker calibration is good to ~0.5 cm)
  double calibration_error_translation = 0.005;
  double calibration_error_rotation = 0.005;  ///< rad (0.3°), true vs nominal pose
  int seed = 1;
  /// Scheduled occlusions (not in visit(): a scenario reads them as a list).
  std::vector<OcclusionEpisode> occlusions;

  template <class V>
  void visit(V& v) {
    v("id", id, Range::closed(0, 1));
    v("position", position, Range::closed(-20.0, 20.0), "m");
    v("target", target, Range::closed(-20.0, 20.0), "m");
    v("period", period, Range::closed(0.005, 1.0), "s");
    v("phase", phase, Range::closed(-1.0, 1.0), "s");
    v("latency", latency, Range::closed(0.0, 1.0), "s");
    v("latency_jitter", latency_jitter, Range::closed(0.0, 0.1), "s");
    v("stamp_noise", stamp_noise, Range::closed(0.0, 0.01), "s");
    v("horizontal_fov", horizontal_fov, Range::open(0.0, 3.1), "rad");
    v("vertical_fov", vertical_fov, Range::open(0.0, 3.1), "rad");
    v("min_depth", min_depth, Range::non_negative(), "m");
    v("max_depth", max_depth, Range::positive(), "m");
    v("lateral_noise", lateral_noise, Range::non_negative(), "m");
    v("lateral_noise_per_metre", lateral_noise_per_metre, Range::non_negative(), "m/m");
    v("depth_noise", depth_noise, Range::non_negative(), "m");
    v("depth_noise_per_metre2", depth_noise_per_metre2, Range::non_negative(), "m/m^2");
    v("orientation_noise", orientation_noise, Range::closed(0.0, 1.0), "rad");
    v("noise_scale", noise_scale, Range::closed(0.0, 10.0));
    v("bone_jitter", bone_jitter, Range::closed(0.0, 0.3));
    v("dropout_probability", dropout_probability, Range::closed(0.0, 1.0));
    v("joint_loss_probability", joint_loss_probability, Range::closed(0.0, 1.0));
    v("nan_probability", nan_probability, Range::closed(0.0, 1.0));
    v("outlier_probability", outlier_probability, Range::closed(0.0, 1.0));
    v("skeleton_jump_probability", skeleton_jump_probability, Range::closed(0.0, 1.0));
    v("flip_probability", flip_probability, Range::closed(0.0, 1.0));
    v("outlier_min", outlier_min, Range::non_negative(), "m");
    v("outlier_max", outlier_max, Range::non_negative(), "m");
    v("calibration_error_translation", calibration_error_translation, Range::closed(0.0, 0.5), "m");
    v("calibration_error_rotation", calibration_error_rotation, Range::closed(0.0, 0.5), "rad");
    v("seed", seed, Range::non_negative());
  }
};

/// The two cameras of the simulated cell (thesis fig. 6.7: different heights and orientations):
/// the primary K_A (defaults above) and a noisier secondary K_B (noise ×1.5, lower, on the
/// robot's right), each with its own seed.
SkeletonCameraParams primary_camera_params();
SkeletonCameraParams secondary_camera_params();

/// What the simulator did to one published frame (for tests; a real camera does not say).
struct FrameDefects {
  bool frozen = false;                                 ///< a repeated frame of an occlusion
  bool skeleton_jump = false;                          ///< every joint displaced
  std::array<bool, model::kSkeletonJoints> outlier{};  ///< this joint's position jumped
  std::array<bool, model::kSkeletonJoints> flipped{};  ///< this link's orientation flipped
};

/// A published frame with its delivery time.
struct DeliveredFrame {
  double delivery_time = 0.0;  ///< s, when the frame reaches its consumer
  double capture_time = 0.0;   ///< s, true capture time (frame.stamp has stamp noise)
  model::SkeletonFrame frame;  ///< in the camera's optical frame
  FrameDefects defects;
};

/// Counts of what happened, since construction.
struct CameraCounters {
  long captured = 0;     ///< capture instants
  long published = 0;    ///< frames put on the wire
  long dropped = 0;      ///< dropouts
  long no_body = 0;      ///< no joint visible (out of view or occluded)
  long frozen = 0;       ///< frozen repeats during occlusions
  long joints_lost = 0;  ///< joints reported invalid (loss, view, occlusion)
  long nan_joints = 0;   ///< NaN positions flagged valid
  long outliers = 0;     ///< joints displaced by an outlier jump
  long skeleton_jumps = 0;
  long flips = 0;
};

/// A simulated skeleton tracker (see the file comment). Not real-time code (the simulator's).
class SkeletonCamera {
 public:
  /// Validates `p` (ConfigError naming the field), draws the calibration error, the phase and
  /// the bone jitter from p.seed.
  explicit SkeletonCamera(const SkeletonCameraParams& p);

  /// Pose of the camera in the robot frame that a calibration would give (what the fusion is
  /// told), X_RC.
  const Pose& nominal_pose() const noexcept { return X_RC_nominal_; }
  /// Pose the camera really has (what it sees from).
  const Pose& true_pose() const noexcept { return X_RC_true_; }

  /// Time of the next capture (s).
  double next_capture_time() const noexcept { return next_capture_; }

  /// Captures the true skeleton `truth_R` (robot frame; every joint valid) at next_capture_time()
  /// (truth_R.stamp is ignored) and queues the frame for delivery, or drops it.
  void capture(const model::SkeletonFrame& truth_R);

  /// Captures every instant up to `t` (s) from the person (scripted or live).
  void capture_until(const HumanSource& human, double t);

  /// Moves the frames delivered by time `now` (s), in delivery order, to `out` (appended);
  /// returns how many.
  std::size_t deliver(double now, std::vector<DeliveredFrame>& out);

  /// All frames of [0, t_end] from a scripted person, in delivery order (a fresh camera).
  static std::vector<DeliveredFrame> record(const SkeletonCameraParams& p, const HumanSource& human,
                                            double t_end);

  const CameraCounters& counters() const noexcept { return counters_; }
  const SkeletonCameraParams& params() const noexcept { return p_; }

  /// The relative length change of bone b (model::kBones order) at time t applied by the tracker.
  double bone_stretch(std::size_t b, double t) const noexcept;

 private:
  struct Jitter {
    double a1 = 0, f1 = 0, p1 = 0, a2 = 0, f2 = 0, p2 = 0;
  };
  const OcclusionEpisode* occlusion_at(double t) const noexcept;

  SkeletonCameraParams p_;
  Pose X_RC_nominal_, X_RC_true_, X_CR_true_;
  std::mt19937_64 rng_;
  double next_capture_ = 0.0;
  std::array<Jitter, model::kBones.size()> jitter_{};
  std::vector<DeliveredFrame> queue_;  ///< pending, any order
  bool have_last_ = false;
  DeliveredFrame last_;      ///< last published frame (for frozen repeats)
  double last_seen_ = -1.0;  ///< capture time of the last non-frozen frame
  CameraCounters counters_;
};

}  // namespace tandem::sim
