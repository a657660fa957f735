#include "tandem/app/svg_plot.hpp"
#include "tandem/core/numbers.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

namespace tandem::app {
namespace {

// ---- A small XML well-formedness checker and element extraction (no regex: the point
// lists are long enough to overflow std::regex's recursion).

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == ':' ||
         c == '.';
}

/// Returns "" if s is well-formed XML with a single root, else what is wrong and where.
std::string check_xml(std::string_view s) {
  std::vector<std::string> stack;
  int roots = 0;
  auto check_entity = [&](std::size_t at) -> bool {
    const std::size_t semi = s.find(';', at);
    if (semi == std::string_view::npos || semi - at > 10) {
      return false;
    }
    const std::string_view ent = s.substr(at, semi - at + 1);
    return ent == "&amp;" || ent == "&lt;" || ent == "&gt;" || ent == "&quot;" || ent == "&apos;" ||
           (ent.size() > 3 && ent[1] == '#');
  };
  auto fail = [&](std::string_view what, std::size_t at) {
    return std::string(what) + " at " + std::to_string(at) + ": '" + std::string(s.substr(at, 40)) +
           "'";
  };
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '&') {
      if (!check_entity(i)) {
        return fail("bad entity in text", i);
      }
      ++i;
      continue;
    }
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      return fail("control character", i);
    }
    if (c != '<') {
      if (stack.empty() && std::isspace(static_cast<unsigned char>(c)) == 0) {
        return fail("text outside the root", i);
      }
      ++i;
      continue;
    }
    if (s.substr(i, 2) == "<?") {
      const std::size_t end = s.find("?>", i);
      if (end == std::string_view::npos) {
        return fail("unterminated <?", i);
      }
      i = end + 2;
      continue;
    }
    if (s.substr(i, 4) == "<!--") {
      const std::size_t end = s.find("-->", i);
      if (end == std::string_view::npos) {
        return fail("unterminated comment", i);
      }
      i = end + 3;
      continue;
    }
    if (s.substr(i, 2) == "</") {
      std::size_t j = i + 2;
      while (j < s.size() && is_name_char(s[j])) {
        ++j;
      }
      const std::string name(s.substr(i + 2, j - i - 2));
      if (j >= s.size() || s[j] != '>') {
        return fail("bad end tag", i);
      }
      if (stack.empty() || stack.back() != name) {
        return fail("mismatched end tag </" + name + ">", i);
      }
      stack.pop_back();
      i = j + 1;
      continue;
    }
    // Start tag.
    std::size_t j = i + 1;
    while (j < s.size() && is_name_char(s[j])) {
      ++j;
    }
    const std::string name(s.substr(i + 1, j - i - 1));
    if (name.empty()) {
      return fail("raw '<'", i);
    }
    std::set<std::string> attrs;
    bool self_closing = false;
    while (true) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j])) != 0) {
        ++j;
      }
      if (j >= s.size()) {
        return fail("unterminated tag", i);
      }
      if (s.substr(j, 2) == "/>") {
        self_closing = true;
        j += 2;
        break;
      }
      if (s[j] == '>') {
        ++j;
        break;
      }
      const std::size_t a = j;
      while (j < s.size() && is_name_char(s[j])) {
        ++j;
      }
      const std::string attr(s.substr(a, j - a));
      if (attr.empty() || j >= s.size() || s[j] != '=') {
        return fail("bad attribute", j);
      }
      if (!attrs.insert(attr).second) {
        return fail("duplicate attribute " + attr, a);
      }
      ++j;
      if (j >= s.size() || s[j] != '"') {
        return fail("unquoted attribute", j);
      }
      const std::size_t end = s.find('"', j + 1);
      if (end == std::string_view::npos) {
        return fail("unterminated attribute", j);
      }
      for (std::size_t k = j + 1; k < end; ++k) {
        if (s[k] == '<') {
          return fail("raw '<' in attribute", k);
        }
        if (s[k] == '&' && !check_entity(k)) {
          return fail("bad entity in attribute", k);
        }
      }
      j = end + 1;
    }
    if (stack.empty()) {
      ++roots;
    }
    if (!self_closing) {
      stack.push_back(name);
    }
    i = j;
  }
  if (!stack.empty()) {
    return "unclosed <" + stack.back() + ">";
  }
  if (roots != 1) {
    return std::to_string(roots) + " root elements";
  }
  return "";
}

