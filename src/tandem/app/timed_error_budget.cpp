#include "tandem/app/timed_error_budget.hpp"

namespace tandem::app {

TimedErrorBudget timed_error_budget(const sim::ServoParams& sp, double speed) {
  TimedErrorBudget b;
  b.delay = (sp.delay_cycles + 0.5 + (sp.interpolate ? 1.0 : 0.0)) * sp.command_period;
  b.lag_tolerance = sp.command_period;
  b.limit = speed * (b.delay + sp.command_period) + 1e-4;
  return b;
}

}  // namespace tandem::app
