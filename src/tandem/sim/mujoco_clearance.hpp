#pragma once
/// The robot–person clearance as MuJoCo computes it (issue 15): an independent check of the
/// capsule figure the safety layer works with. The person's 12 body capsules (fig. 6.4, the
/// person model's radii) are added as mocap bodies to the cell's generated model (robot links
/// and the real tool shapes: boxes, cylinders; not the covering capsules the barrier uses);
/// each query sets the robot's joints and the person's capsules, runs MuJoCo's forward
/// kinematics (not KDL), and asks MuJoCo's own pairwise collision functions
/// (mjCOLLISIONFUNC, MuJoCo 2.2.2; capsule–capsule, capsule–box and capsule–cylinder, the last
/// by MPR on the margin-inflated shapes) for the signed distance of every robot/tool geom to
/// every body capsule within a margin.
///
/// Not real-time code (a simulator's ground truth); a query makes no allocation.

#include <string>
#include <vector>

#include "tandem/core/types.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/skeleton.hpp"

struct mjModel_;
struct mjData_;

namespace tandem::sim {

class MujocoClearance {
 public:
  /// `cell_mjcf`: the cell's generated model (Cell::mjcf()); `human`: the person's radii;
  /// `margin` (m): distances are searched up to it (larger ones are reported as `margin`).
  /// Throws std::runtime_error if MuJoCo rejects the model, ConfigError for a bad margin.
  MujocoClearance(const std::string& cell_mjcf, int dof, const model::HumanModel& human,
                  double margin = 0.5);
  ~MujocoClearance();
  MujocoClearance(const MujocoClearance&) = delete;
  MujocoClearance& operator=(const MujocoClearance&) = delete;

  /// Smallest signed surface distance (m, negative when overlapping) between the robot (at
  /// joint positions q, the model's first dof joints) and the person's capsules between the
  /// valid joints of `person` (robot frame = MuJoCo world). `margin` when nothing is nearer,
  /// NaN for a non-finite input.
  double distance(const JointVec& q, const model::SkeletonFrame& person) noexcept;

  int robot_geoms() const noexcept { return static_cast<int>(robot_geoms_.size()); }
  /// Robot/person geom pairs MuJoCo has no collision function for (0 for the shipped robots).
  int unsupported_pairs() const noexcept { return unsupported_; }
  double margin() const noexcept { return margin_; }
  /// The text of the model (the cell's, with the person's mocap bodies added).
  const std::string& mjcf() const noexcept { return mjcf_; }

 private:
  std::string mjcf_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  int dof_ = 0;
  double margin_ = 0.5;
  std::vector<double> radius_;           ///< per body part (m)
  std::vector<int> robot_geoms_;         ///< geoms on the robot's bodies (links, F/T, tool)
  std::vector<int> person_geoms_;        ///< one capsule per body part
  std::vector<int> person_mocap_;        ///< mocap index per body part
  std::vector<int> qpos_adr_;            ///< of the first dof joints
  std::vector<unsigned char> contacts_;  ///< mjMAXCONPAIR mjContact, reused
  int unsupported_ = 0;
};

}  // namespace tandem::sim
