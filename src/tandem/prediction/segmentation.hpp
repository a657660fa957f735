#pragma once
/// Sub-movement detection (thesis sec. 5.4.1, 5.5.4): the hand speed from a Savitzky–Golay
/// differentiator, a start threshold (0.2 m/s) and a stop threshold (0.15 m/s; the thesis
/// prints m/s², a slip). The centred filter delays its output by D = (window − 1)/2 samples;
/// the first sample of a movement is therefore taken D samples before the detection (the
/// "t_s − 5" of sec. 5.5.4). Optional extension (off by default, see docs/prediction.md): from
/// there the onset is moved further back, at most `max_backtrack` samples, while the filtered
/// speed is still above `onset_speed` — the 0.2 m/s threshold is crossed ~0.1–0.2 s after the
/// true onset, so the decision after N points comes that much later.

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/estimation/savitzky_golay.hpp"

namespace tandem::prediction {

struct SegmentationParams {
  estimation::SavitzkyGolayParams velocity_filter{};  ///< default: 9 samples, quadratic, d/dt
  double start_speed = 0.2;   ///< m/s: a movement starts above this speed (thesis)
  double stop_speed = 0.15;   ///< m/s: and stops below this one (thesis)
  double onset_speed = 0.03;  ///< m/s: onset backtracking continues while above this
  /// Samples the onset may be moved back beyond the delay compensation. 0 (default) is the
  /// thesis's plain compensation: at equal decision time after the true onset it was as
  /// accurate or better than backtracking in docs/prediction.md's measurements.
  int max_backtrack = 0;

  template <class V>
  void visit(V& v) {
    v.section("velocity_filter", velocity_filter);
    v("start_speed", start_speed, Range::positive(), "m/s");
    v("stop_speed", stop_speed, Range::positive(), "m/s");
    v("onset_speed", onset_speed, Range::non_negative(), "m/s");
    v("max_backtrack", max_backtrack, Range::closed(0, 60), "samples");
  }
};

/// What one sample changed.
struct SegmentEvent {
  bool started = false;    ///< a movement was detected at this sample
  bool stopped = false;    ///< the current movement ended at this sample
  long first_sample = -1;  ///< index of the movement's first sample (delay-compensated onset)
  /// On start: index of the sample whose filtered speed first exceeded start_speed (the
  /// detected onset; equals first_sample unless the onset was backtracked).
  long detected_sample = -1;
  long last_sample = -1;  ///< on stop: index of the sample the stop belongs to (delayed)
  double speed = 0.0;     ///< filtered speed (m/s) of sample index − delay; NaN before ready
};

/// Streaming segmenter over equally spaced samples with consecutive indices. push() is
/// allocation-free.
class SubmovementSegmenter {
 public:
  /// Validates (stop_speed ≤ start_speed, the filter computes a first derivative); throws
  /// ConfigError.
  explicit SubmovementSegmenter(const SegmentationParams& p);

  /// Adds the sample with index `index` (must be the previous index + 1 after the first).
  SegmentEvent push(long index, const Vec3& x) noexcept;
  /// Forgets everything (after a tracking gap).
  void reset() noexcept;

  bool moving() const noexcept { return moving_; }
  /// First sample of the current (or last) movement.
  long first_sample() const noexcept { return first_; }
  /// Filter delay D in samples.
  int delay() const noexcept { return sg_.filter().delay(); }
  const SegmentationParams& params() const noexcept { return p_; }

 private:
  double speed_at(long index) const noexcept;  // NaN if not in the history
  SegmentationParams p_;
  estimation::SavitzkyGolayStream3 sg_;
  std::vector<double> speeds_;  // ring of filtered speeds, by sample index
  long newest_speed_ = -1;      // index of the newest stored speed
  long oldest_speed_ = 0;       // index of the oldest valid stored speed
  bool moving_ = false;
  long first_ = -1;
};

}  // namespace tandem::prediction
