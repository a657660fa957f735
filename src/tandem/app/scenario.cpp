#include "tandem/app/scenario.hpp"

#include <memory>

#include <fmt/format.h>

#include "tandem/model/data_paths.hpp"

namespace tandem::app {

namespace {
YAML::Node profile_to_yaml(const sim::PiecewiseLinear& p) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const auto& [t, v] : p.knots()) {
    YAML::Node k(YAML::NodeType::Sequence);
    k.push_back(t);
    k.push_back(v);
    k.SetStyle(YAML::EmitterStyle::Flow);
    seq.push_back(k);
  }
  return seq;
}
}  // namespace

namespace {

std::filesystem::path beside(const std::filesystem::path& scenario, const std::string& file) {
  std::filesystem::path f = file;
  return f.is_relative() ? scenario.parent_path() / f : f;
}

/// The cell's parts (cell_assembly_scenario.hpp): the task model, its one person and one robot
/// (the scenario's robot), the scripts, and the teaching and correction scenarios on that robot.
void load_cell_assembly_parts(const ConfigNode& root, const std::filesystem::path& path, Scenario& s) {
  CellAssemblyScenario& ca = s.cell_assembly;
  const ConfigNode node = root.at("cell_assembly");
  std::error_code no;
  const std::filesystem::path tasks = beside(path, ca.tasks);
  if (!std::filesystem::exists(tasks, no))
    node.fail("tasks", ca.tasks, "an existing task model file (relative to the scenario's folder)");
  s.task_model = scheduling::load_task_model(tasks);
  const scheduling::TaskModel& m = *s.task_model;
  int humans = 0, robots = 0;
  std::string robot_names;
  for (const auto& w : m.workers) {
    if (w.kind == scheduling::WorkerKind::human) ++humans;
    else ++robots, robot_names += (robot_names.empty() ? "" : ", ") + w.name;
  }
  if (humans != 1 || robots != 1)
    node.fail("tasks", ca.tasks, fmt::format("a task model with one person and one robot ({} has {} and {})", tasks.string(), humans, robots));
  const int robot = m.worker_index(s.robot);
  if (robot < 0 || m.workers[static_cast<std::size_t>(robot)].kind != scheduling::WorkerKind::robot)
    root.fail("robot", s.robot, fmt::format("a robot the task model {} lists: {}", tasks.string(), robot_names));
  std::vector<std::string> names;
  std::vector<char> person;
  const int human = robot == 0 ? 1 : 0;
  for (int i = 0; i < m.task_count(); ++i) {
    names.push_back(m.tasks[static_cast<std::size_t>(i)].name);
    person.push_back(m.can_do(i, human) ? 1 : 0);
  }
  read_cell_assembly_scripts(node, names, person, tasks.string(), ca);
  auto part = [&](const char* key, const std::string& file, const char* type) {
    const std::filesystem::path f = beside(path, file);
    if (!std::filesystem::exists(f, no))
      node.fail(key, file, "an existing scenario file (relative to the scenario's folder)");
    auto sub = std::make_shared<Scenario>(load_scenario(f));
    if (sub->type != type) node.fail(key, file, fmt::format("a scenario of type {} ({} is {})", type, f.string(), sub->type));
    if (sub->robot != s.robot)
      node.fail(key, file, fmt::format("a scenario on the cell's robot {} ({} is on {}, which the task model {} does not list)", s.robot, f.string(), sub->robot, tasks.string()));
    return std::shared_ptr<const Scenario>(sub);
  };
  ca.teaching_scenario = part("teaching", ca.teaching, "walkthrough");
  ca.correction_scenario = part("correction", ca.correction, "coaching");
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& path) {
  const ConfigNode root = ConfigNode::parse_file(path);
  Scenario s;
  s.source_file = path;
  s.name = root.text("name", path.stem().string());
  s.description = root.text("description", "");
  s.type = root.choice("type", s.type,
                       {"cartesian_tracking", "walkthrough", "tool_excitation", "guiding",
                        "scheduling", "coaching", "safety", "prediction_loop", "cell_assembly"});
  const bool walkthrough = s.type == "walkthrough";
  const bool excitation = s.type == "tool_excitation";
  const bool guiding = s.type == "guiding";
  const bool scheduling = s.type == "scheduling";
  const bool coaching = s.type == "coaching";
  const bool prediction_loop = s.type == "prediction_loop";
  const bool cell_assembly = s.type == "cell_assembly";
  // The loop and the cell have a safety section too.
  const bool safety = s.type == "safety" || prediction_loop || cell_assembly;
  if (walkthrough) s.robot = "ga2000";
  if (coaching) s.robot = "kuka_lwr4", s.tool = "laser_pointer";  // the thesis's ch. 4 setup
  if (safety) s.tool = "none";  // the thesis's UR5 of ch. 6 (a tool has no capsule yet)
  // A walk-through run lasts as long as its painting path, pause and playback take.
  if (!walkthrough && !excitation && !coaching && !cell_assembly) s.duration = root.number("duration", s.duration, Range::closed(0.1, 3600.0));
  s.robot = root.text("robot", s.robot);
  s.tool = root.text("tool", s.tool);
  s.controller_rate =
      root.number("controller_rate", s.controller_rate, Range::closed(10.0, 10000.0));
  s.record_rate = root.number("record_rate", s.record_rate, Range::closed(1.0, 10000.0));
  if (auto c = root.find("cell")) {
    read_params(*c, s.cell);
    if (auto r = c->find("runtime")) {
      read_params(*r, s.runtime);
      try {
        s.runtime.validate();
      } catch (const ConfigError& e) {  // reported at the key's line, as the range checks are
        const auto dot = e.key().find('.');
        const std::string section = e.key().substr(0, dot), key = e.key().substr(dot + 1);
        const std::optional<ConfigNode> sec = r->find(section);
        if (sec && sec->has(key)) sec->fail(key, sec->value_text(key), e.allowed());
        r->fail(section, r->value_text(section), key + ": " + e.allowed());
      }
    }
  }
  if (walkthrough) {
    read_params(root, s.walkthrough);
  } else if (excitation) {
    if (auto e = root.find("excitation")) read_params(*e, s.excitation);
    s.duration = s.excitation.duration;
  } else if (guiding) {
    if (auto g = root.find("guiding")) read_params(*g, s.guiding);
  } else if (scheduling) {
    if (auto g = root.find("scheduling")) read_params(*g, s.scheduling);
  } else if (safety) {
    if (auto c = root.find("safety")) read_safety_scenario(*c, s.safety);
    if (prediction_loop)
      if (auto c = root.find("prediction_loop"))
        read_prediction_loop_scenario(*c, s.prediction_loop);
    if (cell_assembly) {
      read_cell_assembly_scenario(root.at("cell_assembly"), s.cell_assembly);
      load_cell_assembly_parts(root, path, s);
    }
  } else if (coaching) {
    if (auto c = root.find("coaching")) read_coaching_scenario(*c, s.coaching);
    s.duration = coaching_duration(s.coaching);  // the path with its lead and tail
  } else if (auto t = root.find("trajectory")) {
    read_params(*t, s.trajectory);
  }
  if (auto op = root.find("operator")) {
    s.operator_enabled = op->boolean("enabled", true);
    s.operator_behaviour = sim::HandBehaviour::from_config(*op);
    if (op->has("push"))
      s.operator_push = sim::PiecewiseLinear3::from_config(*op, "push");
    else
      s.operator_push = sim::PiecewiseLinear3({{0.0, Vec3::Zero()}});
  } else {
    s.operator_push = sim::PiecewiseLinear3({{0.0, Vec3::Zero()}});
  }
  if (auto c = root.find("checks")) read_params(*c, s.checks);
  root.check_no_unknown_keys();

  // Cross-field checks, reported against the key that has to change.
  const double period = 1.0 / s.controller_rate;
  const double ratio = period / s.cell.physics_dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-6)
    root.fail("controller_rate", root.value_text("controller_rate"),
              "a rate whose period is a whole multiple of cell.physics_dt");
  if (s.record_rate > s.controller_rate)
    root.fail("record_rate", root.value_text("record_rate"), "at most controller_rate");
  if (!walkthrough && !excitation && !guiding && !scheduling && !coaching && !safety && s.trajectory.ramp_time * 2 > s.duration)
    root.fail("trajectory", root.value_text("trajectory"), "ramp_time at most half the duration");

