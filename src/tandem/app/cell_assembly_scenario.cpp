#include "tandem/app/cell_assembly_scenario.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace tandem::app {

namespace {

std::string station_names(const CellAssemblyScenario& s) {
  std::string out;
  for (const auto& [name, x] : s.stations) out += name + ", ";
  return out + "tool";
}

}  // namespace

void read_cell_assembly_scenario(const ConfigNode& node, CellAssemblyScenario& s) {
  read_params(node, s);
  s.teaching = node.text("teaching");
  s.correction = node.text("correction");
  s.tasks = node.text("tasks");
  if (auto list = node.find("methods")) {
    const char* allowed = "a non-empty list from static_plan, two_layer, each once";
    if (!list->is_sequence() || list->size() == 0) list->fail("", list->value_text(), allowed);
    s.methods.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      const ConfigNode m = (*list)[i];
      const std::string name = m.is_scalar() ? m.as_text() : "";
      if ((name != "static_plan" && name != "two_layer") ||
          std::find(s.methods.begin(), s.methods.end(), name) != s.methods.end())
        m.fail("", m.value_text(), allowed);
      s.methods.push_back(name);
    }
  }
  if (auto person = node.find("person")) read_params(*person, s.person);
  s.person.on_demand = true;
  s.person.script.clear();
  const std::optional<ConfigNode> stations = node.find("stations");
  const char* shape = "a map of station names to [x, y, z] points on the table (m, robot frame)";
  if (!stations || !stations->is_map() || stations->keys().empty())
    node.fail("stations", stations ? stations->value_text() : "(missing)", shape);
  for (const std::string& name : stations->keys()) {
    if (name == "tool") stations->fail(name, stations->value_text(name), "a name other than tool (the robot's gripper)");
    const Vec3 x = stations->vec3(name, Range::closed(-5.0, 5.0));
    s.stations.emplace_back(name, x);
  }
  s.person.objects.clear();
  for (const auto& [name, x] : s.stations) s.person.objects.push_back(x);
  if (s.person.rest_max < s.person.rest_min || s.person.dwell_max < s.person.dwell_min)
    node.fail("person", node.value_text("person"), "rest_min <= rest_max and dwell_min <= dwell_max");
}

void read_cell_assembly_scripts(const ConfigNode& node, const std::vector<std::string>& task_names,
                                const std::vector<char>& person_can_do, const std::string& tasks_file,
                                CellAssemblyScenario& s) {
  s.scripts.assign(task_names.size(), {});
  const std::optional<ConfigNode> scripts = node.find("scripts");
  if (!scripts || !scripts->is_map())
    node.fail("scripts", scripts ? scripts->value_text() : "(missing)",
              "a map of the person's tasks to lists of stations");
  std::string tasks_list;
  for (const auto& t : task_names) tasks_list += (tasks_list.empty() ? "" : ", ") + t;
  for (const std::string& task : scripts->keys()) {
    const auto it = std::find(task_names.begin(), task_names.end(), task);
    if (it == task_names.end())
      scripts->fail(task, scripts->value_text(task), fmt::format("a task of {}: {}", tasks_file, tasks_list));
    const ConfigNode list = scripts->at(task);
    const std::string allowed = "a non-empty list of stations: " + station_names(s);
    if (!list.is_sequence() || list.size() == 0) list.fail("", list.value_text(), allowed);
    std::vector<int>& out = s.scripts[static_cast<std::size_t>(it - task_names.begin())];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ConfigNode e = list[i];
      const std::string name = e.is_scalar() ? e.as_text() : "";
      int k = name == "tool" ? -1 : -2;
      for (std::size_t j = 0; j < s.stations.size(); ++j)
        if (s.stations[j].first == name) k = static_cast<int>(j);
      if (k == -2) e.fail("", e.value_text(), allowed);
      out.push_back(k);
    }
  }
  for (std::size_t i = 0; i < task_names.size(); ++i)
    if (person_can_do[i] && s.scripts[i].empty())
      scripts->fail(task_names[i], "(missing)",
                    fmt::format("a script for every task the person may do in {}", tasks_file));
}

YAML::Node cell_assembly_to_yaml(const CellAssemblyScenario& s,
                                 const std::vector<std::string>& task_names) {
  YAML::Node n = params_to_yaml(s);
  n["teaching"] = s.teaching;
  n["correction"] = s.correction;
  n["tasks"] = s.tasks;
  YAML::Node methods(YAML::NodeType::Sequence);
  for (const auto& m : s.methods) methods.push_back(m);
  methods.SetStyle(YAML::EmitterStyle::Flow);
  n["methods"] = methods;
  sim::LivePersonParams person = s.person;
  n["person"] = params_to_yaml(person);
  YAML::Node stations(YAML::NodeType::Map);
  for (const auto& [name, x] : s.stations) {
    YAML::Node p(YAML::NodeType::Sequence);
    p.push_back(x.x());
    p.push_back(x.y());
    p.push_back(x.z());
    p.SetStyle(YAML::EmitterStyle::Flow);
    stations[name] = p;
  }
  n["stations"] = stations;
  YAML::Node scripts(YAML::NodeType::Map);
  for (std::size_t i = 0; i < s.scripts.size() && i < task_names.size(); ++i) {
    if (s.scripts[i].empty()) continue;
    YAML::Node l(YAML::NodeType::Sequence);
    for (int k : s.scripts[i])
      l.push_back(k < 0 ? std::string("tool") : s.stations[static_cast<std::size_t>(k)].first);
    l.SetStyle(YAML::EmitterStyle::Flow);
    scripts[task_names[i]] = l;
  }
  n["scripts"] = scripts;
  return n;
}

}  // namespace tandem::app
