#pragma once
/// `tandem tune-threshold <log>`: reads a log of the oscillation index psi, fits the automatic
/// threshold of thesis sec. 3.3.3 and writes a histogram with the fitted log-normal PDF.

#include <filesystem>
#include <vector>

#include "tandem/interaction/oscillation_threshold.hpp"

namespace tandem::app {

/// psi samples and the sample period from a CSV: a column named `psi` and, if present, `t`
/// (s, for the period); otherwise one number per line and `period` as given. Throws
/// ConfigError naming file, line and value.
struct PsiLog {
  std::vector<double> psi;
  double sample_period = 0.001;
  std::size_t skipped_leading = 0;  ///< leading samples dropped (skip_seconds, or ψ = 0: not guided yet)
};
/// Reads a ψ log; drops the first `skip_seconds` and any leading ψ = 0 samples.
PsiLog read_psi_log(const std::filesystem::path& file, double period_if_no_time, double skip_seconds = 0.0);

/// SVG histogram of the inliers (density) with the fitted log-normal PDF and the threshold.
std::string render_threshold_histogram(const interaction::ThresholdFit& fit, const std::vector<double>& psi);

}  // namespace tandem::app
