#include "tandem/app/coaching_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "tandem/app/coaching_stage.hpp"
#include "tandem/app/intent_wander.hpp"
#include "tandem/app/joint_columns.hpp"
#include "tandem/app/live_signals_tap.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/rms_accumulator.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/app/timed_error_budget.hpp"
#include "tandem/app/run_mcap.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/motion/dmp_obstacle_coupling.hpp"
#include "tandem/motion/path_join.hpp"
#include "tandem/motion/quaternion_dmp.hpp"
#include "tandem/motion/trajectory_record.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

double CoachingRun::metric(const std::string& key) const {
  for (const auto& m : metrics)
    if (m.key == key) return m.value;
  throw std::out_of_range("no metric " + key);
}

namespace {

using interaction::CoachingPhase;

/// J: a limited draw leaves T = δ up to the rounding of T − (T − δ) (a few ulp of a 1-10 J tank,
/// ~1e-15 J); a full draw that happens to leave less than this above δ is counted too.
constexpr double kTankFloorRounding = 1e-12;
constexpr double kBooksTolerance = 1e-9;      ///< J, see the checks
constexpr double kDenseJoinTolerance = 1e-8;  ///< m, rad, see the checks

/// The joined path against eq. 4.30 solved independently of motion::PathJoiner (the dense KKT
/// solve motion::dense_join_kkt, also the reference of path_join_test), in the chart of
/// join_pose_path (positions; log(q q_release⁻¹)). Returns the largest difference to `j.joined`
/// over the samples and the 6 coordinates (m, rad).
double dense_join_deviation(const CoachingJoin& j, double eps) {
  const auto n = static_cast<Eigen::Index>(j.retained.size());
  const Quat qi = j.release.orientation.normalized().conjugate();
  auto coords = [&](const Pose& X) -> Vec6 {
    Vec6 v;
    v << X.position, quat_log(X.orientation * qi);
    return v;
  };
  MatX retained(n, 6);
  for (Eigen::Index i = 0; i < n; ++i)
    retained.row(i) = coords(j.retained[static_cast<std::size_t>(i)]).transpose();
  const MatX y = motion::dense_join_kkt(retained, coords(j.release_prev), coords(j.release), eps);
  double dev = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    dev = std::max(dev, (coords(j.joined[static_cast<std::size_t>(i)]).transpose() - y.row(i))
                            .cwiseAbs()
                            .maxCoeff());
  return dev;
}

/// The taught demonstration (coaching_scenario.hpp), at path time t (s).
Pose demo_pose(const CoachingPathParams& p, const Pose& home, double t) {
  const double s = minimum_jerk_shape(t / p.duration);
  Pose X;
  X.position = home.position + p.goal_offset * s + p.wave * std::sin(2.0 * M_PI * p.waves * s);
  X.orientation = (quat_exp(Vec3(0, 0, p.yaw * s)) * home.orientation).normalized();
  return X;
}

/// p(τ) of a correction: up over rise_fraction, hold, down to release_fraction at τ = 1.
double correction_profile(const CoachingCorrection& c, double t) {
  const double tau = (t - c.start) / (c.end - c.start);
  if (tau <= 0.0) return 0.0;
  if (tau >= 1.0) return c.release_fraction;
  const double r = c.rise_fraction;
  if (tau < r) return minimum_jerk_shape(tau / r);
  if (tau < 1.0 - r) return 1.0;
  return 1.0 - (1.0 - c.release_fraction) * minimum_jerk_shape((tau - (1.0 - r)) / r);
}

int basis_for(const motion::SegmentationParams& p, double duration) {
  return std::clamp(static_cast<int>(std::lround(p.basis_per_second * duration)), p.min_basis,
                    p.max_basis);
}

std::vector<Vec3> positions(const motion::PoseTrajectory& tr) {
  std::vector<Vec3> p;
  p.reserve(tr.size());
  for (const auto& X : tr.pose) p.push_back(X.position);
  return p;
}

/// Closest point of the polyline `ref` to p: distance (m) and arc length along `ref` (m).
std::pair<double, double> project(const std::vector<Vec3>& ref, const std::vector<double>& arc,
                                  const Vec3& p) {
  double best = std::numeric_limits<double>::infinity(), s = 0;
  for (std::size_t i = 0; i + 1 < ref.size(); ++i) {
    const Vec3 ab = ref[i + 1] - ref[i];
    const double L2 = ab.squaredNorm();
    const double u = L2 > 0 ? std::clamp((p - ref[i]).dot(ab) / L2, 0.0, 1.0) : 0.0;
    const double d = (ref[i] + u * ab - p).norm();
    if (d < best) best = d, s = arc[i] + u * std::sqrt(L2);
  }
  return {best, s};
}

/// Length of the nominal path `reference` along which `path` differs from it by more than
/// `threshold` (m): the arc length, on the nominal path, of the projections of the stretches of
/// `path` that are farther than the threshold.
double changed_length(const std::vector<Vec3>& path, const std::vector<Vec3>& reference,
                      double threshold) {
  std::vector<double> arc(reference.size(), 0.0);
  for (std::size_t i = 1; i < reference.size(); ++i)
    arc[i] = arc[i - 1] + (reference[i] - reference[i - 1]).norm();
  double len = 0, s_prev = 0;
  bool prev = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto [d, s] = project(reference, arc, path[i]);
    const bool off = d > threshold;
    if (i > 0 && (off || prev)) len += std::abs(s - s_prev);
    prev = off;
    s_prev = s;
  }
  return len;
}

double clearance(const std::vector<Vec3>& path, const Vec3& o, double r) {
  double c = std::numeric_limits<double>::infinity();
  for (const auto& p : path) c = std::min(c, (p - o).norm() - r);
  return c;
}

