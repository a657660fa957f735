#include "tandem/app/markup_escape.hpp"
#include "tandem/app/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace tandem::app {
namespace {

constexpr double kWidth = 800.0;
constexpr double kHeight = 360.0;
constexpr double kLeft = 72.0;
constexpr double kRight = 180.0;  // room for the legend
constexpr double kTop = 34.0;
constexpr double kBottom = 50.0;
constexpr double kPlotW = kWidth - kLeft - kRight;
constexpr double kPlotH = kHeight - kTop - kBottom;
constexpr double kLegendRow = 18.0;
constexpr std::size_t kLegendMaxChars = 18;  // code points; keeps labels inside the canvas
constexpr int kXTicks = 6;                   // targets, the actual count is 1-2-5 driven
constexpr int kYTicks = 5;
// Beyond this the span of the axis could overflow a double.
constexpr double kMaxAbs = 1e300;

// Okabe–Ito, yellow last because it is hard to see on white.
constexpr std::array<std::string_view, 8> kPalette{"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                   "#E69F00", "#56B4E9", "#000000", "#F0E442"};
// After the palette is used up, dashes keep series distinguishable.
constexpr std::array<std::string_view, 4> kDashes{"", "6 3", "2 2", "8 3 2 3"};


/// Pixel coordinate with at most one decimal; finer detail is invisible and costs bytes.
void append_coord(std::string& out, double v) {
  const double r = std::round(v * 10.0) / 10.0;
  auto it = std::back_inserter(out);
  const auto tenths = static_cast<std::int64_t>(std::llround(r * 10.0));
  if (tenths % 10 == 0) {
    fmt::format_to(it, "{}", tenths / 10);
  } else {
    fmt::format_to(it, "{:.1f}", r);
  }
}

std::string coord(double v) {
  std::string s;
  append_coord(s, v);
  return s;
}

/// Truncates to max_chars UTF-8 code points, adding an ellipsis when something was cut.
std::string truncate_utf8(const std::string& s, std::size_t max_chars) {
  std::size_t chars = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0U) != 0x80U) {  // not a continuation byte
      if (chars == max_chars) {
        return s.substr(0, i) + "\u2026";
      }
      ++chars;
    }
  }
  return s;
}

struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  double step = 1.0;
  int step_exp = 0;  // step = {1,2,5} * 10^step_exp, drives label precision
  std::vector<double> ticks;
};

/// A [lo, hi] that covers the data, padded when degenerate, split into 1-2-5 steps.
Axis make_axis(double lo, double hi, int target_ticks) {
  if (!(lo <= hi)) {  // no finite data
    lo = 0.0;
    hi = 1.0;
  }
  lo = std::clamp(lo, -kMaxAbs, kMaxAbs);
  hi = std::clamp(hi, -kMaxAbs, kMaxAbs);
  // A span this small relative to the values would need ~16-digit tick labels.
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= magnitude * 1e-9) {
    const double mid = lo + (hi - lo) / 2.0;
    const double pad = mid == 0.0 ? 1.0 : std::abs(mid) * 0.1;
    lo = mid - pad;
    hi = mid + pad;
  }
  Axis axis;
  const double raw = (hi - lo) / target_ticks;
  int exp10 = static_cast<int>(std::floor(std::log10(raw)));
  const double mag = std::pow(10.0, exp10);
  const double norm = raw / mag;
  // Thresholds at the geometric means between 1, 2, 5, 10 keep the count near the target.
  double mult = 10.0;
  if (norm < 1.4142) {
    mult = 1.0;
  } else if (norm < 3.1623) {
    mult = 2.0;
  } else if (norm < 7.0711) {
    mult = 5.0;
  }
  if (mult == 10.0) {
    mult = 1.0;
    ++exp10;
  }
  axis.step_exp = exp10;
  axis.step = mult * std::pow(10.0, exp10);
  // The tolerance stops rounding noise (e.g. 4.0000000001 steps) from adding a whole tick.
  const double first = std::floor(lo / axis.step + 1e-9);
  const double last = std::ceil(hi / axis.step - 1e-9);
  const auto count = static_cast<int>(last - first);
  for (int i = 0; i <= count; ++i) {
    double t = (first + i) * axis.step;  // multiply, not accumulate: no drift
    if (t == 0.0) {
      t = 0.0;  // no "-0"
    }
    axis.ticks.push_back(t);
  }
  axis.lo = axis.ticks.front();
  axis.hi = axis.ticks.back();
  return axis;
}

