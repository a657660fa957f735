#include "tandem/sim/mujoco_clearance.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "tandem/core/config.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/sim/mjcf_string_loader.hpp"

namespace tandem::sim {

namespace {

/// The cell's model with one mocap body and capsule per body part before </worldbody>.
std::string with_person(const std::string& cell_mjcf) {
  const std::string end = "</worldbody>";
  const auto at = cell_mjcf.rfind(end);
  if (at == std::string::npos)
    throw std::runtime_error("the cell's model has no </worldbody> to add the person to");
  std::string bodies;
  for (const auto& name : model::kBodyPartNames)
    bodies += fmt::format(
        "    <body name=\"person_{}\" mocap=\"true\">\n"
        "      <geom name=\"person_{}\" type=\"capsule\" size=\"0.05 0.1\" contype=\"0\" "
        "conaffinity=\"0\" rgba=\"0.3 0.5 0.9 0.5\"/>\n    </body>\n",
        name, name);
  return cell_mjcf.substr(0, at) + bodies + "  " + cell_mjcf.substr(at);
}

}  // namespace

MujocoClearance::MujocoClearance(const std::string& cell_mjcf, int dof,
                                 const model::HumanModel& human, double margin)
    : mjcf_(with_person(cell_mjcf)), dof_(dof), margin_(margin) {
  if (!(margin > 0.0 && margin <= 10.0))
    throw ConfigError("MujocoClearance", "margin", fmt::format("{:g}", margin), "(0, 10] m");
  m_ = load_mjcf_string(mjcf_, "clearance model");
  d_ = mj_makeData(m_);
  if (dof < 1 || dof > m_->njnt) {
    mj_deleteData(d_);
    mj_deleteModel(m_);
    throw ConfigError("MujocoClearance", "dof", std::to_string(dof),
                      fmt::format("1 to the model's {} joints", m_->njnt));
  }
  for (int j = 0; j < dof; ++j) qpos_adr_.push_back(m_->jnt_qposadr[j]);
  std::vector<bool> person_body(static_cast<std::size_t>(m_->nbody), false);
  for (std::size_t i = 0; i < model::kBodyPartNames.size(); ++i) {
    const std::string name = "person_" + std::string(model::kBodyPartNames[i]);
    const int b = mj_name2id(m_, mjOBJ_BODY, name.c_str());
    const int g = mj_name2id(m_, mjOBJ_GEOM, name.c_str());
    person_body[static_cast<std::size_t>(b)] = true;
    person_mocap_.push_back(m_->body_mocapid[b]);
    person_geoms_.push_back(g);
    radius_.push_back(human.radius[i]);
  }
  for (int g = 0; g < m_->ngeom; ++g) {
    const int b = m_->geom_bodyid[g];
    if (b == 0 || person_body[static_cast<std::size_t>(b)]) continue;  // world (floor), person
    robot_geoms_.push_back(g);
  }
  contacts_.resize(sizeof(mjContact) * mjMAXCONPAIR);
}

MujocoClearance::~MujocoClearance() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

double MujocoClearance::distance(const JointVec& q, const model::SkeletonFrame& person) noexcept {
  if (q.size() < dof_ || !q.head(dof_).allFinite()) return kNaN;
  for (int j = 0; j < dof_; ++j) d_->qpos[qpos_adr_[static_cast<std::size_t>(j)]] = q[j];
  // Person capsules: mocap pose = axis midpoint, local z along the bone; size at run time.
  std::array<bool, model::kBodyParts> seen{};
  bool any = false;
  for (std::size_t i = 0; i < person_geoms_.size(); ++i) {
    const auto ja = static_cast<std::size_t>(model::index(model::kBodyPartJoints[i].from));
    const auto jb = static_cast<std::size_t>(model::index(model::kBodyPartJoints[i].to));
    const int g = person_geoms_[i];
    const int mc = person_mocap_[i];
    const bool ok = person.valid[ja] && person.valid[jb] && person.position[ja].allFinite() &&
                    person.position[jb].allFinite();
    const Vec3 a = ok ? person.position[ja] : Vec3(0, 0, -1e3);  // far below: never nearest
    const Vec3 b = ok ? person.position[jb] : Vec3(0, 0, -1e3);
    seen[i] = ok;
    any = any || ok;
    const Vec3 mid = 0.5 * (a + b), axis = b - a;
    const double half = 0.5 * axis.norm();
    const Quat qz = half > 1e-12 ? Quat::FromTwoVectors(Vec3::UnitZ(), axis) : Quat::Identity();
    for (int k = 0; k < 3; ++k) d_->mocap_pos[3 * mc + k] = mid[k];
    d_->mocap_quat[4 * mc + 0] = qz.w();
    d_->mocap_quat[4 * mc + 1] = qz.x();
    d_->mocap_quat[4 * mc + 2] = qz.y();
    d_->mocap_quat[4 * mc + 3] = qz.z();
    m_->geom_size[3 * g + 0] = radius_[i];
    m_->geom_size[3 * g + 1] = half;
    m_->geom_rbound[g] = radius_[i] + half;
  }
  if (!any) return margin_;
  mj_kinematics(m_, d_);
  auto* con = reinterpret_cast<mjContact*>(contacts_.data());
  double best = margin_;
  unsupported_ = 0;
  for (std::size_t i = 0; i < person_geoms_.size(); ++i) {
    if (!seen[i]) continue;
    const int gp = person_geoms_[i];
    for (int gr : robot_geoms_) {
      // Bounding spheres (MuJoCo's own geom_rbound) farther apart than the margin: skip.
      const double dx = d_->geom_xpos[3 * gp] - d_->geom_xpos[3 * gr];
      const double dy = d_->geom_xpos[3 * gp + 1] - d_->geom_xpos[3 * gr + 1];
      const double dz = d_->geom_xpos[3 * gp + 2] - d_->geom_xpos[3 * gr + 2];
      if (std::sqrt(dx * dx + dy * dy + dz * dz) - m_->geom_rbound[gp] - m_->geom_rbound[gr] >
          margin_)
        continue;
      int g1 = gp, g2 = gr;
      if (m_->geom_type[g1] > m_->geom_type[g2]) std::swap(g1, g2);  // the table's order
      const mjfCollision f = mjCOLLISIONFUNC[m_->geom_type[g1]][m_->geom_type[g2]];
      if (f == nullptr) {
        ++unsupported_;
        continue;
      }
      const int n = f(m_, d_, con, g1, g2, margin_);
      for (int c = 0; c < n; ++c) best = std::min(best, static_cast<double>(con[c].dist));
    }
  }
  return best;
}

}  // namespace tandem::sim