/// The simulated operator as a stage: along the nominal path plus the correction offset while
/// grasping; the hand hovers at the handle otherwise (so that a grasp starts where the handle
/// is). Grasping, the person moves the hand on with the path from where the handle was at the
/// grasp, plus the correction offset (so the intent is continuous at the grasp), plus their own
/// wander from the grasp on (seeded from `seed`, cell.seed: each seed a different repetition).
class CoachingOperator : public runtime::Stage {
 public:
  CoachingOperator(const CoachingScenario& c, int seed, const NominalPath& nominal,
                   const Vec3& p_tcp_handle, double period, const runtime::SimProbe& probe,
                   runtime::SimPerson& person)
      : c_(c),
        nominal_(nominal),
        p_tcp_handle_(p_tcp_handle),
        period_(period),
        probe_(probe),
        person_(person),
        active_(c.corrections.size()) {
    // Correction k: seed 7919 cell.seed + k (mod 2^32), so corrections differ within a run too.
    wander_.reserve(c.corrections.size());
    for (std::size_t k = 0; k < c.corrections.size(); ++k)
      wander_.emplace_back(c.intent_wander, static_cast<std::uint32_t>(seed) * 7919u +
                                                static_cast<std::uint32_t>(k));
  }
  const char* name() const noexcept override { return "coaching_operator"; }
  void update(runtime::Cycle& cy) noexcept override {
    const double t = cy.time;
    Vec3 intent = probe_.handle_position();
    std::size_t now = c_.corrections.size();  // none
    for (std::size_t k = 0; k < c_.corrections.size(); ++k)
      if (t >= c_.corrections[k].start && t < c_.corrections[k].end) now = k;
    if (now != active_) {
      active_ = now;
      if (now < c_.corrections.size())
        grasp_handle_ = probe_.handle_position() - nominal_.pose(t) * p_tcp_handle_;
    }
    if (now < c_.corrections.size()) {
      const CoachingCorrection& corr = c_.corrections[now];
      intent = nominal_.pose(t) * p_tcp_handle_ + grasp_handle_ +
               corr.offset * correction_profile(corr, t) + wander_[now].at(t - corr.start);
    }
    const Vec3 v_intent = have_intent_ ? Vec3((intent - intent_) / period_) : Vec3::Zero();
    intent_ = intent;
    have_intent_ = true;
    person_.set_hand_intent(intent, v_intent);
  }
  const Vec3& intent() const noexcept { return intent_; }

 private:
  const CoachingScenario& c_;
  const NominalPath& nominal_;
  Vec3 p_tcp_handle_;
  double period_;
  const runtime::SimProbe& probe_;
  runtime::SimPerson& person_;
  std::vector<IntentWander> wander_;  // one per correction
  std::size_t active_;                // the correction the hand is doing now (size(): none)
  Vec3 grasp_handle_{Vec3::Zero()};   // handle minus nominal handle point at the grasp
  Vec3 intent_{Vec3::Zero()};
  bool have_intent_ = false;
};

/// The acceptance bookkeeping of every period, from the program's output and the probe's
/// ground truth (true TCP, grasp), and the recordings: signals.csv at the record rate and the
/// 1 kHz traces of the plots and per-period checks, both preallocated for the whole run.
class CoachingTruth : public runtime::Stage {
 public:
  CoachingTruth(const Scenario& s, const CoachingStage& program, const CoachingOperator& op,
                const runtime::SimProbe& probe, double period)
      : s_(s),
        program_(program),
        op_(op),
        probe_(probe),
        period_(period),
        nominal_k_(s.coaching.controller.coaching.stiffness.nominal),
        tank_floor_(s.coaching.controller.coaching.stiffness.tank.min_energy),
        signals_every_(std::max(1L, std::lround(s.controller_rate / s.record_rate))),
        dof_(static_cast<int>(s.robot_description.joints.size())),
        signals_(std::make_shared<runtime::Recorder>(
            signals_columns(dof_), periods(s, period) / static_cast<std::size_t>(signals_every_) + 2)),
        trace_(trace_channels(), periods(s, period)) {}
  const char* name() const noexcept override { return "coaching_truth"; }

  static std::size_t periods(const Scenario& s, double period) {
    return static_cast<std::size_t>(s.duration / period) + 16;
  }
  static constexpr std::size_t kSharedChannels = 11;  // t ... speed, in both recordings
  static constexpr std::size_t kPointChannels = 12;   // reference, set-point, TCP, intent (x, y, z)
  /// signals.csv: the shared channels, the four points, then the measured q_1..q_dof.
  static std::vector<std::string> signals_columns(int dof) {
    std::vector<std::string> c = {"t",          "phase",       "force_x",     "force_y",
                                  "force_z",    "stiffness_x", "stiffness_z", "damping_x",
                                  "braking",    "tank_energy", "speed",       "ref_x",
                                  "ref_y",      "ref_z",       "setpoint_x",  "setpoint_y",
                                  "setpoint_z", "tcp_x",       "tcp_y",       "tcp_z",
                                  "intent_x",   "intent_y",    "intent_z"};
    append_joint_columns(c, dof);
    return c;
  }
  static std::vector<std::string> trace_channels() {
    return {"t",           "phase",       "force_x",   "force_y", "force_z",
            "stiffness_x", "stiffness_z", "damping_x", "braking", "tank",
            "speed",       "tank_stored", "tank_drawn"};
  }

