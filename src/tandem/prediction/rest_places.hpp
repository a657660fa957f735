#pragma once
/// Where the operator's hand rests between movements, learnt from the tracker stream alone (no
/// prior knowledge of the cell; not in the thesis). Rests of at least `min_rest` are grouped by
/// position: a rest within `radius` of a known place is another visit of it (its centre is the
/// mean of the visits), otherwise it is a new place. The place with the most visits, once it has
/// `min_visits`, is the hand's home: the rest position it comes back to (ties: the earlier slot;
/// the stream usually starts with the hand at home, which takes the first). Fixed size, no
/// allocation.

#include <array>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"

namespace tandem::prediction {

struct RestPlaceParams {
  double radius = 0.10;   ///< m, rests this close are one place
  double min_rest = 0.3;  ///< s, shorter pauses are not rests
  int min_visits = 3;     ///< a place is home only after this many rests

  template <class V>
  void visit(V& v) {
    v("radius", radius, Range::positive(), "m");
    v("min_rest", min_rest, Range::non_negative(), "s");
    v("min_visits", min_visits, Range::closed(1, 1000));
  }
};

class RestPlaces {
 public:
  static constexpr int kPlaces = 8;  ///< places kept; a new one replaces the least visited

  /// Throws ConfigError for invalid parameters.
  explicit RestPlaces(const RestPlaceParams& p = {});

  /// Forgets every place.
  void reset() noexcept { n_ = 0; }
  /// One finished rest: mean position (m) and duration (s). Ignored if shorter than min_rest
  /// or not finite. When all places are taken, a new one replaces the least visited (never
  /// the home).
  void add_rest(const Vec3& mean, double duration) noexcept;
  /// The home (most visited place with at least min_visits) into `out`; false if none yet.
  bool home(Vec3& out) const noexcept;
  /// Index of the most visited place (the earlier slot on ties), −1 if none.
  int most_visited() const noexcept;
  int places() const noexcept { return n_; }
  const RestPlaceParams& params() const noexcept { return p_; }

 private:
  RestPlaceParams p_;
  std::array<Vec3, kPlaces> centre_{};
  std::array<int, kPlaces> visits_{};
  int n_ = 0;
};

}  // namespace tandem::prediction
