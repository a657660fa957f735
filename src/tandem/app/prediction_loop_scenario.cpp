#include "tandem/app/prediction_loop_scenario.hpp"

#include <algorithm>
#include <sstream>

#include <fmt/format.h>

namespace tandem::app {

const std::vector<std::string>& prediction_loop_configurations() {
  static const std::vector<std::string> names{"cbf", "cbf+prediction", "prediction"};
  return names;
}

std::vector<std::string> parse_configurations(const std::string& text, const std::string& what) {
  const auto& known = prediction_loop_configurations();
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (std::find(known.begin(), known.end(), item) == known.end() ||
        std::find(out.begin(), out.end(), item) != out.end())
      throw ConfigError(what, "configurations", text,
                        "a comma-separated list of cbf, cbf+prediction, prediction, each once");
    out.push_back(item);
  }
  if (out.empty())
    throw ConfigError(what, "configurations", text,
                      "at least one of cbf, cbf+prediction, prediction");
  return out;
}

void read_prediction_loop_scenario(const ConfigNode& node, PredictionLoopScenario& s) {
  read_params(node, s);
  if (auto list = node.find("configurations")) {
    const char* allowed = "a non-empty list from cbf, cbf+prediction, prediction, each once";
    if (!list->is_sequence() || list->size() == 0) list->fail("", list->value_text(), allowed);
    const auto& known = prediction_loop_configurations();
    s.configurations.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      const ConfigNode m = (*list)[i];
      const std::string name = m.is_scalar() ? m.as_text() : "";
      if (std::find(known.begin(), known.end(), name) == known.end() ||
          std::find(s.configurations.begin(), s.configurations.end(), name) !=
              s.configurations.end())
        m.fail("", m.value_text(), allowed);
      s.configurations.push_back(name);
    }
  }
  if (auto person = node.find("person")) {
    if (auto list = person->find("objects")) {
      const char* shape = "a list of [x, y, z] positions on the table (m, robot frame)";
      if (!list->is_sequence()) list->fail("", list->value_text(), shape);
      s.person.objects.clear();
      for (std::size_t i = 0; i < list->size(); ++i) {
        const ConfigNode o = (*list)[i];
        if (!o.is_sequence() || o.size() != 3) o.fail("", o.value_text(), shape);
        Vec3 x;
        for (std::size_t j = 0; j < 3; ++j)
          x[static_cast<int>(j)] = o[j].as_number(Range::closed(-5.0, 5.0));
        s.person.objects.push_back(x);
      }
    }
    if (auto list = person->find("script")) {
      const std::string allowed = fmt::format("a list of -1 (the tool) or object indices 0..{}",
                                              static_cast<int>(s.person.objects.size()) - 1);
      if (!list->is_sequence()) list->fail("", list->value_text(), allowed);
      s.person.script.clear();
      for (std::size_t i = 0; i < list->size(); ++i) {
        const ConfigNode k = (*list)[i];
        const double v = k.is_scalar() ? k.as_number() : -2.0;
        if (v != static_cast<int>(v) || v < -1 || v >= static_cast<double>(s.person.objects.size()))
          k.fail("", k.value_text(), allowed);
        s.person.script.push_back(static_cast<int>(v));
      }
    }
    if (s.person.objects.empty() && s.person.tool_probability < 1.0)
      person->fail("objects", person->value_text("objects"),
                   "at least one object, or tool_probability = 1");
  }
  if (s.tuned_people > s.people)
    node.fail("tuned_people", node.value_text("tuned_people"),
              fmt::format("at most people ({})", s.people));
  if (s.person.rest_max < s.person.rest_min || s.person.dwell_max < s.person.dwell_min)
    node.fail("person", node.value_text("person"),
              "rest_min <= rest_max and dwell_min <= dwell_max");
}

YAML::Node prediction_loop_to_yaml(const PredictionLoopScenario& s) {
  YAML::Node n = params_to_yaml(s);
  YAML::Node configs(YAML::NodeType::Sequence);
  for (const auto& c : s.configurations) configs.push_back(c);
  configs.SetStyle(YAML::EmitterStyle::Flow);
  n["configurations"] = configs;
  YAML::Node objects(YAML::NodeType::Sequence);
  for (const Vec3& o : s.person.objects) {
    YAML::Node p(YAML::NodeType::Sequence);
    p.push_back(o.x());
    p.push_back(o.y());
    p.push_back(o.z());
    p.SetStyle(YAML::EmitterStyle::Flow);
    objects.push_back(p);
  }
  n["person"]["objects"] = objects;
  YAML::Node script(YAML::NodeType::Sequence);
  for (int k : s.person.script) script.push_back(k);
  script.SetStyle(YAML::EmitterStyle::Flow);
  n["person"]["script"] = script;
  return n;
}

}  // namespace tandem::app
