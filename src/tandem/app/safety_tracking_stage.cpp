#include "tandem/app/safety_tracking_stage.hpp"

#include <algorithm>

namespace tandem::app {

namespace {

std::array<Pose, estimation::kMaxCameras> calibrated_poses(const SafetyScenario& s, int seed) {
  // What the fusion is told: the calibrated (nominal) poses, not the true ones.
  return {sim::SkeletonCamera(SafetyTrackingStage::camera_params(s, seed, 0)).nominal_pose(),
          sim::SkeletonCamera(SafetyTrackingStage::camera_params(s, seed, 1)).nominal_pose()};
}

}  // namespace

SafetyHumanModels safety_human_models(const SafetyScenario& s) {
  SafetyHumanModels m;
  m.human = model::load_human(model::find_human_file(s.human));
  m.seen = m.human;  // what the safety layer assumes: radii + tracking margin
  for (double& r : m.seen.radius) r += s.perfect_tracking ? 0.0 : s.tracking_margin;
  m.seen_one_camera = m.human;
  for (double& r : m.seen_one_camera.radius)
    r += s.perfect_tracking ? 0.0 : std::max(s.tracking_margin, s.single_camera_margin);
  return m;
}

sim::SkeletonCameraParams SafetyTrackingStage::camera_params(const SafetyScenario& s, int seed,
                                                             int c) {
  sim::SkeletonCameraParams p = c == 0 ? s.primary_camera : s.secondary_camera;
  p.id = c;
  p.seed = 2 * seed + c;
  for (const auto& o : s.occlusions) {
    if (o.camera != c && o.camera >= 0) continue;
    sim::OcclusionEpisode e{o.begin, o.end, o.joints.empty(), {}, 0.0};
    for (int j : o.joints) e.hidden[static_cast<std::size_t>(j)] = true;
    p.occlusions.push_back(e);
  }
  return p;
}

SafetyTrackingStage::SafetyTrackingStage(const SafetyScenario& s, int seed,
                                         const model::HumanModel& seen,
                                         const model::HumanModel& seen_one_camera,
                                         const model::HumanModel& true_radii, bool with_true_radii,
                                         const PersonStage& person,
                                         runtime::Latest<TrackedPerson>& out)
    : s_(s),
      seen_(seen),
      seen_one_camera_(seen_one_camera),
      true_radii_(true_radii),
      with_true_radii_(with_true_radii),
      person_(person),
      out_(out),
      fusion_(s.fusion, calibrated_poses(s, seed)),
      guard_(s.lost_part),
      true_radii_guard_(s.lost_part) {
  for (int c = 0; c < 2; ++c) cameras_.emplace_back(camera_params(s, seed, c));
  fusion_.set_reference_lengths(
      true_radii.bone_length);  // measured at the first visit (sec. 6.4.3)
  // The same lengths bound a lost part by its kinematic chain (LostPartParams::chain).
  guard_.set_bone_lengths(true_radii.bone_length);
  true_radii_guard_.set_bone_lengths(true_radii.bone_length);
  frames_.reserve(16);
}

void SafetyTrackingStage::update(runtime::Cycle& c) noexcept {
  const double t = c.time;
  TrackedPerson& r = result_;
  r.time = t;
  Status tracking = Status::ok;
  model::SkeletonFrame seen;
  model::SkeletonMotion motion;
  if (s_.perfect_tracking) {
    const sim::HumanState& truth = person_.state();
    seen = person_.frame();
    for (int j = 0; j < model::kSkeletonJoints; ++j) {
      motion.velocity[j] = truth.joints[j].velocity;
      motion.acceleration[j] = truth.joints[j].acceleration;
      motion.age[j] = 0.0;
    }
  } else {
    for (auto& cam : cameras_) {
      cam.capture_until(person_.source(), t);
      frames_.clear();
      cam.deliver(t, frames_);
      for (const auto& f : frames_) fusion_.update(f.frame);
    }
    tracking = fusion_.predict_to(t, r.fused);
    seen = r.fused.frame();
    for (int j = 0; j < model::kSkeletonJoints; ++j) {
      motion.velocity[j] = r.fused.joints[j].velocity;
      motion.acceleration[j] = r.fused.joints[j].acceleration;
      motion.age[j] = r.fused.joints[j].age;
    }
  }
  // The larger margin while fewer cameras than configured are alive (from the fusion's camera
  // timeout on, until the next usable frame of the blind one).
  const int cameras = s_.fusion.cameras;
  const int alive =
      s_.perfect_tracking
          ? cameras
          : static_cast<int>(std::count(r.fused.camera_alive.begin(),
                                        r.fused.camera_alive.begin() + cameras, true));
  const model::HumanModel& model = alive >= cameras ? seen_ : seen_one_camera_;
  // Lost or stale parts keep their last capsule, grown at the worst-case human speed (issue
  // 15); past the growth limit the person is unknown.
  const bool built = usable(model::build_human_body(model, seen, &motion, raw_));
  const Status guarded = guard_.update(raw_, t, r.body);
  r.known = usable(tracking) && built && usable(guarded);
  r.guarded_parts = guard_.guarded_parts();
  r.max_growth = guard_.max_growth();
  r.guard_tripped = guarded == Status::fault && usable(tracking) && built;
  if (with_true_radii_) {
    model::build_human_body(true_radii_, seen, &motion, raw_);
    true_radii_guard_.update(raw_, t, r.true_radii);
  }
  out_.write(r);
}

}  // namespace tandem::app
