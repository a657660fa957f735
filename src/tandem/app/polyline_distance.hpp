#pragma once
/// Distance of points from a polyline, for path-following metrics.

#include <algorithm>
#include <vector>

#include "tandem/core/types.hpp"

namespace tandem::app {

/// Distance from p to the polyline `path`, searching near the last match (the played-back
/// point moves along the taught path), widening to the whole path when the window misses.
class PolylineDistance {
 public:
  explicit PolylineDistance(std::vector<Vec3> path) : path_(std::move(path)) {}
  double operator()(const Vec3& p) {
    const std::size_t n = path_.size();
    if (n < 2) return n ? (p - path_[0]).norm() : 0.0;
    const std::size_t lo = hint_ > 2000 ? hint_ - 2000 : 0, hi = std::min(n - 1, hint_ + 2000);
    double best = 1e18;
    std::size_t best_i = hint_;
    for (std::size_t i = lo; i < hi; ++i) {
      const Vec3 a = path_[i], ab = path_[i + 1] - a;
      const double L2 = ab.squaredNorm();
      const double u = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
      const double d = (a + u * ab - p).norm();
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    hint_ = best_i;
    return best;
  }

 private:
  std::vector<Vec3> path_;
  std::size_t hint_ = 0;
};

}  // namespace tandem::app
