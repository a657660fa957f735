#pragma once
/// Baseline of thesis sec. 3.5.3: the time-domain vibration observer of thesis ref. [18]
/// (Campeau-Lecours et al.), as the thesis describes and implements it: velocity minima and
/// maxima are detected over a narrow time window (a sample is an extremum if it is the largest /
/// smallest within ±narrow_window, which rejects noise), the swings between successive extrema
/// inside a wide window are summed into a vibration index, and the admittance inertia and
/// damping are scheduled linearly between 1× (index ≤ index_low) and max_scale× (index ≥
/// index_high) of their initial values.
///
/// Our choices where the thesis is silent (docs/energy-tank-and-index.md, "Baselines"):
///  - index = Σ |v_k+1 − v_k| over successive opposite extrema in the window, divided by the
///    window length (m/s²): a sinusoid of amplitude A and frequency f scores 4 A f;
///  - swings slower than max_half_period (default 0.1 s, i.e. below 5 Hz) are guidance, not
///    vibration, and swings below min_swing are noise; both are skipped;
///  - the index is recomputed over the whole window every sample, as the windowed method of
///    ref. [18] does (this is what its cost in thesis table 3.6 measures).
///
/// Up to six independent channels (one per admittance DOF). Buffers are sized at construction;
/// update() is real-time safe.

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::interaction {

struct VibrationIndexParams {
  double sample_period = 0.001;  ///< s, period of update()
  double window = 0.5;           ///< s, wide window the swings are summed over
  double narrow_window = 0.005;  ///< s, half-width of the extremum test (noise rejection)
  double max_half_period = 0.1;  ///< s, slower swings are motion, not vibration (≥ 5 Hz)
  double min_swing = 0.01;       ///< m/s (rad/s), smaller swings are noise
  double index_low = 0.4;        ///< v.i.min, m/s²: at or below, the initial parameters
  double index_high = 2.0;       ///< v.i.max, m/s²: at or above, max_scale × the initial ones
  double max_scale = 10.0;       ///< thesis sec. 3.5.3: 10 · m(0), 10 · d(0)
  int channels = 1;              ///< DOFs observed (the first `channels` components)

  template <class V>
  void visit(V& v) {
    v("sample_period", sample_period, Range::closed(1e-5, 0.1), "s");
    v("window", window, Range::closed(0.01, 10.0), "s");
    v("narrow_window", narrow_window, Range::closed(0.0, 1.0), "s");
    v("max_half_period", max_half_period, Range::positive(), "s");
    v("min_swing", min_swing, Range::non_negative(), "m/s");
    v("index_low", index_low, Range::non_negative(), "m/s²");
    v("index_high", index_high, Range::positive(), "m/s²");
    v("max_scale", max_scale, Range::closed(1.0, 1000.0));
    v("channels", channels, Range::closed(1, 6));
  }
};

class VibrationIndex {
 public:
  /// Validates (index_low < index_high, the narrow window shorter than half the wide one);
  /// throws ConfigError. Allocates the window buffers.
  explicit VibrationIndex(const VibrationIndexParams& p);
  void reset() noexcept;
  /// One sample of the velocity of each channel ([m/s; rad/s]). Writes the vibration index of
  /// each channel (m/s²; unused channels 0) and the parameter scale in [1, max_scale].
  /// invalid_input for NaN/Inf: the sample is skipped, index and scale keep their last values.
  Status update(const Vec6& velocity, Vec6& index, Vec6& scale) noexcept;
  /// Scale of eq. "linear scheduling" for an index value.
  double scale_for(double index) const noexcept;
  const VibrationIndexParams& params() const noexcept { return p_; }

 private:
  double channel_index(int c) const noexcept;

  VibrationIndexParams p_;
  int size_;    // samples in the wide window
  int narrow_;  // half-width of the extremum test, samples
  std::vector<double> buffer_;  // channels × size_, ring per channel
  int head_ = 0;                // next write position
  int filled_ = 0;
  Vec6 index_{Vec6::Zero()};
  Vec6 scale_{Vec6::Ones()};
};

}  // namespace tandem::interaction
