#pragma once
/// The person as the safety layer sees it (thesis sec. 6.4), as one stage: the simulated
/// cameras' frames into SkeletonFusion, the fused skeleton at this period's time into body
/// capsules (the model's radii plus the tracking margin, the larger one while a camera is
/// lost), lost or stale parts guarded by their grown last capsule (safety::LostPartGuard), and
/// the known flag. Its output crosses to the safety stage through a runtime::Latest mailbox, so
/// that it can run in its own rate group; here it runs each period of the 1 kHz pipeline.

#include <vector>

#include "tandem/app/safety_person_stage.hpp"
#include "tandem/app/safety_scenario.hpp"
#include "tandem/estimation/skeleton_fusion.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/safety/lost_part_guard.hpp"
#include "tandem/sim/skeleton_camera.hpp"

namespace tandem::app {

/// One tracking result: fixed-size, so the mailbox copies it without allocating.
struct TrackedPerson {
  double time = 0.0;            ///< s, the period it was made in
  model::HumanBody body;        ///< seen capsules with the margins, lost parts guarded
  model::HumanBody true_radii;  ///< the same with the true radii (SSM allows for the error itself)
  bool known = false;           ///< tracking usable, body built, guard within its growth limit
  int guarded_parts = 0;        ///< parts replaced by their grown capsule
  double max_growth = 0.0;      ///< m, the largest growth among them
  bool guard_tripped = false;   ///< unknown only because a guarded part grew past the limit
  estimation::FusedSkeleton fused;  ///< the fusion's estimate (ideal tracking: not set)
};

/// The person's models of a safety scenario: the true radii, and the radii plus the tracking
/// margin with two cameras and with one (perfect tracking: no margin).
struct SafetyHumanModels {
  model::HumanModel human, seen, seen_one_camera;
};
/// Loads the scenario's human model file (ConfigError when it is missing or bad).
SafetyHumanModels safety_human_models(const SafetyScenario& s);

class SafetyTrackingStage : public runtime::Stage {
 public:
  /// `seen` and `seen_one_camera`: the models with the two- and one-camera margins; `true_radii`
  /// the person's model (built only when `with_true_radii`, for SSM). Cameras and their
  /// calibration from the scenario, seeded by `seed`. Not owned: s, the models, person, out.
  SafetyTrackingStage(const SafetyScenario& s, int seed, const model::HumanModel& seen,
                      const model::HumanModel& seen_one_camera, const model::HumanModel& true_radii,
                      bool with_true_radii, const PersonStage& person,
                      runtime::Latest<TrackedPerson>& out);
  const char* name() const noexcept override { return "tracking"; }
  void update(runtime::Cycle& c) noexcept override;

  /// The simulated camera c (0 primary, 1 secondary) of a scenario and seed, occlusions applied.
  static sim::SkeletonCameraParams camera_params(const SafetyScenario& s, int seed, int c);

 private:
  const SafetyScenario& s_;
  const model::HumanModel &seen_, &seen_one_camera_, &true_radii_;
  bool with_true_radii_;
  const PersonStage& person_;
  runtime::Latest<TrackedPerson>& out_;
  estimation::SkeletonFusion fusion_;
  std::vector<sim::SkeletonCamera> cameras_;
  std::vector<sim::DeliveredFrame> frames_;
  safety::LostPartGuard guard_, true_radii_guard_;
  model::HumanBody raw_;
  TrackedPerson result_;
};

}  // namespace tandem::app