/// The start tags "<name ...>" in s, in order.
std::vector<std::string> start_tags(std::string_view s, std::string_view name) {
  std::vector<std::string> tags;
  const std::string open = "<" + std::string(name);
  for (std::size_t pos = s.find(open); pos != std::string_view::npos; pos = s.find(open, pos + 1)) {
    const char next = s[pos + open.size()];
    if (next != ' ' && next != '>' && next != '/') {
      continue;
    }
    tags.emplace_back(s.substr(pos, s.find('>', pos) - pos + 1));
  }
  return tags;
}

std::string attr(std::string_view tag, std::string_view name) {
  // Appended, not " " + std::string(name): GCC 12's -Wstringop-overflow misfires on that in
  // some unity batches.
  std::string key = " ";
  key.append(name).append("=\"");
  const std::size_t pos = tag.find(key);
  if (pos == std::string_view::npos) {
    return "";
  }
  const std::size_t start = pos + key.size();
  return std::string(tag.substr(start, tag.find('"', start) - start));
}

double to_double(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_TRUE(end != text.c_str() && *end == '\0') << "not a number: '" << text << "'";
  return v;
}

struct Tick {
  double value;
  double pixel;
};

/// Tick labels of one axis ("tick-x" or "tick-y"): value and the pixel position they mark.
std::vector<Tick> ticks(std::string_view svg, std::string_view cls) {
  std::vector<Tick> out;
  const std::string marker = "class=\"" + std::string(cls) + "\"";
  for (std::size_t pos = svg.find(marker); pos != std::string_view::npos;
       pos = svg.find(marker, pos + 1)) {
    const std::size_t tag_start = svg.rfind('<', pos);
    const std::size_t tag_end = svg.find('>', pos);
    const std::string_view tag = svg.substr(tag_start, tag_end - tag_start + 1);
    const std::size_t text_end = svg.find("</text>", tag_end);
    const std::string text(svg.substr(tag_end + 1, text_end - tag_end - 1));
    const double pixel = to_double(attr(tag, cls == "tick-x" ? "x" : "y"));
    out.push_back({to_double(text), pixel});
  }
  return out;
}

/// The body of <g class="series" data-series="index">...</g>.
std::string series_group(std::string_view svg, std::size_t index) {
  const std::string marker = "data-series=\"" + std::to_string(index) + "\"";
  const std::size_t pos = svg.find(marker);
  if (pos == std::string_view::npos) {
    return "";
  }
  const std::size_t body = svg.find('>', pos) + 1;
  return std::string(svg.substr(body, svg.find("</g>", body) - body));
}

struct Pixel {
  double x;
  double y;
};

std::vector<std::vector<Pixel>> polylines(std::string_view group) {
  std::vector<std::vector<Pixel>> lines;
  for (const std::string& tag : start_tags(group, "polyline")) {
    std::istringstream in(attr(tag, "points"));
    std::vector<Pixel> line;
    std::string pair;
    while (in >> pair) {
      const std::size_t comma = pair.find(',');
      line.push_back({to_double(pair.substr(0, comma)), to_double(pair.substr(comma + 1))});
    }
    lines.push_back(line);
  }
  return lines;
}

/// Value-to-pixel map recovered from the outermost tick labels.
double map_tick(const std::vector<Tick>& t, double v) {
  const Tick& a = t.front();
  const Tick& b = t.back();
  return a.pixel + (v - a.value) / (b.value - a.value) * (b.pixel - a.pixel);
}

Series line(std::string label, std::vector<double> x, std::vector<double> y) {
  return Series{std::move(label), std::move(x), std::move(y)};
}

/// A long, noisy-looking but deterministic signal sampled at 1 kHz.
Series long_series(std::size_t n) {
  Series s;
  s.label = "long";
  s.x.resize(n);
  s.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto t = static_cast<double>(i) * 1e-3;
    s.x[i] = t;
    s.y[i] = 0.5 * std::sin(t * 3.0) + 0.2 * std::sin(static_cast<double>(i) * 1.7);
  }
  return s;
}

// ---- Tests

