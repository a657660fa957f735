#include "tandem/model/data_paths.hpp"

#include <algorithm>
#include <cstdlib>

#include "tandem/core/config.hpp"

namespace tandem::model {

namespace fs = std::filesystem;

fs::path data_dir() {
  if (const char* env = std::getenv("TANDEM_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return TANDEM_DATA_DIR;
}

namespace {
std::vector<std::string> list_stems(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto ext = e.path().extension();
    if (ext == ".yaml" || ext == ".urdf") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// exists() that answers "no" instead of throwing: a name from a file may be anything (a name
/// longer than the system allows threw std::filesystem::filesystem_error, found by the fuzz test).
bool file_exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) && !ec;
}

fs::path find_in(const std::string& name_or_path, const fs::path& dir, const char* what) {
  if (name_or_path.find('/') != std::string::npos || file_exists(name_or_path)) {
    if (!file_exists(name_or_path))
      throw ConfigError(name_or_path, what, name_or_path, "an existing file");
    return name_or_path;
  }
  for (const char* ext : {".yaml", ".urdf"}) {
    const fs::path p = dir / (name_or_path + ext);
    if (file_exists(p)) return p;
  }
  std::string known;
  for (const auto& s : list_stems(dir)) known += (known.empty() ? "" : ", ") + s;
  throw ConfigError(dir.string(), what, name_or_path, "one of: " + known + " (or a file path)");
}
}  // namespace

fs::path find_robot_file(const std::string& n) {
  return find_in(n, data_dir() / "models/robots", "robot");
}
fs::path find_tool_file(const std::string& n) {
  return find_in(n, data_dir() / "models/tools", "tool");
}
std::vector<std::string> list_robots() { return list_stems(data_dir() / "models/robots"); }
std::vector<std::string> list_tools() { return list_stems(data_dir() / "models/tools"); }

}  // namespace tandem::model
