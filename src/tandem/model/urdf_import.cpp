#include "tandem/model/urdf_import.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include "tandem/core/config.hpp"

namespace tandem::model {

namespace {

Pose to_pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return {{p.position.x, p.position.y, p.position.z}, Quat(w, x, y, z).normalized()};
}

Inertial to_inertial(const urdf::LinkConstSharedPtr& link) {
  Inertial in;
  if (!link->inertial) {  // massless links are not allowed by the physics: give them a speck
    in.mass = 1e-3;
    in.inertia = Mat3::Identity() * 1e-6;
    return in;
  }
  const auto& i = *link->inertial;
  in.mass = i.mass;
  const Pose X = to_pose(i.origin);  // inertial frame in the link frame
  in.com = X.position;
  Mat3 I;
  I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  const Mat3 R = X.rotation();
  in.inertia = R * I * R.transpose();
  return in;
}

/// Lumps body b (given in frame B with X_AB) into a (in frame A): total mass, COM, inertia.
Inertial lump(const Inertial& a, const Inertial& b, const Pose& X_AB) {
  Inertial out;
  out.mass = a.mass + b.mass;
  const Vec3 cb = X_AB * b.com;
  out.com = (a.mass * a.com + b.mass * cb) / out.mass;
  auto shift = [](const Mat3& I, double m, const Vec3& d) {
    return I + m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  };
  const Mat3 Rb = X_AB.rotation();
  out.inertia = shift(a.inertia, a.mass, a.com - out.com) +
                shift(Rb * b.inertia * Rb.transpose(), b.mass, cb - out.com);
  return out;
}

double geometry_radius(const urdf::LinkConstSharedPtr& link, double fallback) {
  for (const auto& g : {link->collision ? link->collision->geometry : nullptr,
                        link->visual ? link->visual->geometry : nullptr}) {
    if (!g) continue;
    if (g->type == urdf::Geometry::CYLINDER)
      return std::static_pointer_cast<urdf::Cylinder>(g)->radius;
    if (g->type == urdf::Geometry::SPHERE) return std::static_pointer_cast<urdf::Sphere>(g)->radius;
  }
  return fallback;
}

RobotDescription convert(const urdf::ModelInterfaceSharedPtr& model, const std::string& name,
                         const UrdfImportOptions& o) {
  if (!model) throw ConfigError::file_problem(name, "not a valid URDF document");
  RobotDescription r;
  r.source_file = name;
  r.name = model->getName();
  r.description = "imported from URDF " + name;
  r.sources = {name};

  urdf::LinkConstSharedPtr link = model->getRoot();
  Pose pending;  // fixed transforms since the last moving joint
  JointDescription* last = nullptr;
  Pose last_to_here;  // pose of the current link in the last moving link's frame
  while (true) {
    if (link->child_joints.size() > 1)
      throw ConfigError(name, "link " + link->name,
                        fmt::format("{} child joints", link->child_joints.size()),
                        "a serial chain (one child joint per link)");
    if (link->child_joints.empty()) break;
    const auto& uj = link->child_joints.front();
    const Pose X = to_pose(uj->parent_to_joint_origin_transform);
    const urdf::LinkConstSharedPtr child = model->getLink(uj->child_link_name);
    if (uj->type == urdf::Joint::FIXED) {
      pending = pending * X;
      if (last) {
        last_to_here = last_to_here * X;
        last->link = lump(last->link, to_inertial(child), last_to_here);
      }
      link = child;
      continue;
    }
    if (uj->type != urdf::Joint::REVOLUTE && uj->type != urdf::Joint::CONTINUOUS &&
        uj->type != urdf::Joint::PRISMATIC)
      throw ConfigError(name, "joint " + uj->name, "floating/planar",
                        "revolute, continuous, prismatic or fixed");
    if (static_cast<int>(r.joints.size()) == kMaxJoints)
      throw ConfigError(name, "joints", "more",
                        fmt::format("at most {} moving joints", kMaxJoints));
    JointDescription j;
    j.name = uj->name;
    j.type = uj->type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    j.origin = pending * X;
    j.axis = Vec3(uj->axis.x, uj->axis.y, uj->axis.z).normalized();
    if (uj->type == urdf::Joint::CONTINUOUS || !uj->limits) {
      j.limits.lower = -2 * M_PI;
      j.limits.upper = 2 * M_PI;
    } else {
      j.limits.lower = uj->limits->lower;
      j.limits.upper = uj->limits->upper;
    }
    j.limits.velocity = uj->limits && uj->limits->velocity > 0 ? uj->limits->velocity : 1.0;
    j.limits.acceleration = o.acceleration_per_velocity * j.limits.velocity;
    j.limits.effort = uj->limits && uj->limits->effort > 0 ? uj->limits->effort : o.default_effort;
    if (uj->dynamics) j.damping = uj->dynamics->damping;
    j.link = to_inertial(child);
    j.capsule =
        Capsule{Vec3::Zero(), Vec3::Zero(), geometry_radius(child, o.default_capsule_radius)};
    // The previous link's capsule runs from its joint to this joint.
    if (last && last->capsule) last->capsule->b = last_to_here * X.position;
    r.joints.push_back(j);
    last = &r.joints.back();
    last_to_here = Pose::identity();
    pending = Pose::identity();
    link = child;
  }
  if (r.joints.empty()) throw ConfigError(name, "joints", "none", "at least one moving joint");
  r.flange = pending;
  if (last->capsule) last->capsule->b = pending.position;
  r.home = JointVec::Zero(r.dof());
  for (int i = 0; i < r.dof(); ++i) {
    const auto& l = r.joints[static_cast<std::size_t>(i)].limits;
    r.home[i] = l.lower < l.upper ? std::clamp(0.0, l.lower, l.upper) : 0.0;  // validate_robot reports bad limits
  }
  validate_robot(r);
  return r;
}

}  // namespace

RobotDescription import_urdf_string(const std::string& xml, const std::string& name,
                                    const UrdfImportOptions& o) {
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {  // urdfdom reports most problems by a null model, some by throwing
    throw ConfigError::file_problem(name, std::string("not a valid URDF document: ") + e.what());
  }
  return convert(model, name, o);
}

RobotDescription import_urdf(const std::filesystem::path& path, const UrdfImportOptions& o) {
  std::ifstream in(path);
  if (!in) throw ConfigError::file_problem(path.string(), "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return import_urdf_string(ss.str(), path.string(), o);
}

}  // namespace tandem::model
