#pragma once
/// Runs a `type: coaching` scenario (thesis ch. 4, robot coaching) in the MuJoCo cell:
///  1. the taught demonstration is encoded as a pose DMP (motion/quaternion_dmp.hpp); its
///     rollout is the nominal path x_d(t), which the robot tracks stiffly with the coaching cycle
///     (interaction/coaching_controller.hpp);
///  2. the simulated operator (sim/operator_hand.hpp) grasps the handle at each configured
///     correction, pulls it off the path along the correction intent, and lets go; the F/T-based
///     state machine switches tracking → correcting → rejoining → tracking;
///  3. at each release the corresponding point on the old path is x_d(t_release), the joined
///     path (eq. 4.30, motion/path_join.hpp) runs from the release point with the release
///     velocity to the retained path, and the robot follows it while its stiffness comes back
///     through the energy tank (eq. 4.27);
///  4. the executed path is recorded and segmented into DMPs with the corrections fixed in space
///     (motion/trajectory_record.hpp); it is replanned with a shifted start and goal and
///     compared with a single-DMP re-encoding (sec. 4.6.3); with an obstacle, the corrected path
///     is compared with the DMP obstacle coupling term (Hoffmann 2009, sec. 4.6.4).
/// Plots as thesis figs. 4.4-4.9 go to the run folder; checks are asserted (failed_checks).

#include <memory>
#include <string>
#include <vector>

#include "tandem/app/coaching_paths.hpp"
#include "tandem/app/scenario_runner.hpp"
#include "tandem/core/types.hpp"
#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

/// Everything a coaching run measured (what run_coaching writes, and what tests read).
struct CoachingRun {
  std::vector<MetricValue> metrics;
  std::vector<std::string> failed_checks;
  std::vector<CoachingJoin> joins;
  // 1 kHz traces
  std::vector<double> t, phase, force_x, force_y, force_z, stiffness_x, stiffness_z, damping_x,
      braking, tank, speed;
  std::vector<double> tank_stored, tank_drawn;  ///< J stored into / drawn from the tank each period
  std::shared_ptr<const runtime::Recorder> signals;  ///< signals.csv, at the record rate
  runtime::EventLog events;                          ///< events.csv: the cell's events
  std::string model_xml;                             ///< the cell's MuJoCo model
  // paths (world positions)
  std::vector<Vec3> nominal;   ///< the DMP rollout of the taught path
  std::vector<Vec3> executed;  ///< the trajectory record (measured TCP)
  std::vector<std::pair<std::size_t, std::size_t>> correction_samples;  ///< record index ranges
  std::vector<Vec3> corrected;         ///< segmented DMPs replanned at the recorded start and goal
  std::vector<Vec3> replanned_fixed;   ///< segmented, start and goal shifted (empty: no shift)
  std::vector<Vec3> replanned_single;  ///< one DMP, start and goal shifted
  std::vector<Vec3> baseline;  ///< nominal DMP with the obstacle coupling term (empty: no obstacle)
  Vec3 obstacle{Vec3::Zero()};
  double obstacle_radius = 0;
  double tank_floor = 0;
  double metric(const std::string& key) const;  ///< throws std::out_of_range
};

/// Simulates the scenario and evaluates it; nothing is written. The stages run before and after
/// the runner's own each period (tests); joins take worker_latency_periods on the worker lane.
/// `live` (RunOptions' live fields; null: none): the signals stream while the run is paced.
CoachingRun simulate_coaching(const Scenario& s, bool progress = false,
                              const std::vector<runtime::Stage*>& stages_before = {},
                              const std::vector<runtime::Stage*>& stages_after = {},
                              int worker_latency_periods = 0, const RunOptions* live = nullptr);

/// simulate_coaching() plus the run folder (config, model, signals.csv, summary, plots, report).
RunResult run_coaching(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