  void update(runtime::Cycle& cy) noexcept override {
    const double t = cy.time;
    const auto& out = program_.output();
    const auto& co = out.coaching;
    const CoachingPhase before = program_.phase_before(), phase = program_.phase();
    if (co.events.grasped) {
      ++grasps_;
      if (before == CoachingPhase::rejoining) ++interrupted_;  // a new correction before the rejoin
    }
    if (co.events.released) {
      ++releases_;
      release_time_ = t;
    }
    if (co.events.rejoined) {
      ++rejoins_;
      if (!(co.tank.stiffness.array() >= nominal_k_.array()).all()) ++rejoined_soft_;
      if (release_time_ >= 0) rejoin_time_max_ = std::max(rejoin_time_max_, t - release_time_);
    }
    min_tank_ = std::min(min_tank_, co.tank.tank_energy);
    // The tank's books: T changes by exactly what was stored minus what was drawn.
    if (have_tank_)
      books_error_ = std::max(books_error_, std::abs(co.tank.tank_energy - last_tank_ -
                                                     (co.tank.stored - co.tank.drawn)));
    last_tank_ = co.tank.tank_energy;
    have_tank_ = true;
    // A draw the tank could not pay in full gives T − δ and leaves T at δ (energy_tank.hpp): the
    // eq. 4.27 plan asked for more than was there (the error exceeded the bound of eq. 4.24).
    // Once at δ, the next periods of the interval get nothing (drawn = 0) although the plan's
    // rate at the present error still asks for energy: those count too. T ≥ δ itself is the
    // tank's clamp and proves nothing; this count can be non-zero.
    const bool at_floor = co.tank.tank_energy - tank_floor_ <= kTankFloorRounding;
    const bool asks =
        co.tank.stiffening && !co.tank.waiting && co.tank.rate.dot(co.error.cwiseAbs2()) > 0.0;
    if (at_floor && (co.tank.drawn > 0.0 || asks)) ++limited_draws_;
    // The spring's books: what the stiffness rise of this period puts into the spring at the
    // period's error, ½ Σ Δk_i x̃_i² (eq. 4.25), is what was drawn. Not in a period with a grasp or
    // release (soften() lowers K_d after the update).
    if (!co.events.grasped && !co.events.released) {
      const Vec6 dk = (co.tank.stiffness - co.stiffness).cwiseMax(0.0);
      spring_books_error_ = std::max(spring_books_error_,
                                     std::abs(0.5 * dk.dot(co.error.cwiseAbs2()) - co.tank.drawn));
    }
    const bool soft = !(co.stiffness.array() >= nominal_k_.array()).all();
    if (before == CoachingPhase::rejoining && soft && !co.braking) ++unbraked_soft_;
    if (before == CoachingPhase::correcting) {
      peak_correcting_speed_ =
          std::max(peak_correcting_speed_, co.admittance.velocity.head<3>().norm());
      if (co.braking) braking_time_ += period_;
    }
    max_intervals_ = std::max(max_intervals_, co.tank.intervals);
    const Vec3 x = probe_.tcp_pose().position;
    const Pose& ref = program_.reference().pose;
    if (grasps_ == 0 && !probe_.grasping() &&
        t > s_.coaching.path.lead_time) {  // nobody touches yet
      tcp_error_.add((x - ref.position).norm());
      setpoint_error_.add((co.admittance.setpoint.position - ref.position).norm());
      ref_speed_peak_ = std::max(ref_speed_peak_, program_.reference().velocity.head<3>().norm());
    }
    if (grasps_ > 0 && grasps_ == rejoins_ && phase == CoachingPhase::tracking &&
        !probe_.grasping())
      after_error_.add((x - ref.position).norm());

    const Vec6& F = out.sensing.wrench_tcp_W;
    const double trace[] = {t,
                            static_cast<double>(phase),
                            F[0],
                            F[1],
                            F[2],
                            co.stiffness[0],
                            co.stiffness[2],
                            co.damping[0],
                            co.braking ? 1.0 : 0.0,
                            co.tank.tank_energy,
                            co.admittance.velocity.head<3>().norm(),
                            co.tank.stored,
                            co.tank.drawn};
    trace_.add_row(trace, std::size(trace));
    // signals.csv: the trace's first kSharedChannels, then reference, set-point, TCP, intent.
    if (k_++ % signals_every_ == 0 && signals_->add_row(trace, kSharedChannels)) {
      const Vec3* points[] = {&ref.position, &co.admittance.setpoint.position, &x, &op_.intent()};
      for (std::size_t i = 0; i < std::size(points); ++i)
        for (int a = 0; a < 3; ++a)
          signals_->set(kSharedChannels + 3 * i + static_cast<std::size_t>(a), (*points[i])[a]);
      set_joint_columns(*signals_, kSharedChannels + kPointChannels, cy.measurement->q, dof_);
    }
  }
  /// signals.csv, shared with the run's result.
  std::shared_ptr<const runtime::Recorder> signals() const noexcept { return signals_; }
  const runtime::Recorder& trace() const noexcept { return trace_; }

  int grasps_ = 0, releases_ = 0, rejoins_ = 0, rejoined_soft_ = 0, max_intervals_ = 0,
      interrupted_ = 0;
  long unbraked_soft_ = 0, limited_draws_ = 0;
  double min_tank_ = std::numeric_limits<double>::infinity();
  double books_error_ = 0, spring_books_error_ = 0;  // J, largest over the periods
  double peak_correcting_speed_ = 0, braking_time_ = 0;
  double rejoin_time_max_ = 0;  // s, release to tracking, longest
  double ref_speed_peak_ = 0;   // m/s, reference speed where tcp_error_ is measured, peak
  Accumulator tcp_error_, setpoint_error_, after_error_;

 private:
  const Scenario& s_;
  const CoachingStage& program_;
  const CoachingOperator& op_;
  const runtime::SimProbe& probe_;
  double period_;
  Vec6 nominal_k_;
  double tank_floor_;  // δ, J
  double last_tank_ = 0, release_time_ = -1;
  bool have_tank_ = false;
  long signals_every_, k_ = 0;
  int dof_;
  std::shared_ptr<runtime::Recorder> signals_;
  runtime::Recorder trace_;
};


/// signals.csv columns that feed /plot/interaction (run.mcap and --live).
InteractionFields coaching_interaction_fields(const Scenario& s) {
  return {{{"tank_j", "tank_energy"}, {"stiffness", "stiffness_x"}},
          {{"tank_min_j", s.coaching.controller.coaching.stiffness.tank.min_energy}}};
}

}  // namespace

