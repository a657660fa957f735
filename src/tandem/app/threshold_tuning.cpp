#include "tandem/app/threshold_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "tandem/app/svg_plot.hpp"
#include "tandem/core/config.hpp"

namespace tandem::app {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}
bool parse_number(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used > 0 && std::isfinite(v);
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

PsiLog read_psi_log(const std::filesystem::path& file, double period_if_no_time, double skip_seconds) {
  std::ifstream in(file);
  if (!in) throw ConfigError::file_problem(file.string(), "cannot open file");
  PsiLog log;
  log.sample_period = period_if_no_time;
  std::string line;
  // Files written on Windows end lines with \r\n: drop the \r.
  const auto next_line = [&] {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  next_line();
  const auto header = split(line);
  int psi_col = -1, t_col = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "psi") psi_col = static_cast<int>(i);
    if (header[i] == "t") t_col = static_cast<int>(i);
  }
  double v = 0;
  std::vector<double> times;
  int line_no = 1;
  if (psi_col < 0) {  // one number per line, no header
    if (!parse_number(line, v))
      throw ConfigError(file.string(), "psi", line, "a CSV with a 'psi' column, or one number per line", 0);
    log.psi.push_back(v);
  }
  while (next_line()) {
    ++line_no;
    if (line.empty()) continue;
    if (psi_col < 0) {
      if (!parse_number(line, v)) throw ConfigError(file.string(), "psi", line, "a finite number", line_no - 1);
      log.psi.push_back(v);
      continue;
    }
    const auto cells = split(line);
    if (static_cast<int>(cells.size()) <= psi_col || !parse_number(cells[static_cast<std::size_t>(psi_col)], v))
      throw ConfigError(file.string(), "psi", line, "a finite number in the psi column", line_no - 1);
    log.psi.push_back(v);
    if (t_col >= 0 && static_cast<int>(cells.size()) > t_col && parse_number(cells[static_cast<std::size_t>(t_col)], v))
      times.push_back(v);
  }
  if (times.size() >= 2 && times.size() == log.psi.size()) {
    const double T = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
    if (!(T > 0)) throw ConfigError(file.string(), "t", fmt::format("{}", T), "increasing time stamps");
    log.sample_period = T;
  }
  // The first skip_seconds (e.g. grasping, the robot at rest), and leading zeros (the time before
  // the robot was guided: ψ is not computed there), are not data.
  auto first = std::find_if(log.psi.begin(), log.psi.end(), [](double x) { return x != 0.0; });
  const auto by_time = static_cast<std::ptrdiff_t>(std::llround(std::max(0.0, skip_seconds) / log.sample_period));
  if (by_time > first - log.psi.begin()) first = log.psi.begin() + std::min<std::ptrdiff_t>(by_time, std::ssize(log.psi));
  log.skipped_leading = static_cast<std::size_t>(first - log.psi.begin());
  log.psi.erase(log.psi.begin(), first);
  return log;
}

std::string render_threshold_histogram(const interaction::ThresholdFit& fit, const std::vector<double>& psi) {
  const auto& x = fit.inliers.empty() ? psi : fit.inliers;
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const double lo = *lo_it, hi = std::max(*hi_it, fit.threshold);
  const int bins = 60;
  const double w = (hi - lo) / bins > 0 ? (hi - lo) / bins : 1.0;
  std::vector<double> count(bins, 0.0);
  for (double v : x) count[static_cast<std::size_t>(std::clamp(static_cast<int>((v - lo) / w), 0, bins - 1))] += 1;
  Series hist{"histogram", {}, {}};
  for (int b = 0; b < bins; ++b) {  // a step line: both edges of every bin
    const double d = count[static_cast<std::size_t>(b)] / (static_cast<double>(x.size()) * w);
    hist.x.insert(hist.x.end(), {lo + b * w, lo + (b + 1) * w});
    hist.y.insert(hist.y.end(), {d, d});
  }
  Series pdf{"log-normal fit", {}, {}};
  for (int k = 0; k <= 300; ++k) {
    const double v = lo + (hi - lo) * k / 300.0;
    pdf.x.push_back(v);
    pdf.y.push_back(interaction::lognormal_pdf(v, fit.mu, fit.sigma));
  }
  const double top = *std::max_element(hist.y.begin(), hist.y.end());
  Series eps{"threshold", {fit.threshold, fit.threshold}, {0.0, top}};
  return render_svg_plot({fmt::format("psi: log-normal fit mu {:.3f}, sigma {:.3f}; threshold {:.4g} (sec. 3.3.3)",
                                      fit.mu, fit.sigma, fit.threshold),
                          "psi [-]", "density [1/unit of psi]", {hist, pdf, eps}, {}});
}

}  // namespace tandem::app
