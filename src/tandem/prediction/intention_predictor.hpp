#pragma once
/// Is the operator's hand going for the robot? Thesis Alg. 2 run on a 30 Hz hand tracker:
///  1. collect the first `observed_points` samples of each sub-movement (segmentation.hpp),
///  2. append `predicted_points` S-ANN predictions (sann.hpp; its output layer adapted online
///     from the windows inside each movement: after the movement by default, at most
///     `adaptation.steps_per_frame` steps in a frame that ends at rest and decides nothing, so
///     no frame pays for both; during the movement with between_movements false),
///  3. fit the minimum-jerk t_f with x_f = the robot end-effector at t_f (minimum_jerk.hpp),
///  4. RMS norm error < approach_threshold: approaching the robot; > ignore_threshold: ignore
///     (retracting, or going far from the robot); otherwise another object (sec. 5.5.4).
///  5. optional, not in the thesis (`receding_rule`, docs/prediction.md): an "other object"
///     decision becomes "ignore" when the hand leaves the tool: the movement starts within
///     `receding_start_radius` of the end-effector and its distance to the end-effector grows by
///     more than `receding_margin` from the first fitted sample to the last fitted point (the
///     last S-ANN prediction, or the last tracked point without the network), each compared
///     with the end-effector at that point's time. Movements that start elsewhere are left to
///     the thesis rule: objects may lie farther from the moving tool than the start.
///  6. optional, not in the thesis (`home_rule`, docs/prediction.md): an "other object" decision
///     becomes "ignore" when the movement is going home: the hand's home, the place it rests
///     most, is learnt from the stream (rest_places.hpp), and the minimum-jerk fit of the same
///     points with x_f = home has an RMS below `home_threshold`, and home is more than
///     `home_clearance` from the end-effector at that fit's t_f. Movements that start at home
///     are left alone.
/// A movement that stops before `observed_points` samples is decided at its stop with what was
/// seen, if at least `min_points`.
///
/// Tracker frames: NaN/Inf stamps or positions are skipped (invalid_frames), stamps not after
/// the previous one are skipped (out_of_order_frames), frames flagged invalid are dropouts.
/// Gaps of up to `max_fill_gap` missing samples are filled by linear interpolation when the
/// next frame arrives; a longer gap abandons the current movement (gap_resets) — no decision
/// is ever made on stale data.

#include <cstdint>
#include <optional>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"
#include "tandem/prediction/minimum_jerk.hpp"
#include "tandem/prediction/rest_places.hpp"
#include "tandem/prediction/robot_trajectory.hpp"
#include "tandem/prediction/sann.hpp"
#include "tandem/prediction/segmentation.hpp"

namespace tandem::prediction {

/// Outcome of Alg. 2 for one movement.
enum class Intention : std::uint8_t {
  none = 0,           ///< no decision (yet)
  approaching_robot,  ///< RMS < approach_threshold: the robot goes on
  other_object,       ///< in between: the robot pauses (or re-plans)
  ignore,             ///< RMS > ignore_threshold: retracting or far, the robot goes on
};
const char* to_string(Intention i) noexcept;

struct IntentionParams {
  double sample_period = 1.0 / 30.0;  ///< s, tracker period
  int observed_points = 20;           ///< tracked points per decision (thesis: 20)
  /// S-ANN points appended (thesis: 10); ≤ the network's future_points; 0: no network.
  int predicted_points = 10;
  int min_points = 8;                ///< fewest points for a decision at a movement's stop
  double approach_threshold = 0.10;  ///< m, RMS below: approaching the robot (thesis)
  double ignore_threshold = 0.40;    ///< m, RMS above: ignore (thesis)
  int max_fill_gap = 3;              ///< missing samples interpolated; more: movement dropped
  /// Not in the thesis: "other object" → "ignore" when the hand leaves the tool (file comment,
  /// step 5).
  bool receding_rule = true;
  double receding_margin = 0.10;        ///< m, growth of the hand–end-effector distance
  double receding_start_radius = 0.20;  ///< m, the movement must start this close to the tool
  /// Not in the thesis: "other object" → "ignore" when the movement goes to the hand's learnt
  /// home (file comment, step 6).
  bool home_rule = true;
  double home_threshold = 0.10;  ///< m, RMS of the fit with x_f = home below: going home
  /// m, and home at least this far from the tool at the fit's t_f (a home by the tool is no
  /// way out of the robot's path)
  double home_clearance = 0.20;
  /// Not in the thesis: the receding and home rules also turn "approaching the robot" into
  /// "ignore" (for a cell that pauses on an approach, docs/prediction-closed-loop.md).
  bool rules_on_approach = false;
  RestPlaceParams rest_places;
  SegmentationParams segmentation;
  MinJerkFitParams fit;
  RlsPaaParams adaptation;

