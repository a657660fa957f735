#include "tandem/runtime/rate_group.hpp"

#include <cmath>
#include <string>

#include "tandem/core/config.hpp"

namespace tandem::runtime {

RateSchedule rate_schedule(double base_period, const RateGroupParams& p) {
  const std::string file = std::string("RateGroupParams (") + p.name + ")";
  if (!(base_period > 0.0) || !std::isfinite(base_period))
    throw ConfigError(file, "base period", std::to_string(base_period), "> 0 s");
  RateSchedule s;
  if (p.divisor != 0) {
    if (p.divisor < 1) throw ConfigError(file, "divisor", std::to_string(p.divisor), ">= 1");
    s.divisor = p.divisor;
  } else {
    // Nearest whole multiple; a period shorter than the base loop's cannot be one.
    if (!std::isfinite(p.period) || p.period < base_period * (1.0 - 1e-9))
      throw ConfigError(
          file, "period", std::to_string(p.period),
          ">= the base period " + std::to_string(base_period) + " s (or set divisor)");
    const double ratio = std::round(p.period / base_period);
    if (ratio > 1e9)
      throw ConfigError(file, "period", std::to_string(p.period), "< 1e9 base periods");
    s.divisor = static_cast<int>(ratio);
  }
  if (p.phase < 0 || p.phase >= s.divisor)
    throw ConfigError(file, "phase", std::to_string(p.phase),
                      "0.." + std::to_string(s.divisor - 1) + " (the divisor minus 1)");
  s.phase = p.phase;
  s.period = s.divisor * base_period;
  return s;
}

}  // namespace tandem::runtime
