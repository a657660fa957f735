#include "tandem/prediction/rest_places.hpp"

#include <cmath>

namespace tandem::prediction {

RestPlaces::RestPlaces(const RestPlaceParams& p) : p_(p) { validate_params(p_, "RestPlaceParams"); }

void RestPlaces::add_rest(const Vec3& mean, double duration) noexcept {
  if (!mean.allFinite() || !std::isfinite(duration) || duration < p_.min_rest) return;
  int nearest = -1;
  double best = p_.radius;
  for (int i = 0; i < n_; ++i) {
    const double d = (centre_[static_cast<std::size_t>(i)] - mean).norm();
    if (d <= best) {
      best = d;
      nearest = i;
    }
  }
  if (nearest < 0) {
    if (n_ < kPlaces) {
      nearest = n_++;
    } else {  // full: the least visited place goes, never the home
      const int keep = most_visited();
      for (int i = 0; i < n_; ++i)
        if (i != keep && (nearest < 0 || visits_[static_cast<std::size_t>(i)] <
                                             visits_[static_cast<std::size_t>(nearest)]))
          nearest = i;
    }
    const auto k = static_cast<std::size_t>(nearest);
    centre_[k] = mean;
    visits_[k] = 1;
    return;
  }
  const auto k = static_cast<std::size_t>(nearest);
  ++visits_[k];
  centre_[k] += (mean - centre_[k]) / visits_[k];
}

int RestPlaces::most_visited() const noexcept {
  int best = -1;
  for (int i = 0; i < n_; ++i)
    if (best < 0 || visits_[static_cast<std::size_t>(i)] > visits_[static_cast<std::size_t>(best)])
      best = i;
  return best;
}

bool RestPlaces::home(Vec3& out) const noexcept {
  const int best = most_visited();
  if (best < 0 || visits_[static_cast<std::size_t>(best)] < p_.min_visits) return false;
  out = centre_[static_cast<std::size_t>(best)];
  return true;
}

}  // namespace tandem::prediction