TEST(SvgPlot, IsWellFormedAndEscapesText) {
  PlotSpec spec;
  spec.title = "Force <&> \"quoted\" 'single'";
  spec.x_label = "t [s] <b>";
  spec.y_label = "F & M [N]";
  spec.series.push_back(line("x < y && z\x01", {0, 1, 2}, {1, 3, 2}));
  spec.series.push_back(line("second", {0, 1, 2}, {2, 1, 0}));
  spec.shaded_x_ranges = {{0.5, 1.5}};
  const std::string svg = render_svg_plot(spec);

  EXPECT_EQ(check_xml(svg), "");
  EXPECT_NE(svg.find("Force &lt;&amp;&gt; &quot;quoted&quot; &#39;single&#39;"), std::string::npos);
  EXPECT_NE(svg.find("t [s] &lt;b&gt;"), std::string::npos);
  EXPECT_NE(svg.find("F &amp; M [N]"), std::string::npos);
  EXPECT_NE(svg.find("x &lt; y &amp;&amp; z"), std::string::npos);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
  EXPECT_EQ(svg.find('\x01'), std::string::npos);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"360\""),
            std::string::npos);
}

TEST(SvgPlot, CheckerRejectsBrokenXml) {
  // Guards against a checker that accepts everything.
  EXPECT_NE(check_xml("<svg><g></svg>"), "");
  EXPECT_NE(check_xml("<svg><text>a < b</text></svg>"), "");
  EXPECT_NE(check_xml("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(check_xml("<svg a=\"1\" a=\"2\"/>"), "");
  EXPECT_NE(check_xml("<svg/><svg/>"), "");
  EXPECT_EQ(check_xml("<?xml version=\"1.0\"?>\n<svg><g a=\"&amp;\"/>x &lt; y</svg>\n"), "");
}

TEST(SvgPlot, StackHasOnePlotPerSpecAndIsWellFormed) {
  std::vector<PlotSpec> plots(3);
  for (std::size_t i = 0; i < plots.size(); ++i) {
    plots[i].title = "plot " + std::to_string(i);
    plots[i].series.push_back(line("s", {0, 1}, {0, static_cast<double>(i)}));
  }
  const std::string svg = render_svg_stack(plots);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_EQ(start_tags(svg, "g").size() - start_tags(svg, "g class=\"plot\"").size(),
            start_tags(render_svg_plot(plots[0]), "g").size() * 3);
  EXPECT_EQ(start_tags(svg, "g class=\"plot\"").size(), 3U);
  EXPECT_NE(svg.find("height=\"1080\""), std::string::npos);
  EXPECT_NE(svg.find("translate(0,720)"), std::string::npos);
  EXPECT_EQ(check_xml(render_svg_stack({})), "");
}

TEST(SvgPlot, EmptyAndConstantDataGiveValidPaddedAxes) {
  PlotSpec empty;
  empty.title = "nothing";
  empty.series.push_back(line("empty", {}, {}));
  empty.series.push_back(line("all non-finite", {kNaN, 1.0}, {1.0, kInf}));

  PlotSpec constant;
  constant.series.push_back(line("five", {3, 3, 3}, {5, 5, 5}));

  PlotSpec zero;
  zero.series.push_back(line("zero", {0}, {0}));

  for (const PlotSpec* spec : {&empty, &constant, &zero}) {
    const std::string svg = render_svg_plot(*spec);
    EXPECT_EQ(check_xml(svg), "");
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
    for (const char* axis : {"tick-x", "tick-y"}) {
      const auto t = ticks(svg, axis);
      ASSERT_GE(t.size(), 2U) << axis;
      EXPECT_LT(t.front().value, t.back().value) << axis;
    }
  }
  EXPECT_NE(render_svg_plot(empty).find("no data"), std::string::npos);

  const std::string svg = render_svg_plot(constant);
  const auto ty = ticks(svg, "tick-y");
  const auto tx = ticks(svg, "tick-x");
  EXPECT_LT(ty.front().value, 5.0);
  EXPECT_GT(ty.back().value, 5.0);
  EXPECT_LT(tx.front().value, 3.0);
  EXPECT_GT(tx.back().value, 3.0);
  // Three identical points collapse to one, drawn as a dot.
  EXPECT_EQ(start_tags(series_group(svg, 0), "circle").size(), 1U);
}

