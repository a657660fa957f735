#include "tandem/app/threshold_tuning.hpp"

#include <algorithm>
#include <charconv>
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
/// A whole cell as a finite number (surrounding blanks allowed; "1abc" or "0x1p3" are not).
bool parse_number(const std::string& s, double& v) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return false;
  const std::size_t e = s.find_last_not_of(" \t") + 1;
  const char* first = s.data() + b;
  const char* last = s.data() + e;
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, v);
  return ec == std::errc() && ptr == last && std::isfinite(v);
}
}  // namespace

PsiLog read_psi_log(const std::filesystem::path& file, double period_if_no_time, double skip_seconds) {
  const std::string name = file.string();
  if (!(std::isfinite(period_if_no_time) && period_if_no_time > 0))
    throw ConfigError("--period", "period", fmt::format("{}", period_if_no_time), "a sample period > 0 s");
  if (!(std::isfinite(skip_seconds) && skip_seconds >= 0))
    throw ConfigError("--skip", "skip", fmt::format("{}", skip_seconds), "a time >= 0 s");
  std::ifstream in(file);
  if (!in) throw ConfigError::file_problem(name, "cannot open file");
  PsiLog log;
  log.sample_period = period_if_no_time;
  std::vector<int> lines;  // 0-based line of each sample, for messages
  std::string line;
  int line_no = -1;
  // Files written on Windows end lines with \r\n: drop the \r.
  const auto next_line = [&] {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line()) throw ConfigError::file_problem(name, "empty file: expected a 'psi' column or one number per line");
  const auto header = split(line);
  int psi_col = -1, t_col = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const int c = static_cast<int>(i);
    if ((header[i] == "psi" && psi_col >= 0) || (header[i] == "t" && t_col >= 0))
      throw ConfigError(name, header[i], "two columns of that name", "each column once", line_no);
    if (header[i] == "psi") psi_col = c;
    if (header[i] == "t") t_col = c;
  }
  double v = 0;
  std::vector<double> times;
  if (psi_col < 0) {  // one number per line, no header
    if (!parse_number(line, v))
      throw ConfigError(name, "psi", line, "a CSV with a 'psi' column, or one number per line", line_no);
    log.psi.push_back(v);
    lines.push_back(line_no);
  }
  while (next_line()) {
    if (line.empty()) continue;
    if (psi_col < 0) {
      if (!parse_number(line, v)) throw ConfigError(name, "psi", line, "a finite number", line_no);
      log.psi.push_back(v);
      lines.push_back(line_no);
      continue;
    }
    const auto cells = split(line);
    if (static_cast<int>(cells.size()) <= psi_col || !parse_number(cells[static_cast<std::size_t>(psi_col)], v))
      throw ConfigError(name, "psi", line, "a finite number in the psi column", line_no);
    log.psi.push_back(v);
    lines.push_back(line_no);
    if (t_col >= 0) {
      if (static_cast<int>(cells.size()) <= t_col || !parse_number(cells[static_cast<std::size_t>(t_col)], v))
        throw ConfigError(name, "t", line, "a finite time (s) in the t column", line_no);
      times.push_back(v);
    }
  }
  if (times.size() >= 2) {
    const double T = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
    if (!(T > 0 && std::isfinite(T)))
      throw ConfigError(name, "t", fmt::format("{}", T), "increasing time stamps", lines.back());
    log.sample_period = T;
  }
  // The first skip_seconds (e.g. grasping, the robot at rest), and leading zeros (the time before
  // the robot was guided: ψ is not computed there), are not data.
  auto first = std::find_if(log.psi.begin(), log.psi.end(), [](double x) { return x != 0.0; });
  const double by_time_f = std::min(skip_seconds / log.sample_period, 1e15);  // no overflow below
  const auto by_time = static_cast<std::ptrdiff_t>(std::llround(by_time_f));
  if (by_time > first - log.psi.begin()) first = log.psi.begin() + std::min<std::ptrdiff_t>(by_time, std::ssize(log.psi));
  log.skipped_leading = static_cast<std::size_t>(first - log.psi.begin());
  log.psi.erase(log.psi.begin(), first);
  lines.erase(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(log.skipped_leading));
  // What the fit needs, checked here where the line is known (the fit only knows the index).
  if (log.psi.empty())
    throw ConfigError(name, "psi", fmt::format("no samples after the {} skipped", log.skipped_leading),
                      "at least one psi sample after --skip and the leading zeros", line_no);
  for (std::size_t i = 0; i < log.psi.size(); ++i)
    if (!(log.psi[i] > 0))
      throw ConfigError(name, "psi", fmt::format("{}", log.psi[i]),
                        "a number > 0 (a log-normal law has no mass at psi <= 0; trim such samples)", lines[i]);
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