  if (scheduling) {
    // The task model, validated now (a cycle, a task nobody can do, ... is an input error).
    if (s.scheduling.tasks.empty()) root.fail("scheduling", "(no tasks)", "scheduling.tasks: a task model file");
    std::filesystem::path f = s.scheduling.tasks;
    if (f.is_relative()) f = path.parent_path() / f;
    std::error_code no;  // a name that is not a path at all (e.g. too long) is simply not there
    if (!std::filesystem::exists(f, no))
      root.fail("scheduling.tasks", s.scheduling.tasks, "an existing task model file (relative to the scenario's folder)");
    s.task_model = scheduling::load_task_model(f);
    return s;  // no robot or tool in the cell: the line is simulated at task level
  }

  // The models, so a bad robot or tool name is an input error before anything runs. A
  // name that matches no file is reported against the scenario key; a bad model file
  // reports its own file and key.
  std::filesystem::path robot_file, tool_file;
  try {
    robot_file = model::find_robot_file(s.robot);
  } catch (const ConfigError& e) {
    root.fail("robot", s.robot, e.allowed());
  }
  if (s.tool != "none") {
    try {
      tool_file = model::find_tool_file(s.tool);
    } catch (const ConfigError& e) {
      root.fail("tool", s.tool, e.allowed() + " or 'none'");
    }
  }
  s.robot_description = model::load_robot(robot_file);
  if (!tool_file.empty()) s.tool_description = model::load_tool(tool_file);
  if ((walkthrough || excitation) && !s.tool_description)
    root.fail("tool", s.tool, "a tool: this scenario compensates or identifies the real tool");
  if (guiding && !s.operator_enabled) root.fail("operator", "(missing)", "an operator section: somebody has to guide the robot");
  if (guiding && !s.tool_description) root.fail("tool", s.tool, "a tool with a handle for the operator to grasp");
  if (coaching && !s.tool_description) root.fail("tool", s.tool, "a tool with a handle for the operator to grasp");
  if (coaching && !s.operator_behaviour.grasps.empty())
    root.fail("operator.grasps", root.value_text("operator"), "no grasps: a coaching scenario grasps at coaching.corrections");
  if (walkthrough && !s.operator_enabled) root.fail("operator", "(missing)", "an operator section: somebody has to guide the robot");
  return s;
}