  template <class V>
  void visit(V& v) {
    v("sample_period", sample_period, Range::positive(), "s");
    v("observed_points", observed_points, Range::closed(2, 200));
    v("predicted_points", predicted_points, Range::closed(0, 100));
    v("min_points", min_points, Range::closed(2, 200));
    v("approach_threshold", approach_threshold, Range::positive(), "m");
    v("ignore_threshold", ignore_threshold, Range::positive(), "m");
    v("max_fill_gap", max_fill_gap, Range::closed(0, 30), "samples");
    v("receding_rule", receding_rule);
    v("receding_margin", receding_margin, Range::non_negative(), "m");
    v("receding_start_radius", receding_start_radius, Range::non_negative(), "m");
    v("home_rule", home_rule);
    v("home_threshold", home_threshold, Range::positive(), "m");
    v("home_clearance", home_clearance, Range::non_negative(), "m");
    v("rules_on_approach", rules_on_approach);
    v.section("rest_places", rest_places);
    v.section("segmentation", segmentation);
    v.section("fit", fit);
    v.section("adaptation", adaptation);
  }
};

/// One tracker measurement of the hand (world frame W).
struct TrackerFrame {
  double stamp = 0.0;           ///< s, the robot trajectory's clock
  Vec3 position{Vec3::Zero()};  ///< m
  bool valid = true;            ///< false: the tracker lost the hand in this frame (dropout)
};

/// State after one frame.
struct PredictionOutput {
  bool moving = false;                    ///< a sub-movement is in progress
  bool started = false;                   ///< a sub-movement was detected in this frame
  bool decided = false;                   ///< the current movement was decided in this frame
  bool stopped = false;                   ///< the current movement ended in this frame
  Intention intention = Intention::none;  ///< decision of the current / last movement
  long movement = 0;                      ///< sub-movements detected so far
  double onset_time = 0.0;  ///< s, stamp of the movement's first (delay-compensated) sample
  /// s, stamp of the sample whose filtered speed first exceeded start_speed (the thesis's
  /// detected start; = onset_time unless the onset was backtracked). The thesis's "0.66 s" is
  /// counted from here: decision_time − detected_onset_time = (observed − 1) sample periods.
  double detected_onset_time = 0.0;
  double decision_time = 0.0;  ///< s, stamp of the sample the decision was made at
  double rms = 0.0;            ///< m, RMS norm error of the decision's fit
  /// m, growth of the hand–end-effector distance from the first fitted sample to the last
  /// fitted point (positive: moving away from the robot; receding_rule)
  double receding = 0.0;
  double start_distance = 0.0;  ///< m, hand to end-effector at the first fitted sample
  bool receded = false;         ///< the receding rule turned "other object" into "ignore"
  bool homed = false;           ///< the home rule turned "other object" into "ignore"
  double home_rms = 0.0;        ///< m, RMS of the fit with x_f = home (0: not tried)
  double final_time = 0.0;      ///< s, fitted t_f
  int observed = 0;             ///< tracked points used by the decision
  int predicted = 0;            ///< S-ANN points used by the decision
};

/// Alg. 2 per frame. update() is real-time safe: no allocation, bounded time.
class IntentionPredictor {
 public:
  /// `robot` must outlive the predictor. `model` may be null when predicted_points = 0.
  /// Throws ConfigError for invalid parameters or a model that does not fit them (sample period,
  /// past/future points).
  IntentionPredictor(const IntentionParams& p, const RobotTrajectory& robot,
                     const SannModel* model);

  /// Processes one tracker frame (see the file comment). Returns ok, or invalid_input for a
  /// skipped frame (the output then only repeats the previous state with decided = false).
  Status update(const TrackerFrame& frame, PredictionOutput& out) noexcept;

