#pragma once
/// A simulated operator's hand reaching around the table (thesis ch. 5; DESIGN.md §8): a
/// sequence of point-to-point movements from a rest position to the moving robot end-effector
/// (to grab the tool), to other objects on the table, and back, seen by a 30 Hz hand tracker.
///
/// Each movement is close to minimum jerk (Flash & Hogan 1985) with the variability seen in
/// reaching studies, drawn per person and per movement:
///  - duration T = t0 + k · distance (Fitts-like), clamped to 0.5–1.5 s; peak speeds up to
///    ~1 m/s for 0.6 m reaches (Flash & Hogan 1985; Morasso 1981);
///  - speed-profile asymmetry: the minimum-jerk phase is warped, w = τ + a τ(1 − τ), |a| ≤ 0.3,
///    moving the speed peak earlier or later (reaches often decelerate longer, Nagasaki 1989);
///  - curvature: a lateral arc of up to 10 % of the distance, in a person-specific direction
///    (hand paths are slightly curved, Atkeson & Hollerbach 1985);
///  - corrective sub-movements ("via-points"): with a person-specific probability the primary
///    sub-movement aims 3–8 cm off and a second, overlapping minimum-jerk sub-movement corrects
///    it (Flash & Henis 1991; Meyer et al. 1988);
///  - at the robot, the hand meets the tool with a person-specific grasp offset (≤ 4 cm) at the
///    end-effector's position at the arrival time (people anticipate a slowly moving target),
///    then follows it while grasping;
///  - physiological tremor 8–12 Hz, 0.3–1.5 mm (Elble & Koller 1990).
/// The tracker (a Kinect-class skeleton tracker, Wang et al. 2015 report ~1 cm hand jitter):
/// Gaussian noise 2–8 mm per axis, stamp jitter, dropouts in bursts, rare NaN frames and rare
/// out-of-order (repeated old) frames. Everything is drawn from the given seed.

#include <cstdint>
#include <functional>
#include <vector>

#include "tandem/core/types.hpp"

namespace tandem::sim {

/// What a movement goes for.
enum class ReachTarget : std::uint8_t {
  robot = 0,  ///< the tool on the robot end-effector
  object,     ///< another object on the table
  home,       ///< back to the rest position (retracting)
};
const char* to_string(ReachTarget t) noexcept;

/// The cell around the operator and the ranges people are drawn from.
struct ReachingSceneParams {
  Vec3 home{1.05, 0.20, 0.05};  ///< m, rest position of the hand
  /// Objects on the table (m); each person sees them moved by up to `object_jitter`.
  std::vector<Vec3> objects{{0.95, -0.35, 0.08},
                            {0.75, 0.60, 0.10},
                            {0.55, -0.55, 0.05},
                            {0.30, 0.50, 0.15},
                            {1.20, -0.10, 0.25}};
  double object_jitter = 0.05;              ///< m
  double robot_probability = 0.4;           ///< of movements leaving home, share going to the robot
  double chain_probability = 0.25;          ///< at an object, chance to go on to another object
  double initial_rest = 1.0;                ///< s at home before the first movement
  double dwell_min = 0.4, dwell_max = 1.5;  ///< s spent at a target
  double duration_min = 0.5, duration_max = 1.5;  ///< s, clamp of the movement duration
  /// Population tempo: every person's duration law and the clamp above are multiplied by it
  /// (> 1: a slower population than the default, e.g. to test a predictor trained on others).
  double tempo = 1.0;
  /// Population curvature: every person's arc height (0–10 % of the distance by default) is
  /// multiplied by it (2: paths that bow twice as much; a population unlike the default one).
  double curvature_scale = 1.0;
  double sample_period = 1.0 / 30.0;            ///< s, tracker period
  double noise_min = 0.002, noise_max = 0.008;  ///< m, per-axis tracker noise range (per person)
  double stamp_jitter = 0.002;                  ///< s, std of the stamp jitter
  double dropout_probability = 0.02;            ///< per frame, start of a dropout burst
  double dropout_mean_length = 2.0;             ///< frames, mean burst length (geometric)
  double nan_probability = 0.002;               ///< per frame, a NaN position
  double out_of_order_probability = 0.002;      ///< per frame, an old frame delivered again
};

/// One person's style (drawn by sample_person).
struct ReachingPerson {
  int id = 0;
  double duration_offset = 0.5;             ///< t0, s
  double duration_per_metre = 0.8;          ///< k, s/m
  double asymmetry = 0.0;                   ///< a of the phase warp, mean per person
  double curvature = 0.05;                  ///< arc height / distance
  Vec3 curvature_direction{Vec3::UnitZ()};  ///< preferred side of the arc (unit)
  double correction_probability = 0.2;      ///< chance of a corrective sub-movement
  Vec3 grasp_offset{Vec3::Zero()};          ///< m, hand point − tool point when grasping
  double tremor_amplitude = 0.0008;         ///< m
  double tremor_frequency = 10.0;           ///< Hz
  double tracker_noise = 0.004;             ///< m, per axis
  Vec3 home{1.05, 0.20, 0.05};              ///< m
  std::vector<Vec3> objects;                ///< m, this person's object positions
};

/// One labelled movement of a session.
struct ReachingMovement {
  int index = 0;
  ReachTarget target = ReachTarget::home;
  double t_start = 0.0, t_end = 0.0;          ///< s, true onset and end
  Vec3 from{Vec3::Zero()}, to{Vec3::Zero()};  ///< m, true start and end positions
  bool corrected = false;                     ///< has a corrective sub-movement
};

/// One tracker frame (as delivered, in delivery order).
struct ReachingFrame {
  double stamp = 0.0;           ///< s
  Vec3 measured{Vec3::Zero()};  ///< m (NaN in a NaN frame)
  bool valid = true;            ///< false in a dropout
  Vec3 truth{Vec3::Zero()};     ///< m, true hand position at the stamp
  int movement = -1;            ///< index of the movement in progress, −1 at rest
};

struct ReachingSession {
  ReachingPerson person;
  std::vector<ReachingMovement> movements;
  std::vector<ReachingFrame> frames;
};

/// Draws a person (ranges in the file comment) from `seed`; `id` is only a label.
ReachingPerson sample_person(const ReachingSceneParams& scene, int id, std::uint64_t seed);

/// Simulates `movements` movements of `person` and the tracker; `end_effector(t)` is the robot's
/// tool position at time t (m, same clock). Deterministic for a seed.
ReachingSession simulate_reaching(const ReachingPerson& person, const ReachingSceneParams& scene,
                                  const std::function<Vec3(double)>& end_effector, int movements,
                                  std::uint64_t seed);

}  // namespace tandem::sim
