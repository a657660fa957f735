#pragma once
/// Prediction on the runtime (thesis ch. 5 in the ch. 6 cell, issue 18): at the tracker rate
/// (30 Hz, inside the 1 kHz pipeline after the safety stage) the fused hand the safety layer was
/// given goes through sub-movement segmentation, Alg. 2 and the S-ANN
/// (prediction::IntentionPredictor), with the robot's active plan as the robot trajectory
/// (PlanTrajectory); prediction::ReactionPolicy turns each decision into continue / slow /
/// pause / resume, and the stage ramps its reaction rate towards 1, slow_rate or 0. The path
/// rate of the motion source is min(governor, reaction rate) (PathRateGovernor's limit).

#include <vector>

#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/core/config.hpp"
#include "tandem/prediction/intention_predictor.hpp"
#include "tandem/prediction/reaction_policy.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::app {

struct PredictionStageParams {
  prediction::IntentionParams intention;
  prediction::ReactionParams reaction;
  double slow_rate = 0.5;     ///< path rate while slowed, (0, 1]
  double stop_time = 0.05;    ///< s for the reaction rate to go from 1 to 0 (a pause)
  double resume_time = 0.4;   ///< s from 0 back to 1
  double hand_timeout = 0.1;  ///< s: a fused hand older than this is a dropout for Alg. 2
  /// s: while paused, the plan the predictor is given holds the tip this long before it goes on
  /// along the path (a hand going for the held tool is going for the robot too).
  double paused_hold = 1.0;
  /// s after the first usable fused hand before frames go to Alg. 2: the fusion's first
  /// estimates jump from its prior to the person (a false "movement" otherwise).
  double start_after = 1.0;

  PredictionStageParams() {
    // The cell's use (docs/prediction-closed-loop.md): a hand coming to the tool or the tool's
    // path stops the robot; a hand going elsewhere lets it go on.
    reaction.on_approach = "pause";
    reaction.on_other_object = "continue";
  }
  template <class V>
  void visit(V& v) {
    v.section("intention", intention);
    v.section("reaction", reaction);
    v("slow_rate", slow_rate, Range::open_closed(0.0, 1.0));
    v("stop_time", stop_time, Range::closed(0.001, 5.0), "s");
    v("resume_time", resume_time, Range::closed(0.001, 5.0), "s");
    v("hand_timeout", hand_timeout, Range::positive(), "s");
    v("paused_hold", paused_hold, Range::non_negative(), "s");
    v("start_after", start_after, Range::non_negative(), "s");

  }
};

/// The tip's planned path as a function of time: the past from the nominal times recorded each
/// period, the future from now at full rate (after `hold` s while paused).
class PlanTrajectory final : public prediction::RobotTrajectory {
 public:
  /// `history`: periods kept (older times answer with the oldest).
  PlanTrajectory(const PickPlacePath& path, std::size_t history);
  void record(double t, double tau) noexcept;
  void set_hold(double hold) noexcept { hold_ = hold; }
  Vec3 position(double t) const noexcept override;

 private:
  const PickPlacePath& path_;
  std::vector<double> t_, tau_;
  std::size_t head_ = 0, count_ = 0;  // ring: the newest at head_ − 1
  double hold_ = 0.0;
};

/// One decision or pause, for the run's metrics.
struct PredictionEvent {
  double time = 0.0;        ///< s
  double onset_time = 0.0;  ///< s, the decided movement's onset
  prediction::Intention intention = prediction::Intention::none;
  prediction::RobotCommand command = prediction::RobotCommand::continue_path;
  bool pause_started = false;  ///< this decision began a pause
  double rms = 0.0;            ///< m
};

class PredictionStage : public runtime::Stage {
 public:
  /// Validates (ConfigError); `model` may be null when intention.predicted_points = 0. Not
  /// owned: source, safety, model. `hand`: the tracked joint (the reaching hand).
  PredictionStage(const PredictionStageParams& p, const PickPlaceSource& source,
                  const SafetyStage& safety, model::SkeletonJoint hand,
                  const prediction::SannModel* model);
  const char* name() const noexcept override { return "prediction"; }
  void update(runtime::Cycle& c) noexcept override;

  /// The reaction rate in [0, 1], for PathRateGovernor's limit.
  const double* rate() const noexcept { return &rate_; }
  bool paused() const noexcept { return policy_.paused(); }
  long pauses() const noexcept { return policy_.pauses(); }
  long frames() const noexcept { return frames_; }
  const prediction::PredictionOutput& output() const noexcept { return out_; }
  /// Decisions and pauses so far (at most the capacity reserved at construction).
  const std::vector<PredictionEvent>& events() const noexcept { return events_; }

 private:
  PredictionStageParams p_;
  const PickPlaceSource& source_;
  const SafetyStage& safety_;
  int hand_;
  PlanTrajectory plan_;
  prediction::IntentionPredictor predictor_;
  prediction::ReactionPolicy policy_;
  prediction::PredictionOutput out_;
  std::vector<PredictionEvent> events_;
  double next_frame_ = 0.0, target_ = 1.0, rate_ = 1.0, first_valid_ = -1.0;
  long frames_ = 0;
};

}  // namespace tandem::app