/// Compact tick label with just enough digits to tell neighbouring ticks apart.
std::string tick_label(double t, const Axis& axis) {
  if (t == 0.0) {
    return "0";
  }
  const double max_abs = std::max(std::abs(axis.lo), std::abs(axis.hi));
  if (axis.step_exp >= -4 && max_abs < 1e6) {
    return fmt::format("{:.{}f}", t, std::max(0, -axis.step_exp));
  }
  const int lead_exp = static_cast<int>(std::floor(std::log10(std::abs(t))));
  const int digits = std::clamp(lead_exp - axis.step_exp, 0, 16);
  std::string s = fmt::format("{:.{}e}", t, digits);
  // "2.50e-06" -> "2.5e-6", "1.0e+07" -> "1e7"
  const std::size_t e = s.find('e');
  std::string mantissa = s.substr(0, e);
  if (mantissa.find('.') != std::string::npos) {
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') {
      mantissa.pop_back();
    }
  }
  const int exponent = std::stoi(s.substr(e + 1));
  return fmt::format("{}e{}", mantissa, exponent);
}

struct Mapping {
  const Axis& x;
  const Axis& y;
  [[nodiscard]] double px(double v) const {
    const double p = kLeft + (v - x.lo) / (x.hi - x.lo) * kPlotW;
    return std::clamp(p, kLeft, kLeft + kPlotW);
  }
  [[nodiscard]] double py(double v) const {
    const double p = kTop + kPlotH - (v - y.lo) / (y.hi - y.lo) * kPlotH;
    return std::clamp(p, kTop, kTop + kPlotH);
  }
};

struct Point {
  double x;
  double y;
};

/// Min/max-per-pixel-column decimation of consecutive points. Keeping first, min, max and
/// last of each column preserves peaks and the joins to neighbouring columns, so the drawing
/// is pixel-identical to the full polyline for monotonic x.
class Decimator {
 public:
  void add(Point p) {
    const auto col = static_cast<std::int64_t>(std::floor(p.x));
    if (!open_ || col != col_) {
      flush();
      open_ = true;
      col_ = col;
      seq_ = 0;
      first_ = min_ = max_ = last_ = {p, 0};
      return;
    }
    const Tagged t{p, ++seq_};
    last_ = t;
    if (p.y < min_.p.y) {
      min_ = t;
    }
    if (p.y > max_.p.y) {
      max_ = t;
    }
  }

  /// Ends the current line (e.g. at a NaN) and returns its points.
  std::vector<Point> take_line() {
    flush();
    open_ = false;
    std::vector<Point> line;
    line.swap(line_);
    return line;
  }

 private:
  struct Tagged {
    Point p;
    std::size_t seq;
  };

  void flush() {
    if (!open_) {
      return;
    }
    std::array<Tagged, 4> picks{first_, min_, max_, last_};
    std::sort(picks.begin(), picks.end(),
              [](const Tagged& a, const Tagged& b) { return a.seq < b.seq; });
    std::size_t prev_seq = SIZE_MAX;
    for (const Tagged& t : picks) {
      if (t.seq == prev_seq) {
        continue;
      }
      prev_seq = t.seq;
      // Points that round to the same output coordinate add bytes but nothing visible.
      if (!line_.empty() && std::abs(line_.back().x - t.p.x) < 0.05 &&
          std::abs(line_.back().y - t.p.y) < 0.05) {
        continue;
      }
      line_.push_back(t.p);
    }
    open_ = false;
  }

