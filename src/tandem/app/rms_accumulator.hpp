#pragma once
/// RMS and peak of a stream of values, for run metrics.

#include <algorithm>
#include <cmath>

namespace tandem::app {

/// RMS and largest magnitude of the values added.
struct Accumulator {
  double sum2 = 0, peak = 0;
  long n = 0;
  void add(double x) {
    sum2 += x * x;
    peak = std::max(peak, std::abs(x));
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0; }
};

}  // namespace tandem::app
