#include "tandem/app/static_files.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>
#include <vector>

#include "tandem/model/data_paths.hpp"

#ifndef TANDEM_NPM_DIR
#define TANDEM_NPM_DIR ""
#endif

namespace tandem::app {

namespace fs = std::filesystem;

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// `rel` (segments already checked) under `root`, if no step is a symlink, it stays inside the
/// canonical root and it is a regular file.
std::optional<fs::path> file_under(const fs::path& root, const std::vector<std::string>& rel) {
  std::error_code ec;
  const fs::path canonical_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path p = canonical_root;
  for (const std::string& segment : rel) {
    p /= segment;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (ec || st.type() == fs::file_type::not_found || fs::is_symlink(st)) return std::nullopt;
  }
  // The segment checks already keep `p` inside; the prefix check guards the rules themselves.
  const fs::path resolved = fs::weakly_canonical(p, ec);
  if (ec) return std::nullopt;
  const auto [root_end, unused] =
      std::mismatch(canonical_root.begin(), canonical_root.end(), resolved.begin(), resolved.end());
  if (root_end != canonical_root.end()) return std::nullopt;
  if (!fs::is_regular_file(fs::symlink_status(resolved, ec)) || ec) return std::nullopt;
  return resolved;
}

}  // namespace

std::optional<std::string> percent_decode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '%') {
      if (i + 2 >= s.size()) return std::nullopt;
      const int hi = hex_value(s[i + 1]), lo = hex_value(s[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    if (c == '\0') return std::nullopt;
    out.push_back(c);
  }
  return out;
}

std::optional<fs::path> resolve_static_path(std::string_view target, const StaticRoots& roots) {
  const std::size_t end = target.find_first_of("?#");
  const std::string_view raw = target.substr(0, end);
  if (raw.empty() || raw.front() != '/') return std::nullopt;  // absolute-form, `*`, relative
  const std::optional<std::string> decoded = percent_decode(raw);
  if (!decoded || decoded->find('\\') != std::string::npos) return std::nullopt;
  // Segments of the decoded path: an encoded `/` (%2f) splits like a plain one, so it cannot
  // hide a `..`; empty segments (`//`) are refused rather than collapsed.
  std::vector<std::string> segments;
  std::size_t start = 1;
  while (start <= decoded->size()) {
    const std::size_t slash = decoded->find('/', start);
    const std::size_t stop = slash == std::string::npos ? decoded->size() : slash;
    segments.emplace_back(decoded->substr(start, stop - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  if (segments.back().empty()) segments.back() = "index.html";  // `/` and `/dir/`
  for (const std::string& seg : segments)
    if (seg.empty() || seg == "." || seg == "..") return std::nullopt;
  if (segments.front() == "run") {
    if (roots.run.empty() || segments.size() < 2) return std::nullopt;
    segments.erase(segments.begin());
    return file_under(roots.run, segments);
  }
  if (segments.front() == "vendor") {
    if (segments.size() < 3) return std::nullopt;
    for (const auto& [name, dir] : roots.vendor)
      if (name == segments[1]) return file_under(dir, {segments.begin() + 2, segments.end()});
    return std::nullopt;
  }
  if (roots.web.empty()) return std::nullopt;
  return file_under(roots.web, segments);
}

StaticRoots default_static_roots(const fs::path& run_folder) {
  StaticRoots r;
  r.web = model::data_dir() / "web";
  r.run = run_folder;
  const char* env = std::getenv("TANDEM_NPM_DIR");
  const fs::path npm = env && *env ? fs::path(env) : fs::path(TANDEM_NPM_DIR);
  if (!npm.empty()) r.vendor = {{"three", npm / "three"}, {"uplot", npm / "uplot"}};
  return r;
}

std::string content_type_of(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".mcap") return "application/octet-stream";  // no registered type for MCAP
  return "application/octet-stream";
}

}  // namespace tandem::app