  bool open_ = false;
  std::int64_t col_ = 0;
  std::size_t seq_ = 0;
  Tagged first_{};
  Tagged min_{};
  Tagged max_{};
  Tagged last_{};
  std::vector<Point> line_;
};

void append_line(std::string& out, const std::vector<Point>& line, std::string_view colour) {
  if (line.empty()) {
    return;
  }
  auto it = std::back_inserter(out);
  if (line.size() == 1) {  // an isolated point would be invisible as a polyline
    fmt::format_to(it, "<circle cx=\"{}\" cy=\"{}\" r=\"1.5\" fill=\"{}\" stroke=\"none\"/>\n",
                   coord(line[0].x), coord(line[0].y), colour);
    return;
  }
  out += "<polyline points=\"";
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (i != 0) {
      out += ' ';
    }
    append_coord(out, line[i].x);
    out += ',';
    append_coord(out, line[i].y);
  }
  out += "\"/>\n";
}

void append_series(std::string& out, const Series& s, std::size_t index, const Mapping& map) {
  const std::string_view colour = kPalette[index % kPalette.size()];
  const std::string_view dash = kDashes[(index / kPalette.size()) % kDashes.size()];
  auto it = std::back_inserter(out);
  fmt::format_to(it,
                 "<g class=\"series\" data-series=\"{}\" fill=\"none\" stroke=\"{}\" "
                 "stroke-width=\"1.5\" stroke-linejoin=\"round\" stroke-linecap=\"round\"",
                 index, colour);
  if (!dash.empty()) {
    fmt::format_to(it, " stroke-dasharray=\"{}\"", dash);
  }
  out += ">\n";
  Decimator dec;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      append_line(out, dec.take_line(), colour);
      continue;
    }
    dec.add({map.px(s.x[i]), map.py(s.y[i])});
  }
  append_line(out, dec.take_line(), colour);
  out += "</g>\n";
}

void append_text(std::string& out, double x, double y, std::string_view attrs,
                 std::string_view text) {
  fmt::format_to(std::back_inserter(out), "<text x=\"{}\" y=\"{}\"{}{}>", coord(x), coord(y),
                 attrs.empty() ? "" : " ", attrs);
  append_escaped(out, text);
  out += "</text>\n";
}

