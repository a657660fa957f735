#pragma once
/// Savitzky–Golay smoothing differentiator (Savitzky & Golay 1964; thesis sec. 5.4.1 and 5.5.4,
/// ref. [80]): the d-th derivative of the least-squares polynomial of degree `order` fitted to the
/// last `window` equally spaced samples, evaluated `lag` samples before the newest one.
///
/// The filter is a fixed FIR: y = sum_i c_i x_i, with c = d! e_dᵀ (AᵀA)⁻¹ Aᵀ / T^d, A the
/// Vandermonde matrix of the sample positions relative to the evaluation point (in samples)
/// and T the sample period. The coefficients are computed once at construction (QR solve);
/// applying them is allocation-free. With the centred evaluation point (lag = (window − 1)/2,
/// the default, as in the thesis) the output belongs to the sample (window − 1)/2 steps in the
/// past: that is the filter delay the segmentation compensates (sec. 5.5.4).

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"

namespace tandem::estimation {

/// Shape of a Savitzky–Golay filter. Defaults: a 9-sample quadratic velocity filter at 30 Hz.
struct SavitzkyGolayParams {
  int window = 9;      ///< samples in the fit, ≥ order + 1 (odd for a centred filter)
  int order = 2;       ///< polynomial degree, 0..10
  int derivative = 1;  ///< 0: smoothing, 1: velocity, 2: acceleration ...; ≤ order
  double sample_period = 1.0 / 30.0;  ///< s, spacing of the samples
  /// Samples between the newest sample and the evaluation point, 0..window−1; −1 means the
  /// centre, (window − 1)/2 (non-causal, least noise). 0 evaluates at the newest sample (no
  /// delay, more noise).
  int lag = -1;

  template <class V>
  void visit(V& v) {
    v("window", window, Range::closed(1, 101));
    v("order", order, Range::closed(0, 10));
    v("derivative", derivative, Range::closed(0, 10));
    v("sample_period", sample_period, Range::positive(), "s");
    v("lag", lag, Range::closed(-1, 100), "samples");
  }
};

/// Savitzky–Golay FIR coefficients and their application to a window of samples.
class SavitzkyGolay {
 public:
  /// Validates (window ≥ order + 1, derivative ≤ order, lag < window) and computes the
  /// coefficients; throws ConfigError otherwise.
  explicit SavitzkyGolay(const SavitzkyGolayParams& p);

  /// Coefficients, oldest sample first, including the 1/T^d scaling (unit: 1/s^d).
  const std::vector<double>& coefficients() const noexcept { return c_; }
  int window() const noexcept { return static_cast<int>(c_.size()); }
  /// Samples between the newest sample and the one the output belongs to (the filter delay).
  int delay() const noexcept { return lag_; }
  /// The filter delay in seconds, delay() · T.
  double delay_seconds() const noexcept { return lag_ * p_.sample_period; }
  const SavitzkyGolayParams& params() const noexcept { return p_; }

  /// Output for `window()` samples, oldest first (`x[0]` oldest). No allocation.
  double apply(const double* x) const noexcept;
  /// Output for `window()` 3-D samples, oldest first. No allocation.
  Vec3 apply(const Vec3* x) const noexcept;

 private:
  SavitzkyGolayParams p_;
  int lag_ = 0;
  std::vector<double> c_;
};

/// Streaming Savitzky–Golay filter of 3-D samples: a ring buffer of the last `window` samples.
/// push() is allocation-free; the output is valid once `window` samples have been pushed and
/// belongs to the sample delay() steps before the newest one.
class SavitzkyGolayStream3 {
 public:
  explicit SavitzkyGolayStream3(const SavitzkyGolayParams& p);

  /// Adds the newest sample. Returns true when value() is valid (window full).
  bool push(const Vec3& x) noexcept;
  /// Filter output for the current window (zero until the window is full).
  const Vec3& value() const noexcept { return value_; }
  bool ready() const noexcept { return count_ >= filter_.window(); }
  /// Forgets all samples.
  void reset() noexcept;
  const SavitzkyGolay& filter() const noexcept { return filter_; }

 private:
  SavitzkyGolay filter_;
  std::vector<Vec3> ring_;     // capacity window, oldest at head_ once full
  std::vector<Vec3> ordered_;  // scratch, oldest first
  int head_ = 0;
  int count_ = 0;
  Vec3 value_{Vec3::Zero()};
};

}  // namespace tandem::estimation
