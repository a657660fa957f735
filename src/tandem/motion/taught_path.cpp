#include "tandem/motion/taught_path.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "tandem/core/config.hpp"

namespace tandem::motion {

namespace {

/// Columns before the joints: t, position, quaternion (w first).
constexpr int kLeadColumns = 8;
constexpr const char* kLeadNames[kLeadColumns] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
constexpr double kUnitTolerance = 1e-6;

bool valid_sample(const PathSample& s, int dof) noexcept {
  if (s.q.size() != dof) return false;
  if (!std::isfinite(s.t) || !s.pose.position.allFinite() ||
      !s.pose.orientation.coeffs().allFinite() || !s.q.allFinite())
    return false;
  return std::abs(s.pose.orientation.norm() - 1.0) <= kUnitTolerance;
}

std::string column_name(int c, int dof) {
  if (c < kLeadColumns) return kLeadNames[c];
  if (c < kLeadColumns + dof) return fmt::format("q{}", c - kLeadColumns + 1);
  return "tool_on";
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

TaughtPath::TaughtPath(int dof) : dof_(dof) {
  if (dof < 1 || dof > kMaxJoints)
    throw std::invalid_argument(
        fmt::format("TaughtPath: dof {} is outside 1..{}", dof, kMaxJoints));
}

void TaughtPath::reserve(std::size_t n) { samples_.reserve(n); }

Status TaughtPath::append(const PathSample& s) noexcept {
  const int dof = dof_ > 0 ? dof_ : static_cast<int>(s.q.size());
  if (dof < 1 || dof > kMaxJoints || !valid_sample(s, dof)) return Status::invalid_input;
  if (!samples_.empty() && !(s.t > samples_.back().t)) return Status::invalid_input;
  try {
    samples_.push_back(s);  // allocates only beyond the reserved capacity
  } catch (const std::bad_alloc&) {
    return Status::fault;
  }
  dof_ = dof;
  return Status::ok;
}

double TaughtPath::duration() const noexcept {
  return samples_.size() < 2 ? 0.0 : samples_.back().t - samples_.front().t;
}

void TaughtPath::save(const std::filesystem::path& file) const {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (f == nullptr)
    throw std::runtime_error(
        fmt::format("TaughtPath::save: cannot open '{}' for writing", file.string()));
  std::string line;
  for (int c = 0; c < kLeadColumns + dof_ + 1; ++c) {
    if (c > 0) line += ',';
    line += column_name(c, dof_);
  }
  line += '\n';
  bool ok = std::fputs(line.c_str(), f) >= 0;
  char buf[32];
  const auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    line += buf;
    line += ',';
  };
  for (const PathSample& s : samples_) {
    line.clear();
    put(s.t);
    for (int i = 0; i < 3; ++i) put(s.pose.position[i]);
    put(s.pose.orientation.w());
    put(s.pose.orientation.x());
    put(s.pose.orientation.y());
    put(s.pose.orientation.z());
    for (int i = 0; i < dof_; ++i) put(s.q[i]);
    line += s.tool_on ? "1\n" : "0\n";
    ok = ok && std::fputs(line.c_str(), f) >= 0;
  }
  ok = (std::fclose(f) == 0) && ok;
  if (!ok)
    throw std::runtime_error(fmt::format("TaughtPath::save: writing '{}' failed", file.string()));
}

TaughtPath TaughtPath::load(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw ConfigError::file_problem(name, "cannot open the taught-path file");

  std::string text;
  int line_no = -1;  // 0-based, as ConfigError expects
  const auto next_line = [&]() -> bool {
    while (std::getline(in, text)) {
      ++line_no;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      if (!text.empty()) return true;  // blank lines (e.g. a trailing one) carry nothing
    }
    return false;
  };

  if (!next_line()) throw ConfigError::file_problem(name, "empty file: expected a CSV header");
  const auto header = split(text);
  const int dof = static_cast<int>(header.size()) - kLeadColumns - 1;
  if (dof < 1 || dof > kMaxJoints)
    throw ConfigError(name, "header", text,
                      fmt::format("t,x,y,z,qw,qx,qy,qz,q1..qn,tool_on with n in 1..{}", kMaxJoints),
                      line_no);
  for (int c = 0; c < static_cast<int>(header.size()); ++c) {
    if (header[static_cast<std::size_t>(c)] != column_name(c, dof))
      throw ConfigError(name, fmt::format("header column {}", c + 1),
                        std::string(header[static_cast<std::size_t>(c)]),
                        fmt::format("'{}'", column_name(c, dof)), line_no);
  }

  TaughtPath path(dof);
  const int columns = static_cast<int>(header.size());
  std::vector<double> v(static_cast<std::size_t>(columns));
  while (next_line()) {
    const auto fields = split(text);
    if (static_cast<int>(fields.size()) != columns)
      throw ConfigError(name, fmt::format("line {}", line_no + 1), text,
                        fmt::format("{} comma-separated fields, found {}", columns, fields.size()),
                        line_no);
    for (int c = 0; c < columns; ++c) {
      const std::string_view f = fields[static_cast<std::size_t>(c)];
      const std::string key = fmt::format("column {} ({})", c + 1, column_name(c, dof));
      double x = 0.0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), x);
      const bool parsed = ec == std::errc() && end == f.data() + f.size() && !f.empty();
      if (c == columns - 1) {
        if (!parsed || (x != 0.0 && x != 1.0))
          throw ConfigError(name, key, std::string(f), "0 or 1", line_no);
      } else if (!parsed || !std::isfinite(x)) {
        throw ConfigError(name, key, std::string(f), "a finite number", line_no);
      }
      v[static_cast<std::size_t>(c)] = x;
    }
    PathSample s;
    s.t = v[0];
    s.pose.position = Vec3(v[1], v[2], v[3]);
    s.pose.orientation = Quat(v[4], v[5], v[6], v[7]);
    s.q.resize(dof);
    for (int i = 0; i < dof; ++i) s.q[i] = v[static_cast<std::size_t>(kLeadColumns + i)];
    s.tool_on = v.back() == 1.0;
    if (!path.samples_.empty() && !(s.t > path.samples_.back().t))
      throw ConfigError(
          name, "column 1 (t)", std::string(fields[0]),
          fmt::format("a time after the previous row's {:.17g}", path.samples_.back().t), line_no);
    if (std::abs(s.pose.orientation.norm() - 1.0) > kUnitTolerance)
      throw ConfigError(name, "columns 5-8 (qw,qx,qy,qz)",
                        fmt::format("{},{},{},{}", fields[4], fields[5], fields[6], fields[7]),
                        "a unit quaternion", line_no);
    if (path.append(s) != Status::ok)
      throw ConfigError(name, fmt::format("line {}", line_no + 1), text, "a valid sample", line_no);
    path.lines_.push_back(line_no);
  }
  path.source_ = name;
  return path;
}

}  // namespace tandem::motion
