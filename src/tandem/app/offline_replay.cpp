#include "tandem/app/offline_replay.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/run_folder.hpp"
#include "tandem/runtime/mcap_reader.hpp"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("offline replay: cannot read '{}'", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

/// An ES module split into its body and its single-statement `import { ... } from '...';` and
/// `export { ... } [from '...'];` statements (the form three's Rollup builds use).
struct EsModule {
  std::string body;
  struct Import {
    std::string from;
    std::vector<std::string> names;
  };
  std::vector<Import> imports;
  std::vector<std::string> exports;  ///< local names exported (re-exports are left out)
};

EsModule parse_module(const std::string& text, const fs::path& file) {
  EsModule m;
  std::istringstream in(text);
  std::string line, statement;
  bool in_statement = false;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("offline replay: '{}': {}", file.string(), why));
  };
  auto finish = [&]() {
    const auto open = statement.find('{'), close = statement.find('}');
    if (open == std::string::npos || close == std::string::npos || close < open)
      fail("an import/export statement without { names }");
    std::vector<std::string> names;
    std::istringstream list(statement.substr(open + 1, close - open - 1));
    for (std::string name; std::getline(list, name, ',');)
      if (const std::string n = trim(name); !n.empty()) {
        if (n.find(' ') != std::string::npos) fail("an aliased name ('" + n + "')");
        names.push_back(n);
      }
    const std::string rest = trim(statement.substr(close + 1));
    std::string from;
    if (rest.rfind("from", 0) == 0) {
      const auto q0 = rest.find_first_of("'\""), q1 = rest.find_last_of("'\"");
      if (q0 == std::string::npos || q1 <= q0) fail("a malformed 'from'");
      from = rest.substr(q0 + 1, q1 - q0 - 1);
    } else if (rest != ";") {
      fail("an import/export statement not of the form { names } [from '...'];");
    }
    if (statement.rfind("import", 0) == 0) {
      if (from.empty()) fail("an import without 'from'");
      m.imports.push_back({from, names});
    } else if (from.empty()) {
      m.exports.insert(m.exports.end(), names.begin(), names.end());
    }  // else a re-export: its names come with the module it re-exports
    statement.clear();
    in_statement = false;
  };
  while (std::getline(in, line)) {
    if (!in_statement && (line.rfind("import ", 0) == 0 || line.rfind("export ", 0) == 0)) {
      if (line.rfind("import {", 0) != 0 && line.rfind("export {", 0) != 0)
        fail("an import/export of another form: " + line.substr(0, 60));
      in_statement = true;
    }
    if (in_statement) {
      statement += line + "\n";
      const std::string t = trim(line);
      if (!t.empty() && t.back() == ';' && t.find('}') != std::string::npos) finish();
    } else {
      m.body += line + "\n";
    }
  }
  if (in_statement) fail("an unterminated import/export statement");
  return m;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// `function ({ a, b }) {` for a module's imports from one source (its only one here).
std::string parameters(const EsModule& m, const std::string& from, const fs::path& file) {
  std::vector<std::string> names;
  for (const auto& i : m.imports) {
    if (i.from != from)
      throw std::runtime_error(fmt::format("offline replay: '{}' imports from '{}', not '{}'",
                                           file.string(), i.from, from));
    names.insert(names.end(), i.names.begin(), i.names.end());
  }
  return names.empty() ? "()" : "({ " + join(names) + " })";
}

/// A coordinate or radius in m to 0.1 mm, trailing zeros dropped; null when not finite.
void append_number(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  out += s;
}

double number(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : NAN;
}

void append_point(std::string& out, const nlohmann::json& p) {
  if (!p.is_array() || p.size() != 3) throw std::runtime_error("offline replay: a point is not [x, y, z]");
  for (int k = 0; k < 3; ++k) {
    append_number(out, number(p[static_cast<std::size_t>(k)]), 4);
    out += ',';
  }
}

void append_capsules(std::string& out, const nlohmann::json& list) {
  out += '[';
  for (const auto& c : list) {
    append_point(out, c.at("a"));
    append_point(out, c.at("b"));
    append_number(out, number(c.at("radius")), 4);
    out += ',';
  }
  if (out.back() == ',') out.pop_back();
  out += ']';
}

std::string names_of(const nlohmann::json& list) {
  nlohmann::json names = nlohmann::json::array();
  for (const auto& c : list) names.push_back(c.value("name", ""));
  return names.dump();
}

}  // namespace