TEST(SvgPlot, MillionPointSeriesStaysSmall) {
  PlotSpec spec;
  spec.title = "1e6 points";
  spec.series.push_back(long_series(1'000'000));
  spec.series.push_back(long_series(1'000'000));
  for (double& y : spec.series[1].y) {
    y = -y;
  }
  const std::string svg = render_svg_plot(spec);
  EXPECT_LT(svg.size(), 300'000U);
  EXPECT_EQ(check_xml(svg), "");
  const auto lines = polylines(series_group(svg, 0));
  ASSERT_EQ(lines.size(), 1U);
  // At most first/min/max/last per pixel column of a 560 px wide frame.
  EXPECT_LE(lines[0].size(), 4U * 600U);
  EXPECT_GT(lines[0].size(), 500U);
}

TEST(SvgPlot, SpikesSurviveDecimation) {
  PlotSpec spec;
  Series s = long_series(1'000'000);
  const std::size_t up = 123'457;
  const std::size_t down = 876'543;
  s.y[up] = 9.3;
  s.y[down] = -7.7;
  spec.series.push_back(s);
  const std::string svg = render_svg_plot(spec);

  const auto ty = ticks(svg, "tick-y");
  const auto tx = ticks(svg, "tick-x");
  ASSERT_GE(ty.size(), 2U);
  ASSERT_GE(tx.size(), 2U);
  const auto lines = polylines(series_group(svg, 0));
  ASSERT_EQ(lines.size(), 1U);
  const auto [top, bottom] = std::minmax_element(
      lines[0].begin(), lines[0].end(), [](const Pixel& a, const Pixel& b) { return a.y < b.y; });
  // Pixel y grows downwards: the highest drawn point is the up spike, the lowest the down one.
  EXPECT_NEAR(top->y, map_tick(ty, 9.3), 0.06);
  EXPECT_NEAR(top->x, map_tick(tx, s.x[up]), 0.06);
  EXPECT_NEAR(bottom->y, map_tick(ty, -7.7), 0.06);
  EXPECT_NEAR(bottom->x, map_tick(tx, s.x[down]), 0.06);
}

TEST(SvgPlot, NonFinitePointsBreakThePolyline) {
  PlotSpec spec;
  Series s = line("gappy", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, {0, 1, 0, 1, kNaN, 1, 0, 1, 0, 1});
  spec.series.push_back(s);
  // x = inf breaks as well, and an isolated point becomes a dot.
  spec.series.push_back(line("inf", {0, 1, 2, kInf, 4, 5, kNaN, 7}, {1, 2, 3, 4, 5, 6, 7, 8}));
  const std::string svg = render_svg_plot(spec);
  EXPECT_EQ(check_xml(svg), "");

  const auto first = polylines(series_group(svg, 0));
  ASSERT_EQ(first.size(), 2U);
  EXPECT_EQ(first[0].size(), 4U);
  EXPECT_EQ(first[1].size(), 5U);
  EXPECT_LT(first[0].back().x, first[1].front().x);

  const std::string second_group = series_group(svg, 1);
  const auto second = polylines(second_group);
  ASSERT_EQ(second.size(), 2U);
  EXPECT_EQ(second[0].size(), 3U);
  EXPECT_EQ(second[1].size(), 2U);
  EXPECT_EQ(start_tags(second_group, "circle").size(), 1U);  // x = 7 alone
}

TEST(SvgPlot, TicksAreNiceAndCoverTheRange) {
  const std::vector<std::pair<double, double>> ranges = {
      {0, 1},         {-3.7, 12.2}, {1e-6, 3.3e-6}, {-1e5, 2.5e5},   {1000, 1000},   {0.1, 0.1001},
      {-0.02, -0.01}, {7, 1234567}, {1e9, 1e9 + 1}, {-1e-12, 5e-12}, {-1e300, 1e300}};
  for (const auto& [lo, hi] : ranges) {
    PlotSpec spec;
    spec.series.push_back(line("r", {lo, hi}, {hi, lo}));
    const std::string svg = render_svg_plot(spec);
    ASSERT_EQ(check_xml(svg), "") << lo << " " << hi;
    for (const char* axis : {"tick-x", "tick-y"}) {
      SCOPED_TRACE(::testing::Message() << axis << " range [" << lo << ", " << hi << "]");
      const auto t = ticks(svg, axis);
      ASSERT_GE(t.size(), 3U);
      EXPECT_LE(t.size(), 12U);
      const double step = t[1].value - t[0].value;
      ASSERT_GT(step, 0.0);
      const double exponent = std::floor(std::log10(step) + 1e-9);
      const double mantissa = step / std::pow(10.0, exponent);
      EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                  std::abs(mantissa - 5) < 1e-6)
          << "step " << step;
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double k = t[i].value / step;
        EXPECT_NEAR(k, std::round(k), 1e-6) << "tick " << t[i].value << " not a step multiple";
        if (i > 0) {
          EXPECT_NEAR(t[i].value - t[i - 1].value, step, step * 1e-6);
          // Equal spacing in pixels too.
          EXPECT_NEAR(t[i].pixel - t[i - 1].pixel, t[1].pixel - t[0].pixel, 0.11);
        }
      }
      const double tol = step * 1e-6;
      EXPECT_LE(t.front().value, lo + tol);
      EXPECT_GE(t.back().value, hi - tol);
    }
  }
}

