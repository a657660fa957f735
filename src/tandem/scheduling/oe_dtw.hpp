#pragma once
/// Open-end dynamic time warping (OE-DTW, Tormene et al. 2009, "Matching incomplete time
/// series with dynamic time warping", Artif. Intell. Med. 45), incremental: estimates how far a
/// person is into a task by matching the ongoing signal (e.g. the 3-D hand position) against
/// a reference execution of the whole task, one sample at a time (thesis sec. 7.3.2).
///
/// Cumulative cost with the symmetric step pattern (Sakoe-Chiba "symmetric2", 1-based i over
/// the query, j over the reference, d = Euclidean distance of the samples):
///
///   g(1, 1) = 2 d(1, 1)
///   g(i, j) = min( g(i-1, j) + d(i, j),  g(i-1, j-1) + 2 d(i, j),  g(i, j-1) + d(i, j) )
///
/// The end is open on the reference: the match after n query samples is
///   j* = argmin_j g(n, j) / (n + j)
/// (normalised by the path-length bound n + j of this step pattern so prefixes of different
/// length compare fairly, as the dtw package does for open-end alignments). Each update computes
/// one column g(n, .) from the previous one: O(reference length) time, no allocation.

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::scheduling {

struct OeDtwParams {
  /// The speed ratio (elapsed / matched reference time) used to scale the remaining time is
  /// clamped to [min_rate, max_rate] so that the first samples do not give absurd estimates.
  double min_rate = 0.25;
  double max_rate = 4.0;
  template <class V>
  void visit(V& v) {
    v("min_rate", min_rate, Range::positive());
    v("max_rate", max_rate, Range::positive());
  }
};

/// Result of one update.
struct OeDtwEstimate {
  int match = -1;                  ///< j* (0-based reference index), -1 before the first sample
  double cost = 0.0;               ///< normalised cost g(n, j*) / (n + j*), m
  double progress = 0.0;           ///< t_ref[j*] / t_ref[last], in [0, 1]
  double remaining_nominal = 0.0;  ///< t_ref[last] - t_ref[j*], s (at the reference's pace)
  double remaining = 0.0;          ///< remaining_nominal scaled by the observed pace, s
};

class OeDtw {
 public:
  /// `reference` samples (m) with strictly increasing time stamps `times` (s, relative to the
  /// task start). Throws ConfigError on empty or mismatched input or non-finite values.
  OeDtw(std::vector<Vec3> reference, std::vector<double> times, const OeDtwParams& p = {});

  /// Forgets the query (a new execution of the task starts).
  void reset() noexcept;
  /// Adds one query sample taken `elapsed` s after the task started; updates the estimate.
  /// Allocation-free. A non-finite sample is skipped (invalid_input, estimate unchanged).
  Status update(const Vec3& sample, double elapsed, OeDtwEstimate& out) noexcept;

  int reference_size() const noexcept { return static_cast<int>(ref_.size()); }
  int query_size() const noexcept { return n_; }
  double reference_duration() const noexcept { return times_.back(); }
  /// g(n, j) for j = 0..M-1 (the current column), for tests and plots.
  const std::vector<double>& column() const noexcept { return col_; }

 private:
  std::vector<Vec3> ref_;
  std::vector<double> times_;
  OeDtwParams p_;
  std::vector<double> col_, prev_;  // g(n, .) and g(n-1, .), sized at construction
  int n_ = 0;
  OeDtwEstimate last_;
};

}  // namespace tandem::scheduling
