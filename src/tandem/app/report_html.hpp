#pragma once

/// @file
/// A single self-contained HTML run report (inline CSS, no external resources; scripts only in
/// a section's trusted markup, e.g. the offline 3-D replay of app/offline_replay.hpp).

#include <filesystem>
#include <string>
#include <vector>

namespace tandem::app {

/// A report section: a heading, plain text and images below it.
struct ReportSection {
  std::string heading;
  /// Plain text (not HTML; it is escaped). Blank lines separate paragraphs, single newlines
  /// are kept as line breaks.
  std::string text;
  /// Image files relative to the report, e.g. "force.svg", shown in order as <img src=...>.
  std::vector<std::string> image_files;
  /// Markup placed as is after the images: written by tandem itself, never from input.
  std::string html = {};  // a default, so {heading, text, images} initialisers stay complete
};

/// One row of the metrics table.
struct Metric {
  std::string name;
  double value;      ///< shown with 6 significant digits; NaN/inf shown as "nan"/"inf"
  std::string unit;  ///< e.g. "N", "mm", "" for dimensionless
};

/// A self-contained report.html: title, a metrics table (name, value, unit), sections with
/// images (<img src=...>) and their trusted markup, plain CSS inline, no external resources.
///
/// All text is HTML-escaped. Image paths are percent-encoded except for '/' and unreserved
/// characters, so a name like "a b.svg" works and no path can become a URL with a scheme
/// ("http:", "javascript:", "data:"); the report thus loads nothing from the network.
/// The metrics table is omitted when metrics is empty.
std::string render_report_html(const std::string& title, const std::vector<Metric>& metrics,
                               const std::vector<ReportSection>& sections);

/// Writes render_report_html output to a file (overwriting it).
///
/// @throws std::runtime_error naming the path on I/O failure.
void write_report_html(const std::filesystem::path& path, const std::string& html);

}  // namespace tandem::app
