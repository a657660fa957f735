#pragma once
/// Numeric constants used across the modules (one definition instead of one per file).

#include <limits>

namespace tandem {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace tandem