CoachingRun simulate_coaching(const Scenario& s, bool progress,
                              const std::vector<runtime::Stage*>& stages_before,
                              const std::vector<runtime::Stage*>& stages_after,
                              int worker_latency_periods, const RunOptions* live_options) {
  const model::RobotDescription& robot = s.robot_description;
  const model::ToolDescription& tool = *s.tool_description;
  const CoachingScenario& c = s.coaching;
  const model::Kinematics kin(robot, robot.flange_to_tool_mount() * tool.tcp);
  const Pose X_home = kin.fk(robot.home);
  const Vec3 p_tcp_handle = tool.tcp.inverse() * (tool.handle ? *tool.handle : tool.inertial.com);
  const double period = 1.0 / s.controller_rate;

  CoachingRun run;
  run.tank_floor = c.controller.coaching.stiffness.tank.min_energy;
  // 1. The taught demonstration, encoded as one pose DMP; its rollout is the nominal path.
  std::vector<double> demo_t;
  std::vector<Pose> demo_x;
  const auto m = static_cast<int>(std::lround(c.path.duration * c.path.demo_rate));
  if (!c.demo_times.empty()) {
    demo_t = c.demo_times, demo_x = c.demo_poses;
  } else {
    for (int k = 0; k <= m; ++k) {
      demo_t.push_back(c.path.duration * k / m);
      demo_x.push_back(demo_pose(c.path, X_home, demo_t.back()));
    }
  }
  motion::DmpParams dp = c.segmentation.dmp;
  dp.basis_count = basis_for(c.segmentation, c.path.duration);
  const motion::PoseDmp taught(dp, demo_t, demo_x);
  const NominalPath nominal(taught.rollout(period), c.path.lead_time, period);
  run.nominal = positions(taught.rollout(1.0 / c.record_rate));

  // 2. The cell with the operator grasping at each correction. Wiring: the operator, the
  // program (its joins built on the worker lane, synchronous here with the modelled latency),
  // the ground truth.
  sim::HandBehaviour hand = s.operator_behaviour;
  hand.grasps.clear();
  for (const auto& corr : c.corrections) hand.grasps.emplace_back(corr.start, corr.end);
  sim::Cell cell(robot, tool, s.cell, true, hand);
  runtime::SimRig rig(cell, period, worker_latency_periods);
  CoachingOperator op(c, s.cell.seed, nominal, p_tcp_handle, period, rig.probe, rig.person);
  CoachingStage program(s, nominal, period, rig.lane);
  CoachingTruth truth(s, program, op, rig.probe, period);
  rig.add(stages_before).add(op).add(program).add(truth).add(stages_after);
  const RunOptions* lo = live_options != nullptr && live_options->live != nullptr ? live_options : nullptr;
  std::optional<LiveSignalsTap> live;
  if (lo != nullptr) live.emplace(*lo->live, s, *truth.signals(), coaching_interaction_fields(s));
  const runtime::SimRunStats stats =
      run_with_progress(rig, robot.home, s.name, progress, s.duration,
                        std::lround(s.duration / cell.physics_dt()), {}, 400, lo ? lo->live_pace : 0.0,
                        lo ? lo->live_lateness : nullptr);
  if (lo && lo->live_overruns) *lo->live_overruns = stats.overruns;
  live.reset();  // after the loop's last row: sends the rows left
  const double sim_time = cell.time(), wall = stats.wall_time;
  run.model_xml = cell.mjcf();
  run.joins = program.joins();
  std::vector<double>* traces[] = {
      &run.t,           &run.phase,       &run.force_x,   &run.force_y, &run.force_z,
      &run.stiffness_x, &run.stiffness_z, &run.damping_x, &run.braking, &run.tank,
      &run.speed,       &run.tank_stored, &run.tank_drawn};  // trace_channels() order
  for (std::size_t i = 0; i < std::size(traces); ++i)
    *traces[i] = truth.trace().values(CoachingTruth::trace_channels()[i]);
  run.signals = truth.signals();
  run.events = rig.events;
  // 3. The record, its corrections, and the segmented re-encoding (sec. 4.5.1).
  const motion::TrajectoryRecord& rec = program.record();
  for (std::size_t i = 0; i < rec.size(); ++i) run.executed.push_back(rec.pose(i).position);
  const auto marks = rec.corrections();
  PolylineDistance from_nominal(run.nominal);
  double correction_size = 0;
  for (const auto& mk : marks) {
    run.correction_samples.emplace_back(mk.first, mk.last);
    for (std::size_t i = mk.first; i <= mk.last; ++i)
      correction_size = std::max(correction_size, from_nominal(run.executed[i]));
  }
  std::vector<std::string> failed;
  const double rdt = 1.0 / c.record_rate;
  double fixed_dev = 0, fixed_geo = 0, single_dev = 0, single_geo = 0;
  double changed_manual = 0, changed_baseline = 0, clear_manual = 0, clear_baseline = 0,
         clear_nominal = 0;
  bool replanned = false, compared = false;
  try {
    const motion::SegmentedPath seg(rec, c.segmentation);
    const Pose start = seg.recorded_start(), goal = seg.recorded_goal();
    const motion::ReplannedPath same = seg.replan(start, goal, rdt);
    run.corrected = positions(same.trajectory);
    if (c.replan.shift.norm() > 0) {
      const Pose s2{start.position + c.replan.shift, start.orientation};
      const Pose g2{goal.position + c.replan.shift, goal.orientation};
      const motion::ReplannedPath fixed = seg.replan(s2, g2, rdt);
      const motion::ReplannedPath single =
          motion::reencode_single(rec, c.segmentation, s2, g2, rdt);
      run.replanned_fixed = positions(fixed.trajectory);
      run.replanned_single = positions(single.trajectory);
      PolylineDistance geo_fixed(run.replanned_fixed), geo_single(run.replanned_single);
      const double t0 = rec.time(0);
      for (int i = 0; i < seg.segment_count(); ++i) {
        const auto& sg = seg.segment(i);
        if (!sg.is_correction) continue;
        for (std::size_t j = sg.first; j <= sg.last; ++j) {
          const Vec3& taught_here = rec.pose(j).position;
          const auto kf = std::min(
              fixed.trajectory.size() - 1,
              fixed.segment_begin[static_cast<std::size_t>(i)] +
                  static_cast<std::size_t>(std::lround((rec.time(j) - rec.time(sg.first)) / rdt)));
          const auto ks = std::min(single.trajectory.size() - 1,
                                   static_cast<std::size_t>(std::lround((rec.time(j) - t0) / rdt)));
          fixed_dev =
              std::max(fixed_dev, (fixed.trajectory.pose[kf].position - taught_here).norm());
          single_dev =
              std::max(single_dev, (single.trajectory.pose[ks].position - taught_here).norm());
          fixed_geo = std::max(fixed_geo, geo_fixed(taught_here));
          single_geo = std::max(single_geo, geo_single(taught_here));
        }
      }
      replanned = true;
    }
  } catch (const std::exception& e) {
    failed.push_back(std::string("segmentation of the record failed: ") + e.what());
  }
  // 4. The repulsive baseline around the obstacle (sec. 4.6.4).
  if (c.obstacle.enabled) {
    run.obstacle = X_home.position + c.obstacle.position;
    run.obstacle_radius = c.obstacle.radius;
    const motion::ObstacleCoupling coupling(c.obstacle.coupling);
    run.baseline = positions(motion::rollout_with_obstacles(taught, coupling, {run.obstacle}, rdt));
    clear_nominal = clearance(run.nominal, run.obstacle, c.obstacle.radius);
    clear_baseline = clearance(run.baseline, run.obstacle, c.obstacle.radius);
    changed_baseline = changed_length(run.baseline, run.nominal, c.obstacle.changed_threshold);
    if (!run.corrected.empty()) {
      clear_manual = clearance(run.corrected, run.obstacle, c.obstacle.radius);
      changed_manual = changed_length(run.corrected, run.nominal, c.obstacle.changed_threshold);
      compared = true;
    }
  }

  // Metrics.
  double residual = 0, final_gap = 0, reach = 0, dense_dev = 0;
  bool never_reached = false;
  const double join_eps =
      motion::equivalent_epsilon(c.join.epsilon, c.join_period_ref, c.join_period);
  for (auto& j : run.joins) {
    j.dense_deviation = dense_join_deviation(j, join_eps);
    dense_dev = std::max(dense_dev, j.dense_deviation);
    residual = std::max(residual, j.constraint_residual);
    final_gap = std::max(final_gap, j.final_gap);
    if (j.reach_time < 0) never_reached = true;
    reach = std::max(reach, j.reach_time);
  }
  const double rejoin_max = truth.rejoin_time_max_;
  // Before anybody touches, the TCP lags the reference by the drive's delay (the set-point is on
  // the reference to 1e-3 mm: the F/T noise stays inside the dead-band), so the peak error is
  // the peak speed times the delay (timed_error_budget.hpp).
  const TimedErrorBudget tracking_budget = timed_error_budget(s.cell.servo, truth.ref_speed_peak_);
  const auto& nominal_k = c.controller.coaching.stiffness.nominal;
  auto& mv = run.metrics;
  mv = {
      {"corrections", "corrections configured", static_cast<double>(c.corrections.size()), ""},
      {"grasps_detected", "grasps detected (tracking/rejoining -> correcting)",
       static_cast<double>(truth.grasps_), ""},
      {"releases_detected", "releases detected (correcting -> rejoining)",
       static_cast<double>(truth.releases_), ""},
      {"rejoins", "back to tracking at nominal stiffness (rejoining -> tracking)",
       static_cast<double>(truth.rejoins_), ""},
      {"interrupted_rejoins", "rejoining phases ended by a new grasp (braking damper on)",
       static_cast<double>(truth.interrupted_), ""},
      {"min_tank_energy_j", "lowest tank energy over every period", truth.min_tank_, "J"},
      {"tank_delta_j", "tank lower bound delta", run.tank_floor, "J"},
      {"tank_limited_draws",
       "periods whose stiffening draw the tank could not pay in full (eq. 4.27 plan unpaid)",
       static_cast<double>(truth.limited_draws_), ""},
      {"tank_books_error_j", "largest |T - T_prev - (stored - drawn)| over the periods",
       truth.books_error_, "J"},
      {"spring_books_error_j",
       "largest |1/2 sum dk_i e_i^2 - drawn| over the periods (stiffness rise paid by the tank)",
       truth.spring_books_error_, "J"},
      {"stiffening_intervals_max", "most stiffening intervals after one release (eq. 4.27 steps)",
       static_cast<double>(truth.max_intervals_), ""},
      {"rejoin_time_max_s", "release to tracking, longest", rejoin_max, "s"},
      {"unbraked_soft_periods",
       "rejoining periods below nominal stiffness without the braking damper",
       static_cast<double>(truth.unbraked_soft_), ""},
      {"peak_correcting_speed", "peak TCP set-point speed while correcting",
       truth.peak_correcting_speed_, "m/s"},
      {"braking_time_s", "time with the braking damper on while correcting", truth.braking_time_,
       "s"},
      {"correction_size_mm",
       "largest distance of the executed path from the nominal one in a correction",
       1e3 * correction_size, "mm"},
      {"join_constraint_residual", "eq. 4.30 constraints on the joined path, largest residual",
       residual, "m, rad"},
      {"join_dense_kkt_deviation",
       "joined path to an independent dense KKT solve of eq. 4.30, largest difference", dense_dev,
       "m, rad"},
      {"join_reach_time_max_s",
       fmt::format("joined path within {:g} mm of the retained path after (longest)",
                   1e3 * c.join_tolerance),
       reach, "s"},
      {"join_final_gap_mm", "joined path to retained path at its end, largest", 1e3 * final_gap,
       "mm"},
      {"tracking_tcp_error_max_mm", "TCP to reference while tracking, before anybody touches, max",
       1e3 * truth.tcp_error_.peak, "mm"},
      {"tracking_tcp_error_limit_mm",
       "limit of the tracking error from the drive delay (peak reference speed x delay + margin)",
       1e3 * tracking_budget.limit, "mm"},
      {"tracking_reference_speed_max",
       "reference speed while tracking, before anybody touches, max", truth.ref_speed_peak_, "m/s"},
      {"tracking_setpoint_error_max_mm",
       "set-point to reference while tracking, before anybody touches, max",
       1e3 * truth.setpoint_error_.peak, "mm"},
      {"after_rejoin_tcp_error_max_mm",
       "TCP to reference while tracking after the last rejoin, max", 1e3 * truth.after_error_.peak,
       "mm"},
      {"replan_shift_mm", "start and goal shift", 1e3 * c.replan.shift.norm(), "mm"},
      {"replan_fixed_deviation_mm",
       "segmented DMPs: correction segment from where it was taught (same time), max",
       1e3 * fixed_dev, "mm"},
      {"replan_fixed_distance_mm", "segmented DMPs: correction points to the replanned path, max",
       1e3 * fixed_geo, "mm"},
      {"replan_single_deviation_mm",
       "one DMP re-encoded: correction segment from where it was taught (same time), max",
       1e3 * single_dev, "mm"},
      {"replan_single_distance_mm",
       "one DMP re-encoded: correction points to the replanned path, max", 1e3 * single_geo, "mm"},
      {"manual_changed_length_m",
       fmt::format("manual correction: length of the nominal path changed (> {:g} mm off)",
                   1e3 * c.obstacle.changed_threshold),
       changed_manual, "m"},
      {"baseline_changed_length_m",
       fmt::format("repulsive coupling term: length of the nominal path changed (> {:g} mm off)",
                   1e3 * c.obstacle.changed_threshold),
       changed_baseline, "m"},
      {"manual_clearance_mm", "manual correction: clearance to the obstacle", 1e3 * clear_manual,
       "mm"},
      {"baseline_clearance_mm", "repulsive coupling term: clearance to the obstacle",
       1e3 * clear_baseline, "mm"},
      {"nominal_clearance_mm", "nominal path: clearance to the obstacle", 1e3 * clear_nominal,
       "mm"},
      {"fault_events", "controller fault events",
       static_cast<double>(program.controller().event_count()), ""},
      {"sim_time_s", "simulated time", sim_time, "s"},
      {"wall_time_s", "wall-clock time", wall, "s"},
      {"real_time_factor", "real-time factor", sim_time / std::max(wall, 1e-9), "x"},
  };
  if (!replanned)
    mv.erase(std::remove_if(mv.begin(), mv.end(),
                            [](const MetricValue& v) { return v.key.rfind("replan_", 0) == 0; }),
             mv.end());
  if (!c.obstacle.enabled)
    mv.erase(std::remove_if(mv.begin(), mv.end(),
                            [](const MetricValue& v) {
                              return v.key.find("clearance") != std::string::npos ||
                                     v.key.find("changed_length") != std::string::npos;
                            }),
             mv.end());

  // Checks (acceptance of issue 5).
  const auto n_corr = static_cast<int>(c.corrections.size());
  if (truth.grasps_ != n_corr)
    failed.push_back(fmt::format("{} grasps detected for {} corrections", truth.grasps_, n_corr));
  if (truth.releases_ != n_corr)
    failed.push_back(
        fmt::format("{} releases detected for {} corrections", truth.releases_, n_corr));
  // Tank (T >= delta is the tank's own clamp, so it is reported, not checked): every period's
  // books close, the stiffness rise is what was paid for, and the eq. 4.27 plan was always paid.
  // 1e-9 J: the sums are of O(1 J) terms, each rounded to ~1e-16 J, over 1e4 periods at most.
  if (truth.books_error_ > kBooksTolerance)
    failed.push_back(fmt::format("tank books off by {:.3g} J in a period (> {:g} J)",
                                 truth.books_error_, kBooksTolerance));
  if (truth.spring_books_error_ > kBooksTolerance)
    failed.push_back(fmt::format("stiffness rise and energy drawn differ by {:.3g} J (> {:g} J)",
                                 truth.spring_books_error_, kBooksTolerance));
  if (truth.limited_draws_ > 0)
    failed.push_back(fmt::format(
        "{} stiffening draws the tank could not pay in full (the eq. 4.27 plan was unpaid)",
        truth.limited_draws_));
  // Stiffness back to nominal after every release, or the braking damper on until it is.
  if (truth.rejoined_soft_ > 0)
    failed.push_back(fmt::format("{} rejoins below nominal stiffness", truth.rejoined_soft_));
  if (truth.unbraked_soft_ > 0)
    failed.push_back(
        fmt::format("{} rejoining periods below nominal stiffness without the braking damper",
                    truth.unbraked_soft_));
  // A run may end while the stiffness is still coming back, as long as the braking damper is on.
  const bool still_braking =
      program.phase() == CoachingPhase::rejoining && !run.braking.empty() &&
      run.braking.back() > 0.5 &&
      !(program.controller().coaching().stiffness().stiffness().array() >= nominal_k.array()).all();
  if (truth.rejoins_ + truth.interrupted_ + (still_braking ? 1 : 0) < truth.releases_)
    failed.push_back(fmt::format(
        "{} releases but only {} rejoins at nominal stiffness ({} interrupted by a grasp)",
        truth.releases_, truth.rejoins_, truth.interrupted_));
  if (static_cast<int>(run.joins.size()) != truth.releases_)
    failed.push_back(
        fmt::format("{} joined paths for {} releases", run.joins.size(), truth.releases_));
  // The constraints of eq. 4.30 hold by construction (the solver assigns the first two samples);
  // the optimum itself is checked against the dense solve. Both solves are exact up to rounding
  // amplified by cond(I + eps D'D) <= 1 + 16 eps = 2.6e7 (eps = 2 at 0.3 s carried to 10 ms):
  // 2.6e7 x 2.2e-16 x ~1 m = 6e-9 m, hence 1e-8 (measured 2.2e-10 to 3.5e-10 on the shipped
  // scenarios, seeds 1-5).
  if (dense_dev > kDenseJoinTolerance)
    failed.push_back(fmt::format(
        "joined path differs from the dense KKT solve of eq. 4.30 by {:.3g} (> {:g} m, rad)",
        dense_dev, kDenseJoinTolerance));
  // Every join gets within join_tolerance of the retained path and stays (the program's "on the
  // path"), and ends on it: the last sample as close as the scenario says.
  if (never_reached)
    failed.push_back(fmt::format("a joined path never stays within {:g} mm of the retained path",
                                 1e3 * c.join_tolerance));
  if (1e3 * final_gap > c.max_join_final_gap_mm)
    failed.push_back(fmt::format("a joined path ends {:.4f} mm from the retained path (> {:g} mm)",
                                 1e3 * final_gap, c.max_join_final_gap_mm));
  if (truth.tcp_error_.peak > tracking_budget.limit)
    failed.push_back(fmt::format(
        "tracking error {:.3f} mm > {:.3f} mm (the drive's delay at the peak speed) before the "
        "first grasp",
        1e3 * truth.tcp_error_.peak, 1e3 * tracking_budget.limit));
  if (program.controller().event_count() > 0)
    failed.push_back(fmt::format("{} controller fault events ({})",
                                 program.controller().event_count(), rig.events.first(CoachingStage::kFaultEvent, 5)));
  if (program.failed_joins() > 0)
    failed.push_back(fmt::format("{} joined paths could not be built", program.failed_joins()));
  if (replanned) {
    if (1e3 * fixed_dev > c.replan.max_fixed_deviation_mm)
      failed.push_back(fmt::format("segmented replan moves the correction by {:.3f} mm (> {:g} mm)",
                                   1e3 * fixed_dev, c.replan.max_fixed_deviation_mm));
    if (single_dev < c.replan.min_single_fraction * c.replan.shift.norm())
      failed.push_back(
          fmt::format("single re-encoding moves the correction by {:.1f} mm only (< {:g} x the "
                      "{:.0f} mm shift)",
                      1e3 * single_dev, c.replan.min_single_fraction, 1e3 * c.replan.shift.norm()));
  }
  if (compared) {
    if (!(changed_baseline > changed_manual))
      failed.push_back(fmt::format(
          "the repulsive term changes {:.3f} m of path, the manual correction {:.3f} m: not longer",
          changed_baseline, changed_manual));
    if (clear_manual <= 0)
      failed.push_back(fmt::format("the corrected path hits the obstacle (clearance {:.1f} mm)",
                                   1e3 * clear_manual));
  }
  run.failed_checks = failed;
  return run;
}

