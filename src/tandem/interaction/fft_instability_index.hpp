#pragma once
/// Baseline of thesis sec. 3.5.3: the frequency-domain instability index of thesis ref. [26]
/// (Dimeas & Aspragathos), as the thesis implements it: the FFT of the interaction force over a
/// moving window, the content above a crossover frequency as the instability index, a
/// recursive maximum so the index does not drop between windows, and the index added to the
/// initial inertia (thesis fig. 3.13: "the sum of the instability index and the initial
/// inertia").
///
/// Our choices where the thesis is silent (docs/energy-tank-and-index.md, "Baselines"):
///  - window of `window_samples` (power of two, default 256 = 0.256 s at 1 kHz), mean removed,
///    Hann taper; index = RMS amplitude (N) of the spectrum at and above crossover_hz (5 Hz);
///  - recursive max I_k = max(I_raw, decay · I_(k−1)), decay per sample (default 0.999: the
///    index halves in 0.7 s once the oscillation is gone);
///  - inertia m = m(0) + inertia_gain · max(0, I − dead_band) (kg per N), damping at the
///    initial damping-to-inertia ratio (as in the thesis's own method, eq. 3.39);
///  - the FFT is recomputed every sample over the whole window (what thesis table 3.6 times).
///
/// Up to six channels. Buffers and twiddles are made at construction; update() is real-time safe.

#include <complex>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::interaction {

struct FftIndexParams {
  double sample_period = 0.001;  ///< s, period of update()
  int window_samples = 256;      ///< FFT length, a power of two in [16, 4096]
  double crossover_hz = 5.0;     ///< Hz: content at and above it counts as instability
  double decay = 0.999;          ///< per sample, of the recursive maximum
  double dead_band = 0.5;        ///< N: index below this (sensor noise, tremor) adds nothing
  double inertia_gain = 1.0;     ///< kg/N (kg·m²/(N·m) on rotations): inertia added per N of index
  int channels = 1;              ///< DOFs observed (the first `channels` components)

  template <class V>
  void visit(V& v) {
    v("sample_period", sample_period, Range::closed(1e-5, 0.1), "s");
    v("window_samples", window_samples, Range::closed(16, 4096), "samples");
    v("crossover_hz", crossover_hz, Range::positive(), "Hz");
    v("decay", decay, Range::closed(0.0, 1.0));
    v("dead_band", dead_band, Range::non_negative(), "N");
    v("inertia_gain", inertia_gain, Range::non_negative(), "kg/N");
    v("channels", channels, Range::closed(1, 6));
  }
};

class FftInstabilityIndex {
 public:
  /// Validates (window a power of two, crossover below Nyquist); throws ConfigError.
  explicit FftInstabilityIndex(const FftIndexParams& p);
  void reset() noexcept;
  /// One sample of the interaction force per channel ([N; N·m]). Writes the instability index
  /// (recursive max, N) and the inertia to add (kg) per channel. invalid_input for NaN/Inf:
  /// the sample is skipped, outputs keep their last values.
  Status update(const Vec6& force, Vec6& index, Vec6& added_inertia) noexcept;
  /// Frequency of FFT bin k (Hz).
  double bin_frequency(int k) const noexcept;
  const FftIndexParams& params() const noexcept { return p_; }

 private:
  double channel_index(int c) noexcept;
  void fft() noexcept;  // in place on work_

  FftIndexParams p_;
  int n_;
  int first_bin_;                         // first bin at or above the crossover
  std::vector<double> buffer_;            // channels × n_, ring per channel
  std::vector<double> taper_;             // Hann
  std::vector<std::complex<double>> twiddle_, work_;
  std::vector<int> bit_reverse_;
  double taper_sum_ = 0.0;
  int head_ = 0, filled_ = 0;
  Vec6 index_{Vec6::Zero()};
  Vec6 added_{Vec6::Zero()};
};

}  // namespace tandem::interaction
