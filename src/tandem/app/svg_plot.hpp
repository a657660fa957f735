#pragma once

/// @file
/// Dependency-free SVG line plots for run reports.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tandem::app {

/// One line of a plot. x and y must have the same length.
///
/// Points where x or y is NaN or infinite are skipped and break the line.
struct Series {
  std::string label;      ///< legend text
  std::vector<double> x;  ///< abscissae, ideally non-decreasing (e.g. time)
  std::vector<double> y;  ///< ordinates, same length as x
};

/// A 2-D line plot: a title, axis labels with units, and series drawn in distinct colours.
struct PlotSpec {
  std::string title;    ///< drawn above the plot
  std::string x_label;  ///< include the unit, e.g. "time [s]"
  std::string y_label;  ///< include the unit, e.g. "force [N]"
  std::vector<Series> series;
  /// Optional vertical bands (e.g. "grasped" intervals), drawn light grey behind the data.
  /// Bounds may be given in either order; ±inf extends to the plot edge, NaN bands are ignored.
  std::vector<std::pair<double, double>> shaded_x_ranges;
};

/// SVG text of the plot (800x360 px): axes with "nice" tick values (1-2-5 steps), grid,
/// legend, title.
///
/// The axes span all finite points of all series, widened to whole tick steps; a degenerate
/// range (no data, one value) is padded so the plot stays valid. Each series is decimated to
/// at most four points (first, min, max, last) per pixel column of consecutive points, so
/// peaks survive and 1e6-point series stay a few tens of kB. All text is XML-escaped.
/// Series colours follow the Okabe–Ito palette; beyond eight series lines are also dashed.
///
/// @throws std::invalid_argument if a series has x and y of different lengths.
std::string render_svg_plot(const PlotSpec& spec);

/// Several plots stacked vertically in one SVG, sharing nothing but the file.
///
/// @throws std::invalid_argument as render_svg_plot.
std::string render_svg_stack(const std::vector<PlotSpec>& plots);

/// One box of a box plot: a label (e.g. "mode 1") and its sample.
struct BoxGroup {
  std::string label;
  std::vector<double> values;  ///< non-finite values are ignored
};

/// A box plot (Tukey): box from the first to the third quartile, median line, whiskers to the
/// most extreme values within 1.5 IQR of the box, dots for the values beyond.
struct BoxPlotSpec {
  std::string title;
  std::string y_label;  ///< include the unit
  std::vector<BoxGroup> groups;
};

/// Box plots stacked vertically (800x360 px each), on the axes of render_svg_plot.
std::string render_svg_boxplots(const std::vector<BoxPlotSpec>& plots);

/// Writes render_svg_plot/render_svg_stack output to a file (overwriting it).
///
/// @throws std::runtime_error naming the path on I/O failure.
void write_svg(const std::filesystem::path& path, const std::string& svg);

}  // namespace tandem::app
