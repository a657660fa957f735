#pragma once
/// Two-way analysis of variance without replication, as thesis tables 3.2 and 3.4 use it: one
/// observation per (operator, mode) cell, factors "mode" and "operator", the interaction as the
/// error term. p-values from the F distribution (Boost.Math).

#include <vector>

namespace tandem::app {

struct TwoWayAnova {
  double ss_rows = 0, ss_cols = 0, ss_error = 0;  ///< sums of squares
  int df_rows = 0, df_cols = 0, df_error = 0;
  double f_rows = 0, f_cols = 0;  ///< F statistics
  double p_rows = 1, p_cols = 1;  ///< P(F > f) under "no effect"
};

/// `y[r][c]`: row r (operator), column c (mode). Needs ≥ 2 rows, ≥ 2 columns, equal row lengths
/// and finite values (throws std::invalid_argument otherwise). With zero error variance the
/// F statistics are infinite and the p-values 0 (or 1 for a factor without variance).
TwoWayAnova two_way_anova(const std::vector<std::vector<double>>& y);

}  // namespace tandem::app