TEST(SvgPlot, ShadedRangesAreClampedBands) {
  PlotSpec spec;
  spec.series.push_back(line("s", {0, 10}, {0, 1}));
  spec.shaded_x_ranges = {{4, 2}, {8, 50}, {kNaN, 3}, {-kInf, 1}, {20, 30}};
  const std::string svg = render_svg_plot(spec);
  EXPECT_EQ(check_xml(svg), "");
  const std::size_t start = svg.find("<g class=\"bands\"");
  ASSERT_NE(start, std::string::npos);
  const std::string bands = svg.substr(start, svg.find("</g>", start) - start);
  const auto rects = start_tags(bands, "rect");
  ASSERT_EQ(rects.size(), 3U);  // NaN and fully-outside bands dropped
  const auto tx = ticks(svg, "tick-x");
  EXPECT_NEAR(to_double(attr(rects[0], "x")), map_tick(tx, 2), 0.06);
  EXPECT_NEAR(to_double(attr(rects[0], "width")), map_tick(tx, 4) - map_tick(tx, 2), 0.11);
  EXPECT_NEAR(to_double(attr(rects[1], "x")) + to_double(attr(rects[1], "width")),
              map_tick(tx, tx.back().value), 0.11);
  EXPECT_NEAR(to_double(attr(rects[2], "x")), map_tick(tx, tx.front().value), 0.06);
}

TEST(SvgPlot, SeriesGetDistinctStyles) {
  PlotSpec spec;
  for (int i = 0; i < 10; ++i) {
    // fmt rather than "s" + std::to_string(i): GCC 12 -O2 flags the latter with a false -Wrestrict.
    spec.series.push_back(line(fmt::format("s{}", i), {0, 1}, {0, static_cast<double>(i)}));
  }
  const std::string svg = render_svg_plot(spec);
  std::set<std::string> styles;
  for (const std::string& tag : start_tags(svg, "g class=\"series\"")) {
    styles.insert(attr(tag, "stroke") + "/" + attr(tag, "stroke-dasharray"));
  }
  EXPECT_EQ(styles.size(), 10U);
}

TEST(SvgPlot, LongLegendLabelsAreTruncatedOnCodePoints) {
  PlotSpec spec;
  std::string label;
  for (int i = 0; i < 30; ++i) {
    label += "\xC3\xA9";  // é, two bytes
  }
  spec.series.push_back(line(label, {0, 1}, {0, 1}));
  const std::string svg = render_svg_plot(spec);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_NE(svg.find("<title>" + label + "</title>"), std::string::npos);
  std::string shortened;
  for (int i = 0; i < 18; ++i) {
    shortened += "\xC3\xA9";
  }
  EXPECT_NE(svg.find("</title>" + shortened + "\u2026</text>"), std::string::npos);
}

TEST(SvgPlot, MismatchedLengthsThrow) {
  PlotSpec spec;
  spec.series.push_back(line("bad", {0, 1, 2}, {0, 1}));
  EXPECT_THROW(render_svg_plot(spec), std::invalid_argument);
  EXPECT_THROW(render_svg_stack({spec}), std::invalid_argument);
}

TEST(SvgPlot, WriteSvgRoundTripsAndNamesPathOnFailure) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("svg_plot_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "plot.svg";
  const std::string svg = render_svg_plot(PlotSpec{});
  write_svg(file, svg);
  std::ifstream in(file, std::ios::binary);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, svg);
  std::filesystem::remove_all(dir);

  const std::filesystem::path bad = dir / "missing" / "plot.svg";
  try {
    write_svg(bad, svg);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::app
