#include "tandem/model/robot_description.hpp"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "tandem/core/config.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/model/description_yaml.hpp"
#include "tandem/model/urdf_import.hpp"

namespace tandem::model {

// ------------------------------------------------------------------ shared readers

Pose read_pose(const ConfigNode& node) {
  Pose X;
  X.position = node.vec3("xyz", Vec3::Zero());
  if (node.has_angle("rpy")) {
    const auto rpy = node.angles("rpy", 3);
    X.orientation = Quat(rotation_from_rpy({rpy[0], rpy[1], rpy[2]}));
  }
  return X;
}

bool is_physical_inertia(const Mat3& I, double tolerance) {
  if (!I.allFinite() || (I - I.transpose()).norm() > 1e-12) return false;
  Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  const Vec3 e = es.eigenvalues();
  if (e.minCoeff() <= 0.0) return false;
  // Principal moments must satisfy the triangle inequality (a real mass distribution).
  return e[0] + e[1] >= e[2] - tolerance && e[0] + e[2] >= e[1] - tolerance &&
         e[1] + e[2] >= e[0] - tolerance;
}

Mat3 read_inertia(const ConfigNode& parent, std::string_view key) {
  const auto v = parent.numbers(key, 6);
  Mat3 I;
  I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  if (!is_physical_inertia(I))
    parent.fail(key, parent.value_text(key),
                "a physical inertia [ixx, iyy, izz, ixy, ixz, iyz] (positive definite, principal "
                "moments satisfying the triangle inequality)");
  return I;
}

Capsule read_capsule(const ConfigNode& node) {
  Capsule c;
  c.a = node.vec3("from");
  c.b = node.vec3("to");
  c.radius = node.number("radius", Range::non_negative());
  return c;
}

std::vector<std::string> read_strings(const ConfigNode& parent, std::string_view key) {
  std::vector<std::string> out;
  if (auto c = parent.find(key)) {
    if (!c->is_sequence()) c->fail("", c->value_text(), "a list of strings");
    for (std::size_t i = 0; i < c->size(); ++i) out.push_back((*c)[i].as_text());
  }
  return out;
}

// ------------------------------------------------------------------ RobotDescription

namespace {
JointVec collect(const RobotDescription& r, double JointLimits::*field) {
  JointVec v(r.dof());
  for (int i = 0; i < r.dof(); ++i) v[i] = r.joints[static_cast<std::size_t>(i)].limits.*field;
  return v;
}

JointLimits read_limits(const ConfigNode& n, JointType type) {
  JointLimits l;
  if (type == JointType::revolute) {
    const auto pos = n.angles("position", 2);
    l.lower = pos[0];
    l.upper = pos[1];
    l.velocity = n.angle("velocity", Range::positive());
    l.acceleration = n.angle("acceleration", Range::positive());
  } else {
    const auto pos = n.numbers("position", 2);
    l.lower = pos[0];
    l.upper = pos[1];
    l.velocity = n.number("velocity", Range::positive());
    l.acceleration = n.number("acceleration", Range::positive());
  }
  if (!(l.lower < l.upper))
    n.fail("position", n.value_text(n.has("position") ? "position" : "position_deg"),
           "[lower, upper] with lower < upper");
  l.effort = n.number("effort", Range::positive());
  return l;
}

JointDescription read_joint(const ConfigNode& n) {
  JointDescription j;
  j.name = n.text("name");
  j.type = n.choice("type", "revolute", {"revolute", "prismatic"}) == "revolute"
               ? JointType::revolute
               : JointType::prismatic;
  if (auto o = n.find("origin")) j.origin = read_pose(*o);
  j.axis = n.vec3("axis");
  if (std::abs(j.axis.norm() - 1.0) > 1e-6) n.fail("axis", n.value_text("axis"), "a unit vector");
  j.axis.normalize();
  j.limits = read_limits(n.at("limits"), j.type);
  j.armature = n.number("armature", 0.0, Range::non_negative());
  j.damping = n.number("damping", 0.0, Range::non_negative());
  const ConfigNode link = n.at("link");
  j.link.mass = link.number("mass", Range::positive());
  j.link.com = link.vec3("com", Vec3::Zero());
  j.link.inertia = read_inertia(link, "inertia");
  if (auto c = link.find("capsule")) j.capsule = read_capsule(*c);
  return j;
}

DhTable read_dh(const ConfigNode& n) {
  DhTable dh;
  dh.convention = n.choice("convention", "standard", {"standard", "modified"}) == "standard"
                      ? DhTable::Convention::standard
                      : DhTable::Convention::modified;
  const ConfigNode rows = n.at("rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ConfigNode r = rows[i];
    if (!r.is_sequence() || r.size() != 4)
      r.fail("", r.value_text(), "[a, alpha, d, theta_offset]");
    dh.rows.push_back({r[0].as_number(), r[1].as_number(), r[2].as_number(), r[3].as_number()});
  }
  if (auto b = n.find("base")) dh.base = read_pose(*b);
  if (auto t = n.find("tip")) dh.tip = read_pose(*t);
  return dh;
}

RobotDescription read_robot(const ConfigNode& root) {
  RobotDescription r;
  r.source_file = root.file();
  r.name = root.text("name");
  r.description = root.text("description", "");
  r.sources = read_strings(root, "sources");
  const ConfigNode joints = root.at("joints");
  if (!joints.is_sequence() || joints.size() < 1 || joints.size() > kMaxJoints)
    joints.fail("", joints.value_text(), fmt::format("a list of 1 to {} joints", kMaxJoints));
  for (std::size_t i = 0; i < joints.size(); ++i) r.joints.push_back(read_joint(joints[i]));
  r.flange = read_pose(root.at("flange"));
  if (auto ft = root.find("ft_sensor")) {
    if (auto o = ft->find("origin")) r.ft_sensor = read_pose(*o);
    r.ft_sensor_mass = ft->number("mass", 0.0, Range::non_negative());
  }
  if (auto tm = root.find("tool_mount")) r.tool_mount = read_pose(*tm);
  const int n = r.dof();
  if (root.has_angle("home")) {
    const auto h = root.angles("home", n);
    r.home = Eigen::Map<const VecX>(h.data(), n);
  } else {
    r.home = JointVec::Zero(n);
  }
  if (auto dh = root.find("reference_dh")) {
    r.reference_dh = read_dh(*dh);
    if (static_cast<int>(r.reference_dh->rows.size()) != n)
      dh->fail("rows", fmt::format("{} rows", r.reference_dh->rows.size()),
               fmt::format("one row per joint ({})", n));
  }
  root.check_no_unknown_keys();
  validate_robot(r);
  return r;
}
}  // namespace

JointVec RobotDescription::lower_limits() const { return collect(*this, &JointLimits::lower); }
JointVec RobotDescription::upper_limits() const { return collect(*this, &JointLimits::upper); }
JointVec RobotDescription::velocity_limits() const {
  return collect(*this, &JointLimits::velocity);
}
JointVec RobotDescription::acceleration_limits() const {
  return collect(*this, &JointLimits::acceleration);
}

namespace {
bool finite_pose(const Pose& X) {
  return X.position.allFinite() && X.orientation.coeffs().allFinite() &&
         std::abs(X.orientation.norm() - 1.0) < 1e-6;
}
}  // namespace

void validate_robot(const RobotDescription& r) {
  const std::string& f = r.source_file.empty() ? r.name : r.source_file;
  if (r.joints.empty() || r.dof() > kMaxJoints)
    throw ConfigError(f, "joints", std::to_string(r.joints.size()),
                      fmt::format("1 to {} joints", kMaxJoints));
  // Frames: a YAML file cannot give a non-finite number, but a URDF (or code) can.
  for (const auto& [key, X] : {std::pair<const char*, const Pose&>{"flange", r.flange},
                               {"ft_sensor.origin", r.ft_sensor},
                               {"tool_mount", r.tool_mount}})
    if (!finite_pose(X)) throw ConfigError(f, key, "non-finite", "a finite pose");
  if (!(std::isfinite(r.ft_sensor_mass) && r.ft_sensor_mass >= 0))
    throw ConfigError(f, "ft_sensor.mass", fmt::format("{}", r.ft_sensor_mass), "a finite mass >= 0 kg");
  for (std::size_t i = 0; i < r.joints.size(); ++i) {
    const auto& j = r.joints[i];
    const std::string key = fmt::format("joints[{}]", i);
    if (!finite_pose(j.origin))
      throw ConfigError(f, key + ".origin", "non-finite", "a finite pose");
    if (!j.link.com.allFinite() || (j.capsule && !(j.capsule->a.allFinite() && j.capsule->b.allFinite())))
      throw ConfigError(f, key + ".link", "non-finite centre of mass or capsule", "finite values");
    if (!(std::isfinite(j.limits.lower) && std::isfinite(j.limits.upper) &&
          std::isfinite(j.limits.velocity) && std::isfinite(j.limits.acceleration) &&
          std::isfinite(j.limits.effort)))
      throw ConfigError(f, key + ".limits", "non-finite", "finite limits");
    if (!(std::isfinite(j.damping) && j.damping >= 0 && std::isfinite(j.armature) && j.armature >= 0))
      throw ConfigError(f, key, fmt::format("damping {}, armature {}", j.damping, j.armature),
                        "finite damping and armature >= 0");
    if (std::abs(j.axis.norm() - 1.0) > 1e-6)
      throw ConfigError(f, key + ".axis", fmt::format("{}", j.axis.norm()), "a unit vector");
    if (!(j.limits.lower < j.limits.upper))
      throw ConfigError(f, key + ".limits.position",
                        fmt::format("[{}, {}]", j.limits.lower, j.limits.upper), "lower < upper");
    if (!(j.limits.velocity > 0) || !(j.limits.acceleration > 0) || !(j.limits.effort > 0))
      throw ConfigError(f, key + ".limits", "non-positive velocity, acceleration or effort",
                        "positive limits");
    if (!(j.link.mass > 0) || !is_physical_inertia(j.link.inertia))
      throw ConfigError(f, key + ".link", fmt::format("mass {}", j.link.mass),
                        "positive mass and a physical inertia");
    if (j.capsule && !(j.capsule->radius >= 0 && std::isfinite(j.capsule->radius)))
      throw ConfigError(f, key + ".link.capsule.radius", fmt::format("{}", j.capsule->radius),
                        ">= 0");
  }
  if (r.home.size() != r.dof())
    throw ConfigError(f, "home", fmt::format("{} values", r.home.size()),
                      fmt::format("{} values, one per joint", r.dof()));
  for (int i = 0; i < r.dof(); ++i) {
    const auto& l = r.joints[static_cast<std::size_t>(i)].limits;
    if (!(r.home[i] >= l.lower && r.home[i] <= l.upper))
      throw ConfigError(
          f, fmt::format("home[{}]", i), fmt::format("{:.4f} rad", r.home[i]),
          fmt::format("within the joint limits [{:.4f}, {:.4f}] rad", l.lower, l.upper));
  }
}

RobotDescription parse_robot_yaml(const std::string& text, const std::string& name) {
  return read_robot(ConfigNode::parse_string(text, name));
}

RobotDescription load_robot(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".urdf") return import_urdf(path);
  if (ext != ".yaml" && ext != ".yml")
    throw ConfigError(path.string(), "(file)", ext, "a .yaml, .yml or .urdf robot file");
  return read_robot(ConfigNode::parse_file(path));
}

}  // namespace tandem::model
