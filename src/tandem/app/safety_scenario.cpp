#include "tandem/app/safety_scenario.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace tandem::app {

void read_safety_scenario(const ConfigNode& node, SafetyScenario& s) {
  read_params(node, s);
  if (auto list = node.find("methods")) {
    const std::vector<std::string> known = {"cbf", "ssm", "potential_field", "none"};
    if (!list->is_sequence() || list->size() == 0) list->fail("", list->value_text(), "a list of methods from cbf, ssm, potential_field, none");
    s.methods.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      const ConfigNode m = (*list)[i];
      const std::string name = m.is_scalar() ? m.as_text() : "";
      if (std::find(known.begin(), known.end(), name) == known.end() ||
          std::find(s.methods.begin(), s.methods.end(), name) != s.methods.end())
        m.fail("", m.value_text(), "one of cbf, ssm, potential_field, none, each once");
      s.methods.push_back(name);
    }
  }
  s.occlusions.clear();
  if (auto list = node.find("occlusions")) {
    const char* shape =
        "a list of {camera: 0, 1 or -1 (both), begin: s, end: s, joints: [names] (optional)}";
    if (!list->is_sequence()) list->fail("", list->value_text(), shape);
    for (std::size_t i = 0; i < list->size(); ++i) {
      const ConfigNode k = (*list)[i];
      if (!k.is_map()) k.fail("", k.value_text(), shape);
      CameraOcclusion o;
      o.camera = k.integer("camera", 0, Range::closed(-1, 1));
      o.begin = k.number("begin", Range::non_negative());
      o.end = k.number("end", Range::non_negative());
      if (!(o.end > o.begin)) k.fail("end", k.value_text("end"), fmt::format("a time after begin ({:g} s)", o.begin));
      if (auto joints = k.find("joints")) {
        std::string names;
        for (const auto n : model::kSkeletonJointNames) names += (names.empty() ? "" : ", ") + std::string(n);
        const std::string allowed = "a non-empty list of joint names from: " + names;
        if (!joints->is_sequence() || joints->size() == 0) joints->fail("", joints->value_text(), allowed);
        for (std::size_t j = 0; j < joints->size(); ++j) {
          const ConfigNode jn = (*joints)[j];
          const std::string name = jn.is_scalar() ? jn.as_text() : "";
          const auto it = std::find(model::kSkeletonJointNames.begin(), model::kSkeletonJointNames.end(), name);
          if (it == model::kSkeletonJointNames.end()) jn.fail("", jn.value_text(), allowed);
          o.joints.push_back(static_cast<int>(it - model::kSkeletonJointNames.begin()));
        }
      }
      s.occlusions.push_back(o);
    }
  }
  if (!(s.governor_stop > s.governor_start))
    node.fail("governor_stop", node.value_text("governor_stop"), fmt::format("more than governor_start ({:g} m)", s.governor_start));
}

YAML::Node safety_to_yaml(const SafetyScenario& s) {
  YAML::Node n = params_to_yaml(s);
  YAML::Node methods(YAML::NodeType::Sequence);
  for (const auto& m : s.methods) methods.push_back(m);
  methods.SetStyle(YAML::EmitterStyle::Flow);
  n["methods"] = methods;
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& o : s.occlusions) {
    YAML::Node k(YAML::NodeType::Map);
    k["camera"] = o.camera;
    k["begin"] = o.begin;
    k["end"] = o.end;
    if (!o.joints.empty()) {
      YAML::Node joints(YAML::NodeType::Sequence);
      for (int j : o.joints) joints.push_back(std::string(model::kSkeletonJointNames[static_cast<std::size_t>(j)]));
      k["joints"] = joints;
    }
    k.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(k);
  }
  n["occlusions"] = list;
  return n;
}

}  // namespace tandem::app
