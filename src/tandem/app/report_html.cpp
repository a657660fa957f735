#include "tandem/app/markup_escape.hpp"
#include "tandem/app/report_html.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace tandem::app {
namespace {

constexpr std::string_view kCss = R"(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #222;
       max-width: 900px; margin: 2em auto; padding: 0 1em; line-height: 1.45; }
h1 { font-size: 1.6em; border-bottom: 2px solid #0072B2; padding-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 1.8em; }
table.metrics { border-collapse: collapse; margin: 1em 0; }
table.metrics th, table.metrics td { border: 1px solid #ccc; padding: 0.3em 0.8em; text-align: left; }
table.metrics th { background: #f0f0f0; }
table.metrics td.value { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #666; }
)";


std::string escaped(std::string_view text) {
  std::string out;
  append_escaped(out, text);
  return out;
}

/// Percent-encodes all but unreserved characters and '/', so the result is always a relative
/// URL path (':' is encoded, hence no scheme) and names with spaces or '#' still resolve.
std::string encode_relative_url(std::string_view path) {
  std::string out;
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    const bool keep = (u >= 'A' && u <= 'Z') || (u >= 'a' && u <= 'z') || (u >= '0' && u <= '9') ||
                      c == '-' || c == '.' || c == '_' || c == '~' || c == '/';
    if (keep) {
      out += c;
    } else {
      fmt::format_to(std::back_inserter(out), "%{:02X}", u);
    }
  }
  return out;
}

std::string format_value(double v) {
  if (std::isnan(v)) {
    return "nan";
  }
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  return fmt::format("{:.6g}", v);
}

bool is_blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

/// Plain text to <p> paragraphs: blank lines split paragraphs, single newlines become <br>.
void append_paragraphs(std::string& out, std::string_view text) {
  bool in_paragraph = false;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) {
      end = text.size();
    }
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
    }
    if (is_blank(line)) {
      if (in_paragraph) {
        out += "</p>\n";
        in_paragraph = false;
      }
    } else {
      out += in_paragraph ? "<br>\n" : "<p>";
      in_paragraph = true;
      append_escaped(out, line);
    }
    pos = end + 1;
  }
  if (in_paragraph) {
    out += "</p>\n";
  }
}

void write_file(std::string_view who, const std::filesystem::path& path, const std::string& text) {
  errno = 0;
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) {
    file.write(text.data(), static_cast<std::streamsize>(text.size()));
    file.close();
  }
  if (!file) {
    const std::string reason =
        errno != 0 ? std::generic_category().message(errno) : std::string("I/O error");
    throw std::runtime_error(fmt::format("{}: cannot write '{}': {}", who, path.string(), reason));
  }
}

}  // namespace

std::string render_report_html(const std::string& title, const std::vector<Metric>& metrics,
                               const std::vector<ReportSection>& sections) {
  std::string out;
  auto it = std::back_inserter(out);
  const std::string t = escaped(title);
  fmt::format_to(it,
                 "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                 "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                 "<title>{0}</title>\n<style>{1}</style>\n</head>\n<body>\n<h1>{0}</h1>\n",
                 t, kCss);

  if (!metrics.empty()) {
    out +=
        "<table class=\"metrics\">\n<thead><tr><th>Metric</th><th>Value</th><th>Unit</th>"
        "</tr></thead>\n<tbody>\n";
    for (const Metric& m : metrics) {
      fmt::format_to(it, "<tr><td>{}</td><td class=\"value\">{}</td><td>{}</td></tr>\n",
                     escaped(m.name), format_value(m.value), escaped(m.unit));
    }
    out += "</tbody>\n</table>\n";
  }

  for (const ReportSection& s : sections) {
    out += "<section>\n";
    fmt::format_to(it, "<h2>{}</h2>\n", escaped(s.heading));
    append_paragraphs(out, s.text);
    for (const std::string& image : s.image_files) {
      const std::string name = escaped(std::filesystem::path(image).filename().string());
      fmt::format_to(it,
                     "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
                     escaped(encode_relative_url(image)), name, name);
    }
    out += s.html;
    out += "</section>\n";
  }
  out += "</body>\n</html>\n";
  return out;
}

void write_report_html(const std::filesystem::path& path, const std::string& html) {
  write_file("write_report_html", path, html);
}

}  // namespace tandem::app
