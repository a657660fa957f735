#include "tandem/app/pick_place_source.hpp"

#include <algorithm>

#include "tandem/app/safety_stage.hpp"

namespace tandem::app {

void PathRateGovernor::update(runtime::Cycle&) noexcept {
  const double e = (source_.point().position - safety_.commanded_pose().position).norm();
  const double governor = std::clamp((stop_ - e) / (stop_ - start_), 0.0, 1.0);
  const double r = governor * safety_.speed_scale();
  source_.advance(limit_ ? std::min(r, *limit_) : r);
}

}  // namespace tandem::app