  /// Forgets the stream (segmentation, history); keeps the adapted network.
  void reset() noexcept;
  /// Also forgets what was learnt about the person: the network's adaptation and the rest places.
  void reset_adaptation() noexcept;
  /// The learnt home, if known (home_rule).
  bool home(Vec3& out) const noexcept { return rest_places_.home(out); }

  long invalid_frames() const noexcept { return invalid_frames_; }
  long out_of_order_frames() const noexcept { return out_of_order_frames_; }
  long dropped_frames() const noexcept { return dropped_frames_; }
  long filled_samples() const noexcept { return filled_samples_; }
  long gap_resets() const noexcept { return gap_resets_; }
  /// Adaptation steps of the S-ANN so far.
  long adaptations() const noexcept { return sann_ ? sann_->adaptations() : 0; }
  /// Steps waiting for their movement to end or for their turn (adaptation.between_movements).
  long pending_adaptations() const noexcept { return pending_count_; }
  /// Deferred steps dropped because more than adaptation.pending_windows were waiting.
  long dropped_adaptations() const noexcept { return dropped_adaptations_; }

  /// The points of the last decision's fit (observed then predicted), their stamps, and the fit.
  int last_fit_size() const noexcept { return fit_n_; }
  const std::vector<double>& last_fit_times() const noexcept { return fit_t_; }
  const std::vector<Vec3>& last_fit_points() const noexcept { return fit_x_; }
  const MinJerkFit& last_fit() const noexcept { return last_fit_; }
  Vec3 last_fit_start() const noexcept { return fit_xi_; }
  double last_fit_start_time() const noexcept { return fit_ti_; }
  const IntentionParams& params() const noexcept { return p_; }

 private:
  void process_sample(double t, const Vec3& x, PredictionOutput& out) noexcept;
  void decide(PredictionOutput& out) noexcept;
  void adapt_window(long j) noexcept;  // the prediction made at sample j, now complete
  void finish_rest() noexcept;         // a movement has started: the rest before it is over
  void apply_pending(int steps) noexcept;
  void apply_pending_at_rest() noexcept;  // once per frame, at the end of update()
  std::size_t slot(long index) const noexcept {
    return static_cast<std::size_t>(index % static_cast<long>(hist_x_.size()));
  }

  IntentionParams p_;
  const RobotTrajectory& robot_;
  SubmovementSegmenter seg_;
  std::optional<SemiAdaptiveNet> sann_;

  // Sample history on the 30 Hz grid, by sample index (ring).
  std::vector<Vec3> hist_x_;
  std::vector<double> hist_t_;
  std::vector<VecX> hist_phi_;  // S-ANN features of each sample (valid from start_ + N − 1)
  long next_index_ = 0;         // index the next sample gets
  long start_ = 0;              // first index since the last reset
  bool have_last_ = false;
  double last_stamp_ = 0.0;
  Vec3 last_x_{Vec3::Zero()};

  // Deferred adaptation windows (between_movements): a ring of windows of N + M positions;
  // the oldest `pending_ready_` of them belong to movements that have ended.
  std::vector<Vec3> pending_x_;
  VecX pending_phi_;
  long pending_head_ = 0, pending_count_ = 0, pending_ready_ = 0, dropped_adaptations_ = 0;

  // Rest places (home_rule): the current rest's running sum from sample rest_first_ on.
  RestPlaces rest_places_;
  FixedPoint home_target_;
  Vec3 rest_sum_{Vec3::Zero()};
  long rest_first_ = 0, rest_n_ = 0;
  double rest_t0_ = 0.0;

  // Current movement.
  bool decided_ = false;
  long first_ = -1;
  PredictionOutput state_;

  // Scratch for the fit and the network.
  std::vector<double> fit_t_;
  std::vector<Vec3> fit_x_;
  std::vector<Vec3> future_;
  std::vector<Vec3> past_;
  int fit_n_ = 0;
  Vec3 fit_xi_{Vec3::Zero()};
  double fit_ti_ = 0.0;
  MinJerkFit last_fit_;

  long invalid_frames_ = 0, out_of_order_frames_ = 0, dropped_frames_ = 0, filled_samples_ = 0,
       gap_resets_ = 0;
};

}  // namespace tandem::prediction
