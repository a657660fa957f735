#include "tandem/app/anova.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/fisher_f.hpp>

namespace tandem::app {

namespace {
double upper_tail(double f, int d1, int d2) {
  if (std::isinf(f)) return 0.0;
  if (!(f > 0.0)) return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(d1, d2), f));
}
}  // namespace

TwoWayAnova two_way_anova(const std::vector<std::vector<double>>& y) {
  const std::size_t R = y.size();
  if (R < 2) throw std::invalid_argument("two_way_anova: needs at least 2 rows (operators)");
  const std::size_t C = y[0].size();
  if (C < 2) throw std::invalid_argument("two_way_anova: needs at least 2 columns (modes)");
  for (const auto& row : y) {
    if (row.size() != C) throw std::invalid_argument("two_way_anova: rows of different lengths");
    for (double v : row)
      if (!std::isfinite(v)) throw std::invalid_argument("two_way_anova: non-finite observation");
  }
  double grand = 0;
  std::vector<double> row_mean(R, 0.0), col_mean(C, 0.0);
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) {
      row_mean[r] += y[r][c] / static_cast<double>(C);
      col_mean[c] += y[r][c] / static_cast<double>(R);
      grand += y[r][c] / static_cast<double>(R * C);
    }
  TwoWayAnova a;
  for (double m : row_mean) a.ss_rows += static_cast<double>(C) * (m - grand) * (m - grand);
  for (double m : col_mean) a.ss_cols += static_cast<double>(R) * (m - grand) * (m - grand);
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) {
      const double e = y[r][c] - row_mean[r] - col_mean[c] + grand;
      a.ss_error += e * e;
    }
  a.df_rows = static_cast<int>(R) - 1;
  a.df_cols = static_cast<int>(C) - 1;
  a.df_error = a.df_rows * a.df_cols;
  const double ms_error = a.ss_error / a.df_error;
  const auto f = [&](double ss, int df) {
    const double ms = ss / df;
    if (ms_error > 1e-300 * (1.0 + ms)) return ms / ms_error;
    return ms > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  };
  a.f_rows = f(a.ss_rows, a.df_rows);
  a.f_cols = f(a.ss_cols, a.df_cols);
  a.p_rows = upper_tail(a.f_rows, a.df_rows, a.df_error);
  a.p_cols = upper_tail(a.f_cols, a.df_cols, a.df_error);
  return a;
}

}  // namespace tandem::app