std::string classic_three_script(const fs::path& three_dir) {
  const fs::path core_file = three_dir / "build/three.core.js";
  const fs::path module_file = three_dir / "build/three.module.js";
  const fs::path orbit_file = three_dir / "examples/jsm/controls/OrbitControls.js";
  const EsModule core = parse_module(read_file(core_file), core_file);
  const EsModule main = parse_module(read_file(module_file), module_file);
  const EsModule orbit = parse_module(read_file(orbit_file), orbit_file);
  if (!core.imports.empty())
    throw std::runtime_error(fmt::format("offline replay: '{}' imports", core_file.string()));
  std::string out =
      "/* three.js (MIT, Copyright 2010-2026 Three.js Authors: build/three.core.js,\n"
      "   build/three.module.js, examples/jsm/controls/OrbitControls.js) as one classic script\n"
      "   for file:// (written by tandem: each module in its own scope, imports passed in). */\n"
      "var THREE = (function () {\n'use strict';\nconst core = (function () {\n";
  out += core.body;
  out += "return { " + join(core.exports) + " };\n})();\n";
  out += "const main = (function " + parameters(main, "./three.core.js", module_file) + " {\n";
  out += main.body;
  out += "return { " + join(main.exports) + " };\n})(core);\n";
  out += "const three = Object.assign({}, core, main);\n";
  out += "(function " + parameters(orbit, "three", orbit_file) + " {\n";
  out += orbit.body;
  out += "three.OrbitControls = OrbitControls;\n})(three);\nreturn three;\n})();\n";
  return out;
}

std::string replay_data_script(const std::vector<std::string>& messages) {
  std::string frames;
  std::string robot_names = "[]", people_names = "[]";
  double ds = NAN;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const nlohmann::json m = nlohmann::json::parse(messages[i]);
    if (!m.is_object() || !m.contains("robot") || !m.contains("people"))
      throw std::runtime_error(
          fmt::format("offline replay: /capsules message {} has no robot and people", i));
    const auto& people = m.at("people");
    if (i == 0) {
      robot_names = names_of(m.at("robot"));
      people_names = "[";
      for (const auto& p : people) people_names += names_of(p) + ",";
      if (people_names.back() == ',') people_names.pop_back();
      people_names += "]";
      ds = number(m.value("d_s", nlohmann::json()));
    }
    frames += i == 0 ? "\n[" : ",\n[";
    append_number(frames, number(m.value("t", nlohmann::json())), 3);
    frames += ',';
    append_capsules(frames, m.at("robot"));
    frames += ",[";
    for (const auto& p : people) {
      append_capsules(frames, p);
      frames += ',';
    }
    if (frames.back() == ',') frames.pop_back();
    frames += "],[";
    for (const auto& p : people)
      for (const auto& c : p) frames += c.value("valid", true) ? "1," : "0,";
    if (frames.back() == ',') frames.pop_back();
    frames += "],[";
    const auto cl = m.value("closest", nlohmann::json());
    if (cl.is_object() && cl.contains("robot") && cl.contains("person")) {
      append_point(frames, cl.at("robot"));
      append_point(frames, cl.at("person"));
      append_number(frames, number(cl.value("distance", nlohmann::json())), 5);
    }
    frames += "]]";
  }
  std::string out = "// The run's /capsules frames for report.html's 3-D replay (written by tandem).\n";
  out += "window.TANDEM_REPLAY = {\"d_s\":";
  append_number(out, ds, 4);
  out += ",\"robot\":" + robot_names + ",\"people\":" + people_names + ",\"frames\":[" + frames + "]};\n";
  return out;
}

std::vector<std::string> capsules_messages(const fs::path& mcap_file) {
  const runtime::McapReader reader(mcap_file);
  const runtime::LogChannel* channel = reader.find_channel("/capsules");
  std::vector<std::string> out;
  if (!channel) return out;
  const std::uint16_t id = channel->id;
  reader.read_messages(0, std::numeric_limits<std::uint64_t>::max(),
                       [&](const runtime::LogMessage& m) {
                         if (m.channel == id) out.push_back(m.data);
                         return true;
                       });
  return out;
}

std::string write_offline_replay(const fs::path& folder, const std::vector<std::string>& messages,
                                 const OfflineReplaySources& sources) {
  if (messages.empty()) return "";
  const fs::path dir = folder / "replay";
  fs::create_directories(dir);
  write_text_file(dir / "three.js", classic_three_script(sources.three));
  write_text_file(dir / "scene3d.js", read_file(sources.web / "scene3d.js"));
  write_text_file(dir / "report_replay.js", read_file(sources.web / "report_replay.js"));
  write_text_file(dir / "data.js", replay_data_script(messages));
  return R"(<div class="tandem-replay" id="tandem-replay">
<div class="replay-view"></div>
<div class="replay-bar"><button type="button" class="replay-play">Pause</button>
<input class="replay-seek" type="range" min="0" max="0" value="0" step="1" aria-label="time">
<span class="replay-time"></span></div>
</div>
<style>
.tandem-replay { margin: 1em 0; }
.replay-view { position: relative; height: 460px; background: #11151c; border-radius: 6px; overflow: hidden; }
.replay-bar { display: flex; gap: 0.8em; align-items: center; margin-top: 0.5em; }
.replay-seek { flex: 1; }
.replay-time { font-family: ui-monospace, monospace; font-size: 0.85em; min-width: 16em; }
</style>
<script src="replay/three.js"></script>
<script src="replay/scene3d.js"></script>
<script src="replay/data.js"></script>
<script src="replay/report_replay.js"></script>
)";
}

}  // namespace tandem::app
