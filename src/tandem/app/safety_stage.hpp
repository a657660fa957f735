#pragma once
/// The safety layer of the ch. 6 scenarios as one 1 kHz stage: the Cartesian PD of eq. (6.21)
/// towards the motion source's reference, then the scenario's method, switched at construction:
///  - cbf: the QP safety filter with its barrier rows against the tracked person (eq. 6.17);
///  - ssm: speed and separation monitoring (ISO/TS 15066) scaling the path rate, the same QP
///    without rows mapping the motion to the joints, a protective stop in the red zone;
///  - potential_field: the repulsive-field baseline;
///  - none: the QP without rows, never stopping for the person (a reference, not a safety layer).
/// It integrates its own command state (q, q̇ of the last command, as the filter's model
/// assumes) and writes the joint set-point into the cycle's command. The person comes through
/// the tracking stage's Latest mailbox.

#include <string>
#include <vector>

#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/safety_scenario.hpp"
#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/safety/cartesian_pd.hpp"
#include "tandem/safety/potential_field.hpp"
#include "tandem/safety/safety_filter.hpp"
#include "tandem/safety/speed_separation.hpp"

namespace tandem::app {

enum class SafetyMethod { cbf, ssm, potential_field, none };
/// "cbf", "ssm", "potential_field"; anything else is none.
SafetyMethod parse_safety_method(const std::string& name);

/// What the safety layer did, in periods since the start.
struct SafetyCounters {
  long infeasible = 0;   ///< in the QP's fallback (infeasible)
  long stops = 0;        ///< stopping because the person was unknown
  long constrained = 0;  ///< an active barrier (cbf), a slowed speed (ssm), a capsule in the field
  long protective_stops = 0;  ///< SSM red zone
};

class SafetyStage : public runtime::Stage {
 public:
  /// `tool`: the tool's capsules on the last link. `always_known`: method none's person (a body
  /// the filter accepts every period; no rows use it). Not owned: s, kin, source, tracked,
  /// always_known. The filters start at rest at q0.
  SafetyStage(const SafetyScenario& s, SafetyMethod method, const model::Kinematics& kin,
              const std::vector<safety::RobotCapsuleSpec>& tool, const PickPlaceSource& source,
              runtime::Latest<TrackedPerson>& tracked, const model::HumanBody& always_known,
              const JointVec& q0);
  const char* name() const noexcept override { return "safety"; }
  void update(runtime::Cycle& c) noexcept override;
  /// s: a tracked person older than this is unknown (the filter stops): tracking that runs at
  /// its own rate and stalls must not leave the robot moving against a frozen body. Three
  /// frames at 30 Hz.
  static constexpr double kMaxTrackedAge = 0.1;

  /// This period: the tip pose of the command state before the update (the PD's x), the path
  /// speed scale (SSM; 1 otherwise), the estimated clearance (m), the mode, and the person the
  /// layer was given.
  const Pose& commanded_pose() const noexcept { return X_; }
  double speed_scale() const noexcept { return speed_scale_; }
  double estimated_clearance() const noexcept { return clearance_est_; }
  safety::SafetyMode mode() const noexcept { return mode_; }
  const TrackedPerson& person() const noexcept { return person_; }
  const SafetyCounters& counters() const noexcept { return counters_; }

 private:
  static safety::SafetyFilterParams filter_params(safety::SafetyFilterParams p, SafetyMethod m);
  static safety::PotentialFieldParams field_params(const SafetyScenario& s);

  const SafetyScenario& s_;
  SafetyMethod method_;
  const model::Kinematics& kin_;
  const PickPlaceSource& source_;
  runtime::Latest<TrackedPerson>& tracked_;
  const model::HumanBody& always_known_;
  safety::CartesianPd pd_;
  safety::SafetyFilter filter_;
  safety::SafetyFilterOutput out_;
  safety::RobotBody ssm_body_;
  safety::SpeedSeparationMonitor ssm_;
  safety::PotentialField field_;
  safety::PotentialFieldOutput field_out_;
  TrackedPerson person_;
  JointVec q_cmd_, qd_cmd_;
  Pose X_;
  double speed_scale_ = 1.0, clearance_est_ = 0.0;
  safety::SafetyMode mode_ = safety::SafetyMode::nominal;
  SafetyCounters counters_;
};

}  // namespace tandem::app
