#pragma once
/// What the live server's HTTP side may serve: a request target mapped to a file under the web
/// root (`/`, `/index.html`, `/js/x.js`), under the served run folder (`/run/<file>`) or under a
/// vendored npm package (`/vendor/three/<path>`), or nothing (the server answers 404). Refused: a target not starting with `/`, `..` or `.`
/// segments (also percent-encoded, `%2e%2e`, `%2f`, `%5c`), a backslash, a NUL, a malformed
/// escape, any symlink on the way from the root to the file, a file whose canonical path leaves
/// the root, and anything that is not a regular file.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tandem::app {

struct StaticRoots {
  std::filesystem::path web;  ///< served at `/` (empty: none)
  std::filesystem::path run;  ///< served at `/run/` (empty: none)
  /// Served at `/vendor/<name>/` (docs/live-view.md: three, uplot from build/npm).
  std::vector<std::pair<std::string, std::filesystem::path>> vendor;
};

/// The file a GET of `target` (the request line's target, query allowed) serves, or nullopt.
std::optional<std::filesystem::path> resolve_static_path(std::string_view target,
                                                         const StaticRoots& roots);

/// Percent-decodes a URL path; nullopt for a malformed escape or a decoded NUL.
std::optional<std::string> percent_decode(std::string_view s);

/// What our server serves (docs/live-view.md): TANDEM_DATA_DIR's web/ at `/`, the build's npm
/// packages three and uplot at `/vendor/` ($TANDEM_NPM_DIR overrides where), `run_folder` at
/// `/run/` (empty: none).
StaticRoots default_static_roots(const std::filesystem::path& run_folder = {});

/// The Content-Type of a served file by its extension (.html .js .mjs .css .json .svg .png .csv
/// .mcap; anything else application/octet-stream).
std::string content_type_of(const std::filesystem::path& file);

}  // namespace tandem::app