/// The plot's elements in a 800x360 coordinate box at the origin, without the <svg> wrapper.
void append_plot_body(std::string& out, const PlotSpec& spec) {
  double xmin = INFINITY;
  double xmax = -INFINITY;
  double ymin = INFINITY;
  double ymax = -INFINITY;
  for (const Series& s : spec.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument(
          fmt::format("render_svg_plot: series '{}' in plot '{}' has {} x but {} y values", s.label,
                      spec.title, s.x.size(), s.y.size()));
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xmin = std::min(xmin, s.x[i]);
        xmax = std::max(xmax, s.x[i]);
        ymin = std::min(ymin, s.y[i]);
        ymax = std::max(ymax, s.y[i]);
      }
    }
  }
  const bool has_data = xmin <= xmax;
  if (!has_data) {  // without data, let the bands define the x range
    for (const auto& [a, b] : spec.shaded_x_ranges) {
      for (const double v : {a, b}) {
        if (std::isfinite(v)) {
          xmin = std::min(xmin, v);
          xmax = std::max(xmax, v);
        }
      }
    }
  }
  const Axis ax = make_axis(xmin, xmax, kXTicks);
  const Axis ay = make_axis(ymin, ymax, kYTicks);
  const Mapping map{ax, ay};
  const double right = kLeft + kPlotW;
  const double bottom = kTop + kPlotH;
  auto it = std::back_inserter(out);

  fmt::format_to(it, "<rect class=\"background\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n",
                 kWidth, kHeight);

  out += "<g class=\"bands\" fill=\"#e4e4e4\" stroke=\"none\">\n";
  for (auto [a, b] : spec.shaded_x_ranges) {
    if (std::isnan(a) || std::isnan(b)) {
      continue;
    }
    if (a > b) {
      std::swap(a, b);
    }
    // Map clamps, so bands reaching beyond the axes (or ±inf) stop at the frame.
    const double x0 = map.px(std::clamp(a, -kMaxAbs, kMaxAbs));
    const double x1 = map.px(std::clamp(b, -kMaxAbs, kMaxAbs));
    if (x1 - x0 <= 0.0 && (b < ax.lo || a > ax.hi)) {
      continue;  // entirely outside
    }
    // Keep zero-width bands visible as a hairline.
    fmt::format_to(it, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>\n", coord(x0),
                   coord(kTop), coord(std::max(x1 - x0, 1.0)), coord(kPlotH));
  }
  out += "</g>\n";

  out += "<g class=\"grid\" stroke=\"#d0d0d0\" stroke-width=\"0.6\">\n";
  for (const double t : ax.ticks) {
    const std::string x = coord(map.px(t));
    fmt::format_to(it, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>\n", x, coord(kTop),
                   coord(bottom));
  }
  for (const double t : ay.ticks) {
    const std::string y = coord(map.py(t));
    fmt::format_to(it, "<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>\n", y, coord(kLeft),
                   coord(right));
  }
  out += "</g>\n";

  out += "<g class=\"ticks\" stroke=\"#333333\" stroke-width=\"1\">\n";
  for (const double t : ax.ticks) {
    const std::string x = coord(map.px(t));
    fmt::format_to(it, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>\n", x, coord(bottom),
                   coord(bottom + 4));
  }
  for (const double t : ay.ticks) {
    const std::string y = coord(map.py(t));
    fmt::format_to(it, "<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>\n", y, coord(kLeft - 4),
                   coord(kLeft));
  }
  out += "</g>\n";

  // Tick labels sit exactly at the tick position (dy does the visual centring), so readers
  // and tests can recover the value-to-pixel mapping from them.
  out += "<g class=\"tick-labels\" fill=\"#333333\" font-size=\"11\">\n";
  for (const double t : ax.ticks) {
    append_text(out, map.px(t), bottom + 8, "class=\"tick-x\" text-anchor=\"middle\" dy=\"0.8em\"",
                tick_label(t, ax));
  }
  for (const double t : ay.ticks) {
    append_text(out, kLeft - 7, map.py(t), "class=\"tick-y\" text-anchor=\"end\" dy=\"0.35em\"",
                tick_label(t, ay));
  }
  out += "</g>\n";

  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    append_series(out, spec.series[i], i, map);
  }

  fmt::format_to(it,
                 "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" "
                 "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n",
                 coord(kLeft), coord(kTop), coord(kPlotW), coord(kPlotH));

  if (!has_data) {
    append_text(out, kLeft + kPlotW / 2, kTop + kPlotH / 2,
                "class=\"no-data\" text-anchor=\"middle\" fill=\"#888888\"", "no data");
  }

  append_text(out, kWidth / 2, 22,
              "class=\"title\" text-anchor=\"middle\" font-size=\"15\" "
              "font-weight=\"bold\"",
              spec.title);
  append_text(out, kLeft + kPlotW / 2, kHeight - 10, "class=\"x-label\" text-anchor=\"middle\"",
              spec.x_label);
  fmt::format_to(it,
                 "<text class=\"y-label\" text-anchor=\"middle\" "
                 "transform=\"translate(18,{}) rotate(-90)\">",
                 coord(kTop + kPlotH / 2));
  append_escaped(out, spec.y_label);
  out += "</text>\n";

  // Legend to the right of the frame; rows that do not fit are summarised.
  out += "<g class=\"legend\" font-size=\"12\">\n";
  const double lx = right + 12;
  const auto max_rows = static_cast<std::size_t>(kPlotH / kLegendRow);
  const std::size_t n = spec.series.size();
  const std::size_t shown = n <= max_rows ? n : max_rows - 1;
  for (std::size_t i = 0; i < shown; ++i) {
    const double y = kTop + 8 + kLegendRow * static_cast<double>(i);
    const std::string_view colour = kPalette[i % kPalette.size()];
    const std::string_view dash = kDashes[(i / kPalette.size()) % kDashes.size()];
    fmt::format_to(it,
                   "<line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke=\"{3}\" "
                   "stroke-width=\"2\"",
                   coord(lx), coord(lx + 22), coord(y), colour);
    if (!dash.empty()) {
      fmt::format_to(it, " stroke-dasharray=\"{}\"", dash);
    }
    out += "/>\n";
    fmt::format_to(it, "<text x=\"{}\" y=\"{}\" dy=\"0.35em\">", coord(lx + 28), coord(y));
    const std::string& label = spec.series[i].label;
    const std::string shortened = truncate_utf8(label, kLegendMaxChars);
    if (shortened.size() != label.size()) {  // full label as a tooltip
      out += "<title>";
      append_escaped(out, label);
      out += "</title>";
    }
    append_escaped(out, shortened);
    out += "</text>\n";
  }
  if (shown < n) {
    append_text(out, lx, kTop + 8 + kLegendRow * static_cast<double>(shown),
                "dy=\"0.35em\" fill=\"#666666\"", fmt::format("+{} more", n - shown));
  }
  out += "</g>\n";
}