YAML::Node Scenario::resolved() const {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = name;
  n["description"] = description;
  n["type"] = type;
  if (type != "scheduling") {  // a scheduling run has no robot model in the cell
    n["robot"] = robot;
    n["tool"] = tool;
  }
  n["controller_rate"] = controller_rate;
  n["record_rate"] = record_rate;
  n["cell"] = params_to_yaml(cell);
  n["cell"]["runtime"] = params_to_yaml(runtime);
  if (type == "walkthrough") {
    const YAML::Node w = params_to_yaml(walkthrough);
    for (const auto& kv : w) n[kv.first.as<std::string>()] = kv.second;
  } else if (type == "tool_excitation") {
    n["excitation"] = params_to_yaml(excitation);
  } else if (type == "guiding") {
    n["duration"] = duration;
    n["guiding"] = params_to_yaml(guiding);
  } else if (type == "scheduling") {
    n["scheduling"] = params_to_yaml(scheduling);
  } else if (type == "safety" || type == "prediction_loop" || type == "cell_assembly") {
    n["duration"] = duration;
    n["safety"] = safety_to_yaml(safety);
    if (type == "prediction_loop") n["prediction_loop"] = prediction_loop_to_yaml(prediction_loop);
    if (type == "cell_assembly") {
      std::vector<std::string> names;
      if (task_model)
        for (const auto& t : task_model->tasks) names.push_back(t.name);
      n["cell_assembly"] = cell_assembly_to_yaml(cell_assembly, names);
    }
  } else if (type == "coaching") {
    n["coaching"] = coaching_to_yaml(coaching);
  } else {
    n["duration"] = duration;
    n["trajectory"] = params_to_yaml(trajectory);
  }
  if (operator_enabled) {
    YAML::Node op(YAML::NodeType::Map);
    op["arm_stiffness"] = profile_to_yaml(operator_behaviour.arm_stiffness);
    op["arm_damping"] = profile_to_yaml(operator_behaviour.arm_damping);
    YAML::Node g(YAML::NodeType::Sequence);
    for (const auto& [a, b] : operator_behaviour.grasps) {
      YAML::Node k(YAML::NodeType::Sequence);
      k.push_back(a);
      k.push_back(b);
      k.SetStyle(YAML::EmitterStyle::Flow);
      g.push_back(k);
    }
    op["grasps"] = g;
    YAML::Node push(YAML::NodeType::Sequence);
    for (const auto& [t, v] : operator_push.knots()) {
      YAML::Node k(YAML::NodeType::Sequence);
      k.push_back(t);
      for (int i = 0; i < 3; ++i) k.push_back(v[i]);
      k.SetStyle(YAML::EmitterStyle::Flow);
      push.push_back(k);
    }
    op["push"] = push;
    n["operator"] = op;
  }
  n["checks"] = params_to_yaml(checks);
  return n;
}

}  // namespace tandem::app
