#include "tandem/core/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace tandem {

// ----------------------------------------------------------------------------- ConfigError

namespace {
std::string where(const std::string& file, int line) {
  return line >= 0 ? fmt::format("{}:{}", file, line + 1) : file;
}

/// Values quoted from a file may hold anything: the message stays one printable line (control
/// bytes escaped) of bounded length, so a corrupt file cannot flood or split the error output.
std::string one_line(const std::string& text, std::size_t max_chars = 4000) {
  std::string out;
  out.reserve(std::min(text.size(), max_chars) + 8);
  for (const char ch : text) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += ' ';
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += ch;
  }
  return out;
}
}  // namespace

ConfigError::ConfigError(std::string file, std::string key, std::string value, std::string allowed,
                         int line)
    : ConfigError(fmt::format("{}: key '{}': value '{}' is not allowed; expected {}",
                              where(file, line), one_line(key, 200), one_line(value, 200), allowed),
                  file, key, value, allowed) {}

ConfigError::ConfigError(std::string message, std::string file, std::string key, std::string value,
                         std::string allowed)
    : std::runtime_error(one_line(message)),
      file_(std::move(file)),
      key_(std::move(key)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

ConfigError ConfigError::file_problem(const std::string& file, const std::string& what, int line) {
  return ConfigError(fmt::format("{}: {}", where(file, line), what), file, "", "", "");
}

namespace {
/// Levenshtein distance, to suggest the key a typo meant.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

ConfigError ConfigError::unknown_key(const std::string& file, const std::string& key,
                                     const std::vector<std::string>& known, int line) {
  const std::string leaf =
      key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
  std::string best;
  std::size_t best_d = 3;  // suggest only close matches
  std::string list;
  for (const auto& k : known) {
    list += (list.empty() ? "" : ", ") + k;
    const std::size_t d = edit_distance(leaf, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  std::string msg = fmt::format("{}: unknown key '{}'", where(file, line), key);
  if (!best.empty()) msg += fmt::format("; did you mean '{}'?", best);
  if (!list.empty()) msg += fmt::format(" (keys allowed here: {})", list);
  return ConfigError(msg, file, key, "(unknown key)", list.empty() ? "no keys here" : list);
}

// ----------------------------------------------------------------------------------- Range

bool Range::contains(double x) const noexcept {
  if (!std::isfinite(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::interval() const {
  auto bound = [](double b) {
    return std::isinf(b) ? std::string(b < 0 ? "-inf" : "inf") : fmt::format("{:g}", b);
  };
  return fmt::format("{}{}, {}{}", lo_open || std::isinf(lo) ? "(" : "[", bound(lo), bound(hi),
                     hi_open || std::isinf(hi) ? ")" : "]");
}

std::string Range::describe() const { return "a finite number in " + interval(); }

// ------------------------------------------------------------------------------ ConfigNode

struct ConfigNode::Shared {
  std::string file;
  YAML::Node root;
  std::set<std::string> used;                             // key paths that were read
  std::map<std::string, std::vector<std::string>> asked;  // keys looked up, per map path
};

ConfigNode::ConfigNode(std::shared_ptr<Shared> shared, YAML::Node node, std::string path)
    : shared_(std::move(shared)), node_(std::move(node)), path_(std::move(path)) {}

namespace {
/// Largest configuration file read, bytes. yaml-cpp parses about 1 MB/s on an idle core and 3-4
/// times slower on this loaded machine, and a file is parsed twice (the structure check, then the
/// tree): the fuzz test found a 400 kB tool file taking 1.35 s and a 204 kB scenario 1.1 s, and
/// the loaders must answer within 1 s. The largest shipped file is 9 kB; 128 KiB leaves room
/// for task models of ~150 tasks.
constexpr std::size_t kMaxConfigBytes = 128 * 1024;

void check_size(std::size_t bytes, const std::string& name) {
  if (bytes > kMaxConfigBytes)
    throw ConfigError::file_problem(
        name, fmt::format("{} bytes; a configuration file may have at most {} (128 KiB)", bytes,
                          kMaxConfigBytes));
}
}  // namespace

ConfigNode ConfigNode::parse_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec) check_size(static_cast<std::size_t>(bytes), path.string());  // before reading it
  std::ifstream in(path);
  if (!in) throw ConfigError::file_problem(path.string(), "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_string(ss.str(), path.string());
}

namespace {

/// First pass over the parser's events: one document, and no aliases. An alias makes two keys
/// share one node (a change to one silently changes the other), a self-reference (`&a [*a]`)
/// makes the tree cyclic and a chain of them grows exponentially when walked; configuration
/// files have no use for any of it.
class StructureCheck : public YAML::EventHandler {
 public:
  explicit StructureCheck(std::string file) : file_(std::move(file)) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw ConfigError::file_problem(file_, "YAML aliases (*name) are not supported; write the value out",
                                    mark.line);
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  std::string file_;
};

void check_structure(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StructureCheck check(name);
  int documents = 0;
  while (parser.HandleNextDocument(check))
    if (++documents == 2)
      throw ConfigError::file_problem(name, "more than one YAML document ('---'); expected one map of keys");
}

/// Every map key is a plain scalar, once per map: `? [a]: 1` or a repeated key is an error
/// here, where the line is known (yaml-cpp keeps the first of repeated keys and drops the rest
/// silently; a non-scalar key cannot be named in a message).
void check_keys(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) {
        YAML::Emitter e;
        e << YAML::Flow << kv.first;
        throw ConfigError(file, path.empty() ? "(key)" : path + ".(key)", e.c_str(),
                          "a plain key name (a map key cannot be a list or a map)", kv.first.Mark().line);
      }
      const std::string& key = kv.first.Scalar();
      const std::string p = path.empty() ? key : path + "." + key;
      const auto [it, fresh] = seen.emplace(key, kv.first.Mark().line);
      if (!fresh)
        throw ConfigError(file, p, "(repeated key)",
                          fmt::format("each key once per map (first given on line {})", it->second + 1),
                          kv.first.Mark().line);
      check_keys(kv.second, file, p);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) check_keys(n[i], file, fmt::format("{}[{}]", path, i));
  }
}

}  // namespace

ConfigNode ConfigNode::parse_string(const std::string& text, const std::string& name) {
  check_size(text.size(), name);
  auto shared = std::make_shared<Shared>();
  shared->file = name;
  try {
    check_structure(text, name);
    shared->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError::file_problem(name, "invalid YAML: " + e.msg, e.mark.line);
  }
  check_keys(shared->root, name, "");
  if (shared->root.IsNull()) shared->root = YAML::Node(YAML::NodeType::Map);
  if (!shared->root.IsMap())
    throw ConfigError::file_problem(name, "the document must be a map of keys");
  YAML::Node root = shared->root;
  return ConfigNode(std::move(shared), root, "");
}

const std::string& ConfigNode::file() const noexcept { return shared_->file; }

int ConfigNode::line() const noexcept { return node_.Mark().line; }

std::string ConfigNode::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

void ConfigNode::mark_used(const std::string& path) const { shared_->used.insert(path); }

std::string ConfigNode::value_text(std::string_view key) const {
  YAML::Node n = node_;
  if (!key.empty()) {
    if (!node_.IsMap() || !node_[std::string(key)]) return "";
    n = node_[std::string(key)];
  }
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

void ConfigNode::fail(std::string_view key, const std::string& value,
                      const std::string& allowed) const {
  int ln = line();
  if (!key.empty() && node_.IsMap() && node_[std::string(key)])
    ln = node_[std::string(key)].Mark().line;
  throw ConfigError(file(), key.empty() ? path_ : child_path(key), value, allowed, ln);
}

void ConfigNode::note_asked(std::string_view key) const {
  auto& v = shared_->asked[path_];
  if (std::find(v.begin(), v.end(), key) == v.end()) v.emplace_back(key);
}

bool ConfigNode::has(std::string_view key) const {
  // A list or a scalar where a map of keys belongs is an error, not "the key is absent".
  if (!node_.IsMap() && !node_.IsNull()) fail("", value_text(), "a map of keys");
  note_asked(key);
  return node_.IsMap() && static_cast<bool>(node_[std::string(key)]);
}

std::optional<ConfigNode> ConfigNode::find(std::string_view key) const {
  if (!node_.IsMap()) fail("", value_text(), "a map of keys");
  note_asked(key);
  YAML::Node child = node_[std::string(key)];
  if (!child) return std::nullopt;
  const std::string p = child_path(key);
  mark_used(p);
  return ConfigNode(shared_, child, p);
}

ConfigNode ConfigNode::at(std::string_view key) const {
  auto c = find(key);
  if (!c) throw ConfigError(file(), child_path(key), "(missing)", "this key to be present", line());
  return *c;
}

std::size_t ConfigNode::size() const {
  if (!node_.IsSequence()) fail("", value_text(), "a list");
  return node_.size();
}

ConfigNode ConfigNode::operator[](std::size_t i) const {
  if (!node_.IsSequence()) fail("", value_text(), "a list");
  const std::string p = fmt::format("{}[{}]", path_, i);
  mark_used(p);
  return ConfigNode(shared_, node_[i], p);
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double ConfigNode::as_number(const Range& r) const {
  double v = 0.0;
  bool ok = node_.IsScalar();
  if (ok) {
    const std::string& s = node_.Scalar();
    // yaml-cpp accepts ".inf"/".nan"; our ranges decide about those below.
    try {
      v = node_.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
    if (ok && s.empty()) ok = false;
  }
  if (!ok) fail("", value_text(), "a number");
  if (!r.contains(v)) fail("", value_text(), r.describe());
  return v;
}

std::string ConfigNode::as_text() const {
  if (!node_.IsScalar()) fail("", value_text(), "a string");
  return node_.Scalar();
}

bool ConfigNode::as_bool() const {
  bool v = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, v))
    fail("", value_text(), "true or false");
  return v;
}

double ConfigNode::number(std::string_view key, const Range& r) const {
  return at(key).as_number(r);
}

double ConfigNode::number(std::string_view key, double def, const Range& r) const {
  auto c = find(key);
  return c ? c->as_number(r) : def;
}

int ConfigNode::integer(std::string_view key, int def, const Range& r) const {
  auto c = find(key);
  if (!c) return def;
  const double v = c->as_number(r);
  if (v != std::floor(v) || v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
    c->fail("", c->value_text(), "an integer in " + r.interval());
  return static_cast<int>(v);
}

bool ConfigNode::boolean(std::string_view key, bool def) const {
  auto c = find(key);
  return c ? c->as_bool() : def;
}

std::string ConfigNode::text(std::string_view key) const { return at(key).as_text(); }

std::string ConfigNode::text(std::string_view key, const std::string& def) const {
  auto c = find(key);
  return c ? c->as_text() : def;
}

std::string ConfigNode::choice(std::string_view key, const std::string& def,
                               const std::vector<std::string>& options) const {
  const std::string v = text(key, def);
  for (const auto& o : options)
    if (o == v) return v;
  std::string allowed = "one of";
  for (const auto& o : options) allowed += " '" + o + "'";
  fail(key, v, allowed);
}

std::vector<double> ConfigNode::numbers(std::string_view key, int expected_size,
                                        const Range& r) const {
  const ConfigNode c = at(key);
  const std::string want =
      expected_size >= 0 ? fmt::format("a list of {} numbers", expected_size) : "a list of numbers";
  if (!c.node_.IsSequence()) c.fail("", c.value_text(), want);
  if (expected_size >= 0 && c.node_.size() != static_cast<std::size_t>(expected_size))
    c.fail("", c.value_text(), want);
  std::vector<double> out;
  out.reserve(c.node_.size());
  for (std::size_t i = 0; i < c.node_.size(); ++i) out.push_back(c[i].as_number(r));
  return out;
}

Vec3 ConfigNode::vec3(std::string_view key, const Range& r) const {
  const auto v = numbers(key, 3, r);
  return {v[0], v[1], v[2]};
}

Vec3 ConfigNode::vec3(std::string_view key, const Vec3& def, const Range& r) const {
  return has(key) ? vec3(key, r) : def;
}

namespace {
constexpr double kDegToRad = M_PI / 180.0;
Range range_in_degrees(const Range& r) {
  return {r.lo / kDegToRad, r.hi / kDegToRad, r.lo_open, r.hi_open};
}
}  // namespace

bool ConfigNode::has_angle(std::string_view key) const {
  return has(key) || has(std::string(key) + "_deg");
}

std::optional<double> ConfigNode::find_angle(std::string_view key, const Range& r) const {
  const std::string deg = std::string(key) + "_deg";
  if (has(key) && has(deg))
    fail(deg, value_text(deg), fmt::format("either '{}' or '{}', not both", key, deg));
  if (has(key)) return number(key, r);
  if (has(deg)) return number(deg, range_in_degrees(r)) * kDegToRad;
  return std::nullopt;
}

double ConfigNode::angle(std::string_view key, const Range& r) const {
  auto v = find_angle(key, r);
  if (!v)
    throw ConfigError(file(), child_path(key), "(missing)",
                      fmt::format("'{}' (rad) or '{}_deg' (degrees)", key, key), line());
  return *v;
}

std::vector<double> ConfigNode::angles(std::string_view key, int expected_size,
                                       const Range& r) const {
  const std::string deg = std::string(key) + "_deg";
  if (has(key) && has(deg))
    fail(deg, value_text(deg), fmt::format("either '{}' or '{}', not both", key, deg));
  if (has(deg)) {
    auto v = numbers(deg, expected_size, range_in_degrees(r));
    for (double& x : v) x *= kDegToRad;
    return v;
  }
  if (!has(key))
    throw ConfigError(file(), child_path(key), "(missing)",
                      fmt::format("'{}' (rad) or '{}' (degrees)", key, deg), line());
  return numbers(key, expected_size, r);
}

namespace {
void find_unknown(const YAML::Node& n, const std::string& path, const std::set<std::string>& used,
                  std::string& bad_path, int& bad_line, std::string& bad_parent) {
  if (!bad_path.empty()) return;
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      const std::string p = path.empty() ? key : path + "." + key;
      if (!used.count(p)) {
        bad_path = p;
        bad_line = kv.first.Mark().line;
        bad_parent = path;
        return;
      }
      find_unknown(kv.second, p, used, bad_path, bad_line, bad_parent);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = fmt::format("{}[{}]", path, i);
      if (used.count(p)) find_unknown(n[i], p, used, bad_path, bad_line, bad_parent);
    }
  }
}
}  // namespace

void ConfigNode::check_no_unknown_keys() const {
  std::string bad, parent;
  int ln = -1;
  find_unknown(node_, path_, shared_->used, bad, ln, parent);
  if (!bad.empty()) {
    const auto it = shared_->asked.find(parent);
    throw ConfigError::unknown_key(
        file(), bad, it == shared_->asked.end() ? std::vector<std::string>{} : it->second, ln);
  }
}

// ------------------------------------------------------------------------ parameter visitors

void ParamReader::operator()(const char* key, double& v, const Range& r, const char*) {
  v = node_.number(key, v, r);
}
void ParamReader::operator()(const char* key, int& v, const Range& r, const char*) {
  v = node_.integer(key, v, r);
}
void ParamReader::operator()(const char* key, bool& v) { v = node_.boolean(key, v); }
void ParamReader::operator()(const char* key, std::string& v,
                             const std::vector<std::string>& options) {
  v = options.empty() ? node_.text(key, v) : node_.choice(key, v, options);
}
void ParamReader::operator()(const char* key, Vec3& v, const Range& r, const char*) {
  if (node_.has(key)) v = node_.vec3(key, r);
}
void ParamReader::operator()(const char* key, Vec6& v, const Range& r, const char*) {
  if (node_.has(key)) {
    const auto x = node_.numbers(key, 6, r);
    for (int i = 0; i < 6; ++i) v[i] = x[static_cast<std::size_t>(i)];
  }
}

namespace {
template <typename Derived>
void check_vector(const std::string& origin, const std::string& key,
                  const Eigen::MatrixBase<Derived>& v, const Range& r) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!r.contains(v[i])) {
      std::ostringstream ss;
      ss << v.transpose();
      throw ConfigError(origin, fmt::format("{}[{}]", key, i), ss.str(), r.describe());
    }
}
}  // namespace

void ParamValidator::operator()(const char* key, const double& v, const Range& r, const char*) {
  if (!r.contains(v))
    throw ConfigError(origin_, prefix_ + key, fmt::format("{:g}", v), r.describe());
}
void ParamValidator::operator()(const char* key, const int& v, const Range& r, const char*) {
  if (!r.contains(v)) throw ConfigError(origin_, prefix_ + key, std::to_string(v), r.describe());
}
void ParamValidator::operator()(const char* key, const std::string& v,
                                const std::vector<std::string>& options) {
  if (options.empty()) return;
  for (const auto& o : options)
    if (o == v) return;
  std::string allowed = "one of";
  for (const auto& o : options) allowed += " '" + o + "'";
  throw ConfigError(origin_, prefix_ + key, v, allowed);
}
void ParamValidator::operator()(const char* key, const Vec3& v, const Range& r, const char*) {
  check_vector(origin_, prefix_ + key, v, r);
}
void ParamValidator::operator()(const char* key, const Vec6& v, const Range& r, const char*) {
  check_vector(origin_, prefix_ + key, v, r);
}

void ParamWriter::operator()(const char* key, const Vec3& v, const Range&, const char*) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) seq.push_back(v[i]);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  out_[key] = seq;
}
void ParamWriter::operator()(const char* key, const Vec6& v, const Range&, const char*) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (int i = 0; i < 6; ++i) seq.push_back(v[i]);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  out_[key] = seq;
}

}  // namespace tandem