namespace {

std::vector<double> coord(const std::vector<Vec3>& p, int axis) {
  std::vector<double> v;
  v.reserve(p.size());
  for (const auto& x : p) v.push_back(x[axis]);
  return v;
}

Series path_series(const std::string& label, const std::vector<Vec3>& p, int a, int b) {
  return {label, coord(p, a), coord(p, b)};
}

Series circle_series(const std::string& label, const Vec3& o, double r, int a, int b) {
  Series s{label, {}, {}};
  for (int i = 0; i <= 64; ++i) {
    const double th = 2 * M_PI * i / 64;
    s.x.push_back(o[a] + r * std::cos(th));
    s.y.push_back(o[b] + r * std::sin(th));
  }
  return s;
}

Series marker(const std::string& label, const Vec3& p, int a, int b, double size) {
  // A small cross: the plots draw lines, so a point is drawn as two short strokes.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {label,
          {p[a] - size, p[a] + size, nan, p[a], p[a]},
          {p[b], p[b], nan, p[b] - size, p[b] + size}};
}

/// The world axis (other than `a`) along which `v` is largest.
int main_axis(const Vec3& v, int a) {
  int best = a == 0 ? 1 : 0;
  for (int k = 0; k < 3; ++k)
    if (k != a && std::abs(v[k]) > std::abs(v[best])) best = k;
  return best;
}

