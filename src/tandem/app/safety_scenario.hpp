#pragma once
/// Parameters of a `type: safety` scenario (thesis ch. 6): the robot runs a cyclic
/// pick-and-place path while a scripted person walks up, reaches across it and leaves, seen by
/// two simulated skeleton cameras; the safety layer (CBF QP, or a baseline) keeps the robot
/// away from the person. Every method runs on the same people (seeds cell.seed … + people − 1).

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/app/pick_place_path.hpp"
#include "tandem/core/config.hpp"
#include "tandem/estimation/skeleton_fusion.hpp"
#include "tandem/safety/cartesian_pd.hpp"
#include "tandem/safety/lost_part_guard.hpp"
#include "tandem/safety/potential_field.hpp"
#include "tandem/safety/safety_filter.hpp"
#include "tandem/safety/speed_separation.hpp"
#include "tandem/sim/human_motion.hpp"
#include "tandem/sim/skeleton_camera.hpp"

namespace tandem::app {

/// A camera loses sight of the person from `begin` to `end` (s): camera 0 (primary), 1, or -1
/// for both; of every joint, or only of `joints` (model::SkeletonJoint indices; YAML: names,
/// e.g. [wrist_right, hand_right]: a hand hidden behind the arm).
struct CameraOcclusion {
  int camera = 0;
  double begin = 0.0;
  double end = 0.0;
  std::vector<int> joints;  ///< empty: the whole person
};

struct SafetyScenario {
  std::string human = "default";  ///< person model (models/humans): capsule radii, bone lengths
  sim::HumanMotionParams person;  ///< the script; person.seed is replaced per run
  int people = 5;                 ///< seeded runs per method
  /// Methods compared: cbf (the QP of eq. 6.17), ssm (ISO/TS 15066 speed and separation
  /// monitoring), potential_field, none (no safety layer: the reference for deviation).
  std::vector<std::string> methods{"cbf", "ssm", "potential_field"};
  PickPlaceParams path;
  safety::CartesianPdParams pd;          ///< eq. 6.21 (table 6.1 gains)
  safety::SafetyFilterParams filter;     ///< QP, bounds, fallback (table 6.1)
  safety::SsmParams ssm;
  safety::PotentialFieldParams potential_field;  ///< period and joint bounds: the filter's
  estimation::SkeletonFusionParams fusion;
  sim::SkeletonCameraParams primary_camera = sim::primary_camera_params();
  sim::SkeletonCameraParams secondary_camera = sim::secondary_camera_params();
  std::vector<CameraOcclusion> occlusions;
  /// Progress governor: the path's nominal time advances at full rate while the tip is within
  /// governor_start of its reference, not at all beyond governor_stop (m), linearly between, so
  /// a robot held back by the safety layer does not let its reference run away.
  double governor_start = 0.03;
  double governor_stop = 0.10;
  /// m added to every body capsule's radius for the safety layer (not for the true distance):
  /// the tracked skeleton is off by a few centimetres (latency, noise, calibration), so the
  /// clearance a method keeps is the estimated one; the margin covers that error (as Z_d does
  /// in SSM's S_p).
  double tracking_margin = 0.03;
  /// m, the margin instead (if larger) while a camera is lost (fewer alive than fusion.cameras):
  /// the fused error grows (up to 12 cm in safety-occlusion while the primary camera is blind),
  /// so the barriers start farther out. It steps in after the fusion's camera timeout.
  double single_camera_margin = 0.03;
  /// true: the safety layer sees the true skeleton (no cameras), to separate tracking errors.
  bool perfect_tracking = false;
  /// Lost or stale body parts stay guarded by their last capsule grown at the worst-case human
  /// speed, up to a limit (then the person is unknown); every method gets the guarded body.
  safety::LostPartParams lost_part;
  /// m: robot-person distances searched by MuJoCo up to this (the independent clearance).
  double mujoco_margin = 0.5;

  template <class V>
  void visit(V& v) {
    v("human", human);
    v.section("person", person);
    v("people", people, Range::closed(1, 1000));
    v.section("path", path);
    v.section("pd", pd);
    v.section("filter", filter);
    v.section("ssm", ssm);
    v.section("potential_field", potential_field);
    v.section("fusion", fusion);
    v.section("primary_camera", primary_camera);
    v.section("secondary_camera", secondary_camera);
    v("governor_start", governor_start, Range::positive(), "m");
    v("governor_stop", governor_stop, Range::positive(), "m");
    v("tracking_margin", tracking_margin, Range::closed(0.0, 0.3), "m");
    v("single_camera_margin", single_camera_margin, Range::closed(0.0, 0.3), "m");
    v("perfect_tracking", perfect_tracking);
    v.section("lost_part", lost_part);
    v("mujoco_margin", mujoco_margin, Range::open_closed(0.0, 5.0), "m");
  }
};

/// Reads a `safety:` section (the lists `methods` and `occlusions` beside the fields).
void read_safety_scenario(const ConfigNode& node, SafetyScenario& s);
YAML::Node safety_to_yaml(const SafetyScenario& s);

}  // namespace tandem::app
