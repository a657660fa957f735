#pragma once
/// The scripted person of a safety scenario (sim::HumanMotion) as the first 1 kHz stage: where
/// the person truly is this period, for the simulated cameras, the ideal tracker and the
/// ground-truth metrics. Simulation only: no safety stage reads it (the reference method "none"
/// aside, which needs a body that is always known).

#include "tandem/model/human_body.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/sim/human_motion.hpp"

namespace tandem::app {

/// Where a simulated person truly is this period, whoever drives them (the scripted
/// SafetyPersonStage, the live LivePersonStage): what the cameras look at, and the truth.
class PersonStage : public runtime::Stage {
 public:
  virtual const sim::HumanSource& source() const noexcept = 0;
  virtual const sim::HumanState& state() const noexcept = 0;
  virtual const model::SkeletonFrame& frame() const noexcept = 0;
  virtual const model::HumanBody& body() const noexcept = 0;
};

class SafetyPersonStage final : public PersonStage {
 public:
  /// `model` (the person's true radii) must outlive the stage.
  SafetyPersonStage(const sim::HumanMotionParams& p, const model::HumanModel& model)
      : motion_(p), model_(model) {}
  const char* name() const noexcept override { return "person"; }
  void update(runtime::Cycle& c) noexcept override {
    motion_.evaluate(c.time, state_);
    frame_ = state_.frame();
    model::build_human_body(model_, frame_, nullptr, body_);
  }

  const sim::HumanMotion& motion() const noexcept { return motion_; }
  const sim::HumanSource& source() const noexcept override { return motion_; }
  /// This period's true joints (with velocity and acceleration), skeleton and capsules.
  const sim::HumanState& state() const noexcept override { return state_; }
  const model::SkeletonFrame& frame() const noexcept override { return frame_; }
  const model::HumanBody& body() const noexcept override { return body_; }

 private:
  sim::HumanMotion motion_;
  const model::HumanModel& model_;
  sim::HumanState state_;
  model::SkeletonFrame frame_;
  model::HumanBody body_;
};

}  // namespace tandem::app