/// The world axis (other than `a`) along which `pts` spread most.
int widest_axis(const std::vector<Vec3>& pts, int a) {
  int best = a == 0 ? 1 : 0;
  double spread = -1;
  for (int k = 0; k < 3; ++k) {
    if (k == a || pts.empty()) continue;
    double lo = 1e9, hi = -1e9;
    for (const auto& p : pts) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    if (hi - lo > spread) spread = hi - lo, best = k;
  }
  return best;
}

const char* kAxis[3] = {"x", "y", "z"};

}  // namespace

RunResult run_coaching(const Scenario& s, const RunOptions& o) {
  const CoachingRun run =
      simulate_coaching(s, o.progress, o.stages_before, o.stages_after, o.worker_latency_periods, &o);
  RunResult r;
  r.scenario = s.name;
  r.metrics = run.metrics;
  r.failed_checks = run.failed_checks;
  r.folder = start_run_folder(o, s, run.model_xml);
  write_summary(r);
  run.signals->write_csv(r.folder / "signals.csv");
  run.events.write_csv(r.folder / "events.csv");
  write_run_mcap(r.folder, s, {run.signals.get(), &run.events, coaching_interaction_fields(s)});

  // Shaded: correcting (phase 1); the rejoining phases are in the phase trace.
  std::vector<std::pair<double, double>> bands;
  for (std::size_t i = 0; i < run.t.size(); ++i)
    if (run.phase[i] == 1.0) {
      if (bands.empty() || run.phase[i - 1] != 1.0) bands.push_back({run.t[i], run.t[i]});
      bands.back().second = run.t[i];
    }
  const std::vector<double> delta(run.t.size(), run.tank_floor);
  std::vector<std::string> figures;
  write_svg(
      r.folder / "coaching_signals.svg",
      render_svg_stack(
          {{"Contact force (world, about the TCP; dead-banded estimate); shaded: correcting",
            "time [s]",
            "force [N]",
            {{"Fx", run.t, run.force_x}, {"Fy", run.t, run.force_y}, {"Fz", run.t, run.force_z}},
            bands},
           {"Stiffness K_d (fig. 4.4)",
            "time [s]",
            "stiffness [N/m]",
            {{"k_x", run.t, run.stiffness_x}, {"k_z", run.t, run.stiffness_z}},
            bands},
           {"Damping D + B(t): the braking damper (eq. 4.29, fig. 4.4)",
            "time [s]",
            "damping [N s/m]",
            {{"d_x", run.t, run.damping_x}},
            bands},
           {"Energy tank (eq. 4.11, fig. 4.5); never below delta",
            "time [s]",
            "energy [J]",
            {{"T", run.t, run.tank}, {"delta", run.t, delta}},
            bands},
           {"Set-point speed and phase (0 tracking, 1 correcting, 2 rejoining)",
            "time [s]",
            "[m/s], [-]",
            {{"speed", run.t, run.speed}, {"phase", run.t, run.phase}},
            bands}}));
  figures.push_back("coaching_signals.svg");

  // Fig. 4.6: the joined path of each release against the retained path, in the plane of the
  // path's main direction and the correction's.
  const auto& corrections = s.coaching.corrections;
  const int a = widest_axis(run.nominal, -1);
  const int b =
      corrections.empty() ? widest_axis(run.nominal, a) : main_axis(corrections.front().offset, a);
  std::vector<PlotSpec> joins;
  for (std::size_t k = 0; k < run.joins.size(); ++k) {
    const auto& j = run.joins[k];
    const int bk = k < corrections.size() ? main_axis(corrections[k].offset, a) : b;
    std::vector<Vec3> opt, rtn, cr;
    for (const auto& X : j.joined) opt.push_back(X.position);
    for (const auto& X : j.retained) rtn.push_back(X.position);
    if (k < run.correction_samples.size())
      for (std::size_t i = run.correction_samples[k].first; i <= run.correction_samples[k].second;
           ++i)
        cr.push_back(run.executed[i]);
    joins.push_back(
        {fmt::format("Correction {}: joined path (eq. 4.30) from the release point (fig. 4.6)",
                     k + 1),
         fmt::format("{} [m]", kAxis[a]),
         fmt::format("{} [m]", kAxis[bk]),
         {path_series("correction", cr, a, bk), path_series("joined path", opt, a, bk),
          path_series("retained path", rtn, a, bk),
          marker("release point", j.release.position, a, bk, 0.004),
          marker("corresp. point", j.corresponding.position, a, bk, 0.004)},
         {}});
  }
  if (!joins.empty()) {
    write_svg(r.folder / "join.svg", render_svg_stack(joins));
    figures.push_back("join.svg");
  }
  // Fig. 4.7: initial vs modified path, in two projections.
  std::vector<PlotSpec> paths;
  for (int other : {b, 3 - a - b}) {
    std::vector<Series> ser = {path_series("taught", run.nominal, a, other),
                               path_series("executed", run.executed, a, other)};
    if (!run.corrected.empty()) ser.push_back(path_series("re-encoded", run.corrected, a, other));
    if (run.obstacle_radius > 0)
      ser.push_back(circle_series("obstacle", run.obstacle, run.obstacle_radius, a, other));
    paths.push_back(
        {fmt::format("Taught and modified path, world {}-{} (fig. 4.7)", kAxis[a], kAxis[other]),
         fmt::format("{} [m]", kAxis[a]),
         fmt::format("{} [m]", kAxis[other]),
         ser,
         {}});
  }
  write_svg(r.folder / "paths.svg", render_svg_stack(paths));
  figures.push_back("paths.svg");
  // Fig. 4.8: new start and goal.
  if (!run.replanned_fixed.empty()) {
    std::vector<Series> ser = {path_series("corrected path", run.corrected, a, b),
                               path_series("segmented DMPs", run.replanned_fixed, a, b),
                               path_series("one DMP", run.replanned_single, a, b)};
    if (run.obstacle_radius > 0)
      ser.push_back(circle_series("obstacle", run.obstacle, run.obstacle_radius, a, b));
    write_svg(r.folder / "replan.svg",
              render_svg_plot(
                  {fmt::format("New start and goal (fig. 4.8), world {}-{}", kAxis[a], kAxis[b]),
                   fmt::format("{} [m]", kAxis[a]),
                   fmt::format("{} [m]", kAxis[b]),
                   ser,
                   {}}));
    figures.push_back("replan.svg");
  }
  // Fig. 4.9: manual correction vs repulsive coupling term.
  if (!run.baseline.empty()) {
    write_svg(
        r.folder / "baseline.svg",
        render_svg_plot({fmt::format("Manual correction vs repulsive term (fig. 4.9), world {}-{}",
                                     kAxis[a], kAxis[b]),
                         fmt::format("{} [m]", kAxis[a]),
                         fmt::format("{} [m]", kAxis[b]),
                         {path_series("nominal path", run.nominal, a, b),
                          path_series("manual correction", run.corrected, a, b),
                          path_series("repulsive term", run.baseline, a, b),
                          circle_series("obstacle", run.obstacle, run.obstacle_radius, a, b)},
                         {}}));
    figures.push_back("baseline.svg");
  }
  write_run_report(
      r, s.description, "Files: signals.csv, events.csv (the controller's faults), run.mcap (Foxglove/Lichtblick), config.yaml, summary.json, model.xml.",
      {{"Coaching",
        "As thesis figs. 4.4-4.9: force, stiffness, braking damper, tank; joined paths; taught and "
        "modified paths; new start and goal; manual correction vs repulsive term.",
        figures}});
  return r;
}

}  // namespace tandem::app