void append_svg_open(std::string& out, double height) {
  fmt::format_to(std::back_inserter(out),
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
                 "viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" font-size=\"12\">\n",
                 kWidth, height);
}

/// Quantile of sorted data, linear interpolation between order statistics (type 7).
double sorted_quantile(const std::vector<double>& x, double q) {
  const double h = q * static_cast<double>(x.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  return i + 1 < x.size() ? x[i] + (h - static_cast<double>(i)) * (x[i + 1] - x[i]) : x[i];
}

void append_boxplot_body(std::string& out, const BoxPlotSpec& spec) {
  auto it = std::back_inserter(out);
  std::vector<std::vector<double>> data;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& g : spec.groups) {
    std::vector<double> v;
    for (double x : g.values)
      if (std::isfinite(x) && std::abs(x) < kMaxAbs) v.push_back(x);
    std::sort(v.begin(), v.end());
    if (!v.empty()) {
      lo = std::min(lo, v.front());
      hi = std::max(hi, v.back());
    }
    data.push_back(std::move(v));
  }
  if (!(lo <= hi)) lo = 0, hi = 1;
  const Axis ay = make_axis(lo, hi, kYTicks);
  const double bottom = kTop + kPlotH;
  const auto py = [&](double y) { return bottom - (y - ay.lo) / (ay.hi - ay.lo) * kPlotH; };
  out += "<g class=\"grid\" stroke=\"#d0d0d0\" stroke-width=\"0.6\">\n";
  for (const double t : ay.ticks)
    fmt::format_to(it, "<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>\n", coord(py(t)), coord(kLeft),
                   coord(kLeft + kPlotW));
  out += "</g>\n<g class=\"tick-labels\" fill=\"#333333\" font-size=\"11\">\n";
  for (const double t : ay.ticks)
    append_text(out, kLeft - 7, py(t), "class=\"tick-y\" text-anchor=\"end\" dy=\"0.35em\"", tick_label(t, ay));
  out += "</g>\n";
  const double slot = kPlotW / static_cast<double>(std::max<std::size_t>(1, data.size()));
  for (std::size_t i = 0; i < data.size(); ++i) {
    const double cx = kLeft + slot * (static_cast<double>(i) + 0.5), w = std::min(60.0, 0.5 * slot);
    const std::string_view colour = kPalette[i % kPalette.size()];
    append_text(out, cx, bottom + 8, "class=\"box-label\" text-anchor=\"middle\" dy=\"0.8em\"",
                fmt::format("{} (n={})", spec.groups[i].label, data[i].size()));
    const auto& v = data[i];
    if (v.empty()) continue;
    const double q1 = sorted_quantile(v, 0.25), med = sorted_quantile(v, 0.5), q3 = sorted_quantile(v, 0.75);
    const double iqr = q3 - q1;
    double wlo = q1, whi = q3;
    for (double x : v) {
      if (x >= q1 - 1.5 * iqr) wlo = std::min(wlo, x);
      if (x <= q3 + 1.5 * iqr) whi = std::max(whi, x);
    }
    fmt::format_to(it, "<g class=\"box\" stroke=\"{}\" stroke-width=\"1.5\">\n", colour);
    fmt::format_to(it, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>\n", coord(cx), coord(py(whi)), coord(py(q3)));
    fmt::format_to(it, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>\n", coord(cx), coord(py(q1)), coord(py(wlo)));
    for (double y : {wlo, whi})
      fmt::format_to(it, "<line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\"/>\n", coord(cx - w / 4), coord(cx + w / 4), coord(py(y)));
    fmt::format_to(it, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"0.25\"/>\n",
                   coord(cx - w / 2), coord(py(q3)), coord(w), coord(std::max(py(q1) - py(q3), 0.5)), colour);
    fmt::format_to(it, "<line class=\"median\" x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke-width=\"2.5\"/>\n",
                   coord(cx - w / 2), coord(cx + w / 2), coord(py(med)));
    for (double x : v)
      if (x < wlo || x > whi)
        fmt::format_to(it, "<circle class=\"outlier\" cx=\"{}\" cy=\"{}\" r=\"2.5\" fill=\"none\"/>\n", coord(cx), coord(py(x)));
    out += "</g>\n";
  }
  fmt::format_to(it,
                 "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
                 "stroke=\"#333333\" stroke-width=\"1\"/>\n",
                 coord(kLeft), coord(kTop), coord(kPlotW), coord(kPlotH));
  append_text(out, kWidth / 2, 22, "class=\"title\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"",
              spec.title);
  fmt::format_to(it, "<text class=\"y-label\" text-anchor=\"middle\" transform=\"translate(18,{}) rotate(-90)\">",
                 coord(kTop + kPlotH / 2));
  append_escaped(out, spec.y_label);
  out += "</text>\n";
}

}  // namespace

std::string render_svg_boxplots(const std::vector<BoxPlotSpec>& plots) {
  std::string out;
  append_svg_open(out, kHeight * static_cast<double>(plots.size()));
  for (std::size_t i = 0; i < plots.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "<g class=\"plot\" transform=\"translate(0,{})\">\n",
                   kHeight * static_cast<double>(i));
    append_boxplot_body(out, plots[i]);
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

std::string render_svg_plot(const PlotSpec& spec) {
  std::string out;
  out.reserve(16 * 1024);
  append_svg_open(out, kHeight);
  append_plot_body(out, spec);
  out += "</svg>\n";
  return out;
}

std::string render_svg_stack(const std::vector<PlotSpec>& plots) {
  std::string out;
  out.reserve(16 * 1024 * (plots.size() + 1));
  append_svg_open(out, kHeight * static_cast<double>(plots.size()));
  for (std::size_t i = 0; i < plots.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "<g class=\"plot\" transform=\"translate(0,{})\">\n",
                   kHeight * static_cast<double>(i));
    append_plot_body(out, plots[i]);
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

void write_svg(const std::filesystem::path& path, const std::string& svg) {
  errno = 0;
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) {
    file.write(svg.data(), static_cast<std::streamsize>(svg.size()));
    file.close();
  }
  if (!file) {
    const std::string reason =
        errno != 0 ? std::generic_category().message(errno) : std::string("I/O error");
    throw std::runtime_error(
        fmt::format("write_svg: cannot write '{}': {}", path.string(), reason));
  }
}

}  // namespace tandem::app
