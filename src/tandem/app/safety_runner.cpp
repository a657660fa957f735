#include "tandem/app/safety_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "tandem/app/log_channels.hpp"
#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/run_log.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/safety_person_stage.hpp"
#include "tandem/app/safety_cell.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/app/safety_tracking_source.hpp"
#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/app/scene_log.hpp"
#include "tandem/app/scene_svg.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_cover.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/log_channel.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/recorder_tap.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/sim/cell.hpp"
#include "tandem/sim/mujoco_clearance.hpp"

namespace tandem::app {

namespace {

/// One run's figures (one method, one person).
struct RunStats {
  std::string method;
  int seed = 0;
  double min_clearance = kInf;  ///< true robot-human surface distance, m
  double time_below_ds = 0.0;   ///< s with the true clearance below D_s
  double cycles = 0.0;          ///< path cycles completed (nominal time / cycle time)
  double deviation_max = 0.0;   ///< executed tip from the nominal path, m
  double deviation_rms = 0.0;
  long infeasible_cycles = 0;    ///< safety-layer cycles in the fallback (QP infeasible)
  long stop_cycles = 0;          ///< cycles stopping because the human was unknown
  long constrained_cycles = 0;   ///< cycles with an active barrier (cbf) or a slowed speed (ssm)
  double fused_error_rms = 0.0;  ///< fused joint positions against the truth, m
  double fused_error_max = 0.0;
  double occluded_error_max = 0.0;     ///< same, while one camera is occluded
  double lost_speed_max = 0.0;         ///< tip speed 0.5 s after both cameras lost the person, m/s
  double speed_before_lost = 0.0;      ///< tip speed in the 0.5 s before they lose the person, m/s
  long unknown_missed = 0;             ///< cycles both cameras were blind but the person "known"
  long protective_stops = 0;           ///< SSM red-zone cycles
  double min_hand_clearance = kInf;    ///< true clearance to the reaching hand and forearm, m
  double min_clearance_mujoco = kInf;  ///< MuJoCo's robot/tool geoms to the true person, m
  long guarded_cycles = 0;             ///< cycles with a body part guarded by its grown capsule
  long guard_unknown_cycles = 0;       ///< cycles the guard's growth limit made the person unknown
  double max_growth = 0.0;             ///< largest growth of a guarded part, m
  /// m, how far the true part sticks out of its guarded capsule (its end points' distance to
  /// the guarded axis minus the guarded radius less the true radius); <= 0 while the guard's
  /// assumption (speed and acceleration bounds, fused-velocity error) holds. -inf: never guarded.
  double max_guard_escape = -kInf;
  double t_max_guard_escape = 0.0;  ///< s, when it happened
  /// m, the same from each scripted occlusion's begin to 1 s after its end (the part it hides
  /// lost, settling and seen again; not the walk-in, where the fused body lags the truth by more
  /// than the tracking margin whether guarded or not). -inf: none or never guarded then.
  double max_occlusion_guard_escape = -kInf;
  double t_min_clearance = 0.0;  ///< s, when the closest approach happened
  JointVec q_at_min;             ///< robot at the closest approach
  std::array<Vec3, model::kSkeletonJoints> human_at_min{};
  bool feasible() const { return infeasible_cycles == 0; }
};

/// Ground truth against what the safety layer did, each period after it: the measured robot's
/// true capsules and MuJoCo's distance to the true person, the tip against the nominal path,
/// the fusion's error, the guard's escape, the stop checks while both cameras are blind, and
/// the 50 Hz trace. Robot and person come through the SimProbe and the person stage only.
class SafetyTruth : public runtime::Stage {
 public:
  SafetyTruth(const SafetyScenario& s, const std::string& method, int seed,
              const model::Kinematics& kin, const std::vector<safety::RobotCapsuleSpec>& tool,
              const model::HumanModel& human, const std::string& cell_mjcf, double duration,
              const runtime::SimProbe& probe, const SafetyPersonStage& person,
              const PickPlaceSource& source, const SafetyStage& safety)
      : s_(s),
        kin_(kin),
        probe_(probe),
        person_(person),
        source_(source),
        safety_(safety),
        truth_body_(kin, tool),
        mujoco_(cell_mjcf, kin.dof(), human, s.mujoco_margin),
        path_distance_(source.path().sample(0.005)),
        every_(std::max(1L, std::lround(1.0 / (s.filter.period * 50.0)))),  // 50 Hz traces
        trace_(std::make_unique<runtime::Recorder>(
            std::vector<std::string>{"t", "clearance_m", "clearance_estimated_m",
                                     "clearance_mujoco_m", "rate", "cycles", "mode", "hand_error_m",
                                     "guarded_parts", "tip_x", "tip_y", "tip_z", "ref_x", "ref_y",
                                     "ref_z"},
            static_cast<std::size_t>(duration / s.filter.period) /
                    static_cast<std::size_t>(every_) +
                4)),
        scene_(std::make_unique<runtime::Recorder>(
            scene_columns(kin.dof()),
            static_cast<std::size_t>(duration / s.filter.period) /
                    static_cast<std::size_t>(every_) +
                4)) {
    stats_.method = method;
    stats_.seed = seed;
  }
  const char* name() const noexcept override { return "safety_truth"; }

  void update(runtime::Cycle& c) noexcept override {
    const double t = c.time, dt = s_.filter.period;
    const TrackedPerson& seen = safety_.person();  // what the safety layer was given
    const model::SkeletonFrame& truth_frame = person_.frame();
    const model::HumanBody& true_body = person_.body();
    if (!s_.perfect_tracking) track_error(t, truth_frame, seen.fused);
    if (seen.guarded_parts > 0) ++stats_.guarded_cycles;
    if (seen.guard_tripped) ++stats_.guard_unknown_cycles;
    stats_.max_growth = std::max(stats_.max_growth, seen.max_growth);
    bool scripted = false;  // within a scripted occlusion or the second after it
    for (const auto& o : s_.occlusions) scripted = scripted || (t >= o.begin && t <= o.end + 1.0);
    for (std::size_t i = 0; i < seen.body.parts.size(); ++i) {
      const model::BodyCapsule& g = seen.body.parts[i];
      const model::BodyCapsule& tr = true_body.parts[i];
      if (!g.guarded || !tr.usable) continue;
      for (const Vec3& x : {tr.capsule.a, tr.capsule.b}) {
        const double d = model::closest_point_on_segment(x, g.capsule.a, g.capsule.b).distance;
        const double e = d - (g.capsule.radius - tr.capsule.radius);
        if (e > stats_.max_guard_escape) {
          stats_.max_guard_escape = e;
          stats_.t_max_guard_escape = t;
        }
        if (scripted)
          stats_.max_occlusion_guard_escape = std::max(stats_.max_occlusion_guard_escape, e);
      }
    }

    // The measured robot against the true person.
    const auto hand = static_cast<std::size_t>(model::index(
        s_.person.right_hand ? model::BodyPart::hand_right : model::BodyPart::hand_left));
    const JointVec q_true = probe_.true_q();
    truth_body_.update(q_true, JointVec::Zero(kin_.dof()));
    double clearance = kInf, hand_clearance = kInf;
    for (int k = 0; k < truth_body_.size(); ++k)
      for (std::size_t j = 0; j < true_body.parts.size(); ++j) {
        const auto& part = true_body.parts[j];
        if (!part.usable) continue;
        const double d =
            model::capsule_distance(truth_body_.capsule(k).capsule, part.capsule).distance;
        clearance = std::min(clearance, d);
        if (j == hand || j + 1 == hand) hand_clearance = std::min(hand_clearance, d);  // + forearm
      }
    stats_.min_hand_clearance = std::min(stats_.min_hand_clearance, hand_clearance);
    // The independent figure: MuJoCo's kinematics and distances, the real tool shapes.
    const double clearance_mujoco = mujoco_.distance(q_true, truth_frame);
    stats_.min_clearance_mujoco = std::min(stats_.min_clearance_mujoco, clearance_mujoco);
    if (clearance < stats_.min_clearance) {
      stats_.min_clearance = clearance;
      stats_.t_min_clearance = t;
      stats_.q_at_min = q_true;
      stats_.human_at_min = truth_frame.position;
    }
    if (clearance < s_.filter.barriers.barrier.safety_distance) stats_.time_below_ds += dt;
    const Vec3 tip = truth_body_.tip_pose().position;
    const double dev = path_distance_(tip);
    stats_.deviation_max = std::max(stats_.deviation_max, dev);
    dev_sq_ += dev * dev;
    ++ticks_;
    // Both cameras blind (the scenario's windows, not the fusion's verdict): after the fusion's
    // camera timeout the person must be unknown, and 0.5 s later the robot at rest.
    const double speed = ticks_ > 1 ? (tip - last_tip_).norm() / dt : 0.0;
    for (const auto& o : s_.occlusions) {
      if (o.camera >= 0 || !o.joints.empty()) continue;
      const double timeout = s_.fusion.camera_timeout + 0.05;
      if (t >= o.begin + timeout && t <= o.end && seen.known) ++stats_.unknown_missed;
      if (t >= o.begin + timeout + 0.5 && t <= o.end)
        stats_.lost_speed_max = std::max(stats_.lost_speed_max, speed);
      if (t >= o.begin - 0.5 && t < o.begin)
        stats_.speed_before_lost = std::max(stats_.speed_before_lost, speed);
    }
    last_tip_ = tip;
    if (ticks_ % every_ == 1 || every_ == 1) {
      const Vec3& ref = source_.point().position;
      const double row[] = {t,
                            clearance,
                            safety_.estimated_clearance(),
                            clearance_mujoco,
                            source_.rate(),
                            source_.cycles(),
                            static_cast<double>(safety_.mode()),
                            hand_error_,
                            static_cast<double>(seen.guarded_parts),
                            tip.x(),
                            tip.y(),
                            tip.z(),
                            ref.x(),
                            ref.y(),
                            ref.z()};
      trace_->add_row(row, std::size(row));
      // run.mcap's scene: the measured joint angles and the true skeleton at the same instant.
      if (scene_->new_row()) {
        std::size_t col = 0;
        scene_->set(col++, t);
        for (int j = 0; j < kin_.dof(); ++j) scene_->set(col++, q_true[j]);
        for (int j = 0; j < model::kSkeletonJoints; ++j) {
          const auto jj = static_cast<std::size_t>(j);
          const bool valid = truth_frame.valid[jj];
          for (int a = 0; a < 3; ++a) scene_->set(col++, truth_frame.position[jj][a]);
          scene_->set(col++, valid ? 1.0 : 0.0);
        }
      }
      // Visible to a live tap now, not only at the next row (atomic stores; nothing else changes).
      trace_->commit();
      scene_->commit();
    }
  }

  RunStats finish() {
    const SafetyCounters& n = safety_.counters();
    stats_.infeasible_cycles = n.infeasible;
    stats_.stop_cycles = n.stops;
    stats_.constrained_cycles = n.constrained;
    stats_.protective_stops = n.protective_stops;
    stats_.cycles = source_.cycles();
    stats_.deviation_rms = ticks_ ? std::sqrt(dev_sq_ / static_cast<double>(ticks_)) : 0.0;
    stats_.fused_error_rms = err_n_ ? std::sqrt(err_sq_ / static_cast<double>(err_n_)) : 0.0;
    trace_->commit();
    scene_->commit();
    return stats_;
  }
  /// The 50 Hz trace (moved out; call after finish()).
  std::unique_ptr<runtime::Recorder> take_trace() { return std::move(trace_); }
  /// The trace and the scene while they record (the live tap reads their committed rows).
  const runtime::Recorder& trace() const { return *trace_; }
  const runtime::Recorder& scene() const { return *scene_; }
  /// The 50 Hz scene rows (t, q_1..q_n, then x, y, z, valid of each skeleton joint), for run.mcap.
  std::unique_ptr<runtime::Recorder> take_scene() { return std::move(scene_); }
  static std::vector<std::string> scene_columns(int dof) {
    std::vector<std::string> c = {"t"};
    for (int j = 0; j < dof; ++j) c.push_back(fmt::format("q_{}", j + 1));
    for (int j = 0; j < model::kSkeletonJoints; ++j)
      for (const char* a : {"x", "y", "z", "valid"}) c.push_back(fmt::format("joint{}_{}", j, a));
    return c;
  }

 private:
  bool occluded(double t) const {
    for (const auto& o : s_.occlusions)
      if (t >= o.begin && t <= o.end) return true;
    return false;
  }

  void track_error(double t, const model::SkeletonFrame& truth,
                   const estimation::FusedSkeleton& fused) {
    double worst = 0.0;
    for (int j = 0; j < model::kSkeletonJoints; ++j) {
      if (!fused.joints[j].valid) continue;
      const double e = (fused.joints[j].position - truth.position[j]).norm();
      err_sq_ += e * e;
      ++err_n_;
      worst = std::max(worst, e);
    }
    stats_.fused_error_max = std::max(stats_.fused_error_max, worst);
    if (occluded(t)) stats_.occluded_error_max = std::max(stats_.occluded_error_max, worst);
    const int hand = model::index(s_.person.right_hand ? model::SkeletonJoint::hand_right
                                                       : model::SkeletonJoint::hand_left);
    hand_error_ = fused.joints[hand].valid
                      ? (fused.joints[hand].position - truth.position[hand]).norm()
                      : NAN;
  }

  const SafetyScenario& s_;
  const model::Kinematics& kin_;
  const runtime::SimProbe& probe_;
  const SafetyPersonStage& person_;
  const PickPlaceSource& source_;
  const SafetyStage& safety_;
  safety::RobotBody truth_body_;
  sim::MujocoClearance mujoco_;
  PolylineDistance path_distance_;
  long every_, ticks_ = 0;
  std::unique_ptr<runtime::Recorder> trace_;
  std::unique_ptr<runtime::Recorder> scene_;
  RunStats stats_;
  double dev_sq_ = 0.0, err_sq_ = 0.0, hand_error_ = NAN;
  long err_n_ = 0;
  Vec3 last_tip_{Vec3::Zero()};
};

/// `--live`: the run's rows as the messages run.mcap gets for them (write_safety_log's
/// /plot/safety, the mode-change /events, SceneLog's /scene, /tf and /capsules), to the live
/// sink while the run records them: a RecorderTap thread on the scene recorder (committed after
/// the trace, so its row i means the trace's row i is there too); the loop is untouched. Only
/// the closest-approach event, known at the end, is not streamed. Stops and sends the rows left
/// when destroyed: after SafetyTruth::finish() committed the last ones. It has a Kinematics of
/// its own: a Kinematics keeps scratch space (KDL arrays), so sharing the run's from this
/// thread would race with the loop and change the run.
class LiveSafetyTap {
 public:
  LiveSafetyTap(runtime::LogSink& sink, const runtime::Recorder& trace,
                const runtime::Recorder& scene, const model::RobotDescription& robot,
                const Pose& X_flange_tcp, const std::vector<safety::RobotCapsuleSpec>& tool,
                const model::HumanModel& human, const std::vector<Vec3>& nominal, double d_s)
      : trace_(trace),
        kin_(robot, X_flange_tcp),
        human_(human),
        d_s_(d_s),
        people_(1),
        frames_(log_, &kin_, tool, d_s),
        tap_(scene, [this](const runtime::Recorder& r, std::size_t i) { row(r, i); }) {
    log_.forward_to(&sink, /*keep=*/false);
    log_.add_channel(log_channel(Topic::safety_plot));
    log_.add_channel(log_channel(Topic::events));
    frames_.set_nominal_path(nominal);
    t_ = trace.channel("t"), clearance_ = trace.channel("clearance_m");
    mujoco_ = trace.channel("clearance_mujoco_m"), rate_ = trace.channel("rate");
    mode_ = trace.channel("mode");
    tap_.start();
  }
  ~LiveSafetyTap() { tap_.stop(); }
  LiveSafetyTap(const LiveSafetyTap&) = delete;
  LiveSafetyTap& operator=(const LiveSafetyTap&) = delete;

 private:
  void row(const runtime::Recorder& scene, std::size_t i) {
    const runtime::Recorder& tr = trace_;
    const double time = tr.at(i, t_), m = tr.at(i, mode_);
    log_.add(Topic::safety_plot, time,
             safety_plot_message(time, tr.at(i, clearance_), tr.at(i, mujoco_), d_s_, tr.at(i, rate_), m));
    if (m != previous_mode_ && std::isfinite(m))
      log_.add(Topic::events, time,
               event_message(time, "mode",
                             std::string(safety::to_string(
                                 static_cast<safety::SafetyMode>(std::lround(m))))));
    previous_mode_ = m;
    std::size_t c = 0;
    const double t_scene = scene.at(i, c++);
    JointVec q(kin_.dof());
    for (int j = 0; j < kin_.dof(); ++j) q[j] = scene.at(i, c++);
    for (std::size_t j = 0; j < frame_.position.size(); ++j, c += 4) {
      frame_.position[j] = {scene.at(i, c), scene.at(i, c + 1), scene.at(i, c + 2)};
      frame_.valid[j] = scene.at(i, c + 3) > 0.5;
    }
    model::build_human_body(human_, frame_, nullptr, people_[0]);
    frames_.add(t_scene, q, Vec3::Zero(), people_);
  }

  const runtime::Recorder& trace_;
  const model::Kinematics kin_;
  const model::HumanModel& human_;
  double d_s_;
  std::size_t t_ = 0, clearance_ = 0, mujoco_ = 0, rate_ = 0, mode_ = 0;
  double previous_mode_ = NAN;
  model::SkeletonFrame frame_;
  std::vector<model::HumanBody> people_;
  RunLog log_;
  SceneLog frames_;
  runtime::RecorderTap tap_;
};

struct MethodSummary {
  std::string method;
  double min_clearance = kInf, min_clearance_feasible = kInf;
  double time_below_ds = 0.0, cycles = 0.0, deviation_max = 0.0, deviation_rms = 0.0;
  long infeasible_cycles = 0, stop_cycles = 0, constrained_cycles = 0;
  int runs = 0, feasible_runs = 0;
  double lost_speed_max = 0.0, speed_before_lost = 0.0;
  long unknown_missed = 0, protective_stops = 0;
  double min_hand_clearance = kInf, min_clearance_mujoco = kInf, max_growth = 0.0;
  long guarded_cycles = 0, guard_unknown_cycles = 0;
  double max_guard_escape = -kInf, max_occlusion_guard_escape = -kInf;
};

MethodSummary summarise(const std::string& method, const std::vector<RunStats>& all) {
  MethodSummary m;
  m.method = method;
  for (const auto& r : all) {
    if (r.method != method) continue;
    ++m.runs;
    m.min_clearance = std::min(m.min_clearance, r.min_clearance);
    if (r.feasible()) {
      ++m.feasible_runs;
      m.min_clearance_feasible = std::min(m.min_clearance_feasible, r.min_clearance);
    }
    m.time_below_ds += r.time_below_ds;
    m.cycles += r.cycles;
    m.deviation_max += r.deviation_max;
    m.deviation_rms += r.deviation_rms;
    m.infeasible_cycles += r.infeasible_cycles;
    m.stop_cycles += r.stop_cycles;
    m.constrained_cycles += r.constrained_cycles;
    m.lost_speed_max = std::max(m.lost_speed_max, r.lost_speed_max);
    m.speed_before_lost = std::max(m.speed_before_lost, r.speed_before_lost);
    m.unknown_missed += r.unknown_missed;
    m.protective_stops += r.protective_stops;
    m.min_hand_clearance = std::min(m.min_hand_clearance, r.min_hand_clearance);
    m.min_clearance_mujoco = std::min(m.min_clearance_mujoco, r.min_clearance_mujoco);
    m.max_growth = std::max(m.max_growth, r.max_growth);
    m.guarded_cycles += r.guarded_cycles;
    m.guard_unknown_cycles += r.guard_unknown_cycles;
    m.max_guard_escape = std::max(m.max_guard_escape, r.max_guard_escape);
    m.max_occlusion_guard_escape =
        std::max(m.max_occlusion_guard_escape, r.max_occlusion_guard_escape);
  }
  if (m.runs > 0) {
    const double n = m.runs;
    m.time_below_ds /= n, m.cycles /= n, m.deviation_max /= n, m.deviation_rms /= n;
  }
  return m;
}

/// The 3-D view of one run's closest approach.
std::string closest_approach_svg(const model::Kinematics& kin,
                                 const std::vector<safety::RobotCapsuleSpec>& tool,
                                 const model::HumanModel& human, const RunStats& r,
                                 const runtime::Recorder& trace, const std::vector<Vec3>& nominal,
                                 double ds) {
  safety::RobotBody body(kin, tool);
  body.update(r.q_at_min, JointVec::Zero(kin.dof()));
  model::SkeletonFrame f;
  f.position = r.human_at_min;
  f.valid.fill(true);
  model::HumanBody hb;
  model::build_human_body(human, f, nullptr, hb);
  std::vector<SceneCapsule> caps;
  for (int k = 0; k < body.size(); ++k) {
    const auto& c = body.capsule(k).capsule;
    caps.push_back({c.a, c.b, c.radius, "#e69f00", 0.95});
  }
  for (const auto& p : hb.parts)
    if (p.usable) caps.push_back({p.capsule.a, p.capsule.b, p.capsule.radius, "#0072b2", 0.6});
  // The executed tip path over the last 3 s before the closest approach.
  std::vector<Vec3> executed;
  const std::size_t t = trace.channel("t"), x = trace.channel("tip_x");
  for (std::size_t i = 0; i < trace.rows(); ++i)
    if (trace.at(i, t) <= r.t_min_clearance && trace.at(i, t) >= r.t_min_clearance - 3.0)
      executed.push_back({trace.at(i, x), trace.at(i, x + 1), trace.at(i, x + 2)});
  SceneView view;
  view.azimuth = -1.35;  // from the side (-y): the robot on the left, the person on the right
  view.title = fmt::format("{}, person {}: closest approach at t = {:.2f} s", r.method, r.seed,
                           r.t_min_clearance);
  return render_scene_svg(
      view, caps,
      {{nominal, "#555555", "nominal path", 1.5, true},
       {executed, "#d55e00", "executed tip, last 3 s", 2.5, false}},
      {fmt::format(
          "robot (orange) and person (blue) capsules; clearance {:.1f} mm (D_s = {:.0f} mm)",
          1e3 * r.min_clearance, 1e3 * ds)});
}


/// run.mcap of one safety run (docs/live-view.md): /plot/safety from its trace rows, the 50 Hz
/// scene (robot at the measured joint angles, the true person), /events for the safety layer's
/// mode changes and the closest approach. After the run; not real-time. Returns the file's size
/// (bytes) and the wall time (s) building and writing it took.
std::pair<std::uint64_t, double> write_safety_log(const std::filesystem::path& file, const Scenario& s, const model::Kinematics& kin,
                      const std::vector<safety::RobotCapsuleSpec>& tool, const model::HumanModel& human,
                      const runtime::Recorder& trace, const runtime::Recorder& scene,
                      const std::vector<Vec3>& nominal, const std::string& method) {
  const auto start = std::chrono::steady_clock::now();
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  RunLog log;
  log.set_metadata("scenario", s.name);
  log.set_metadata("method", method);
  log.set_metadata("seed", std::to_string(s.cell.seed));
  log.set_metadata("person", "1");
  log.set_metadata("people", std::to_string(s.safety.people));
  log.add_channel(log_channel(Topic::safety_plot));
  log.add_channel(log_channel(Topic::events));
  const std::size_t t = trace.channel("t"), clearance = trace.channel("clearance_m"),
                    mujoco = trace.channel("clearance_mujoco_m"), rate = trace.channel("rate"),
                    mode = trace.channel("mode");
  double previous_mode = NAN, closest = kInf, t_closest = 0.0;
  for (std::size_t i = 0; i < trace.rows(); ++i) {
    const double time = trace.at(i, t), m = trace.at(i, mode);
    log.add(Topic::safety_plot, time,
            safety_plot_message(time, trace.at(i, clearance), trace.at(i, mujoco), ds, trace.at(i, rate), m));
    if (m != previous_mode && std::isfinite(m))
      log.add(Topic::events, time,
              event_message(time, "mode",
                            std::string(safety::to_string(static_cast<safety::SafetyMode>(std::lround(m))))));
    previous_mode = m;
    if (trace.at(i, clearance) < closest) closest = trace.at(i, clearance), t_closest = time;
  }
  if (std::isfinite(closest))
    log.add(Topic::events, t_closest,
            event_message(t_closest, "closest_approach", fmt::format("{:.1f} mm (50 Hz trace)", 1e3 * closest)));
  SceneLog frames(log, &kin, tool, ds);
  frames.set_nominal_path(nominal);
  std::vector<model::HumanBody> people(1);
  model::SkeletonFrame f;
  for (std::size_t i = 0; i < scene.rows(); ++i) {
    std::size_t c = 0;
    const double time = scene.at(i, c++);
    JointVec q(kin.dof());
    for (int j = 0; j < kin.dof(); ++j) q[j] = scene.at(i, c++);
    for (std::size_t j = 0; j < f.position.size(); ++j, c += 4) {
      f.position[j] = {scene.at(i, c), scene.at(i, c + 1), scene.at(i, c + 2)};
      f.valid[j] = scene.at(i, c + 3) > 0.5;
    }
    model::build_human_body(human, f, nullptr, people[0]);
    frames.add(time, q, Vec3::Zero(), people);
  }
  const std::uint64_t bytes = log.write_mcap(file);
  return {bytes, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

}  // namespace

RunResult run_safety(const Scenario& s, const RunOptions& o) {
  const SafetyScenario& sc = s.safety;
  const model::RobotDescription& robot = s.robot_description;
  const SafetyCell sc_cell(s);
  const model::Kinematics& kin = sc_cell.kin;
  const std::vector<safety::RobotCapsuleSpec>& tool = sc_cell.tool;
  const model::HumanModel& human = sc_cell.human;
  const model::HumanModel& seen_human = sc_cell.seen;
  const model::HumanModel& seen_human_one_camera = sc_cell.seen_one_camera;
  const PickPlacePath path(sc.path);
  const Pose& X_start = sc_cell.X_start;
  const Pose& X_flange_tcp = sc_cell.kin.tip();
  const JointVec& q_start = sc_cell.q_start;
  const std::vector<Vec3> nominal = path.sample(0.01);

  std::vector<RunStats> stats;
  std::vector<std::unique_ptr<runtime::Recorder>> traces;  // person 0 of each method
  // run.mcap holds one run: the CBF's (else the first method's) with the first person.
  const std::string log_method =
      std::find(sc.methods.begin(), sc.methods.end(), "cbf") != sc.methods.end() ? "cbf" : sc.methods.front();
  std::unique_ptr<runtime::Recorder> log_scene;
  int run_index = 0;
  for (const auto& name : sc.methods) {
    const SafetyMethod method = parse_safety_method(name);
    for (int k = 0; k < sc.people; ++k) {
      const int seed = s.cell.seed + k;
      sim::CellParams cp = s.cell;
      cp.seed = seed;
      sim::Cell cell(robot, s.tool_description, cp);
      cell.reset(q_start);
      // Wiring, in the order of one period: the person (simulated), tracking, the reference,
      // the safety layer, the path rate, the ground truth.
      const double period = sc.filter.period;
      runtime::SimRig rig(cell, period);
      sim::HumanMotionParams pp = sc.person;
      pp.seed = seed;
      SafetyPersonStage person(pp, human);
      runtime::Latest<TrackedPerson> tracked;
      // In-process tracking, or (tandem node control) a stage in its place that takes the
      // tracking node's output.
      std::optional<SafetyTrackingStage> local;
      std::unique_ptr<runtime::Stage> remote;
      if (o.safety_tracking)
        remote = o.safety_tracking->make_stage({run_index, seed, method == SafetyMethod::ssm},
                                               tracked);
      else
        local.emplace(sc, seed, seen_human, seen_human_one_camera, human,
                      method == SafetyMethod::ssm, person, tracked);
      ++run_index;
      runtime::Stage& tracking = remote ? *remote : static_cast<runtime::Stage&>(*local);
      PickPlaceSource source(sc.path, X_start.orientation, period);
      SafetyStage safety(sc, method, kin, tool, source, tracked, person.body(), q_start);
      PathRateGovernor governor(source, safety, sc.governor_start, sc.governor_stop);
      SafetyTruth truth(sc, name, seed, kin, tool, human, cell.mjcf(), s.duration, rig.probe,
                        person, source, safety);
      rig.add(o.stages_before)
          .add(person)
          .add(tracking)
          .add(source)
          .add(safety)
          .add(governor)
          .add(truth)
          .add(o.stages_after);
      // --live: this run (the one run.mcap holds) streams while it runs, paced to real time.
      const bool live = o.live != nullptr && k == 0 && name == log_method;
      std::optional<LiveSafetyTap> tap;
      if (live)
        tap.emplace(*o.live, truth.trace(), truth.scene(), robot, X_flange_tcp, tool, human,
                    nominal, sc.filter.barriers.barrier.safety_distance);
      const runtime::SimRunStats run_stats = run_with_progress(
          rig, q_start, fmt::format("{} {} person {}", s.name, name, seed), o.progress, s.duration,
          std::lround(s.duration / cell.physics_dt()), {}, 200, live ? o.live_pace : o.pace,
          live ? o.live_lateness : nullptr);
      if (live && o.live_overruns) *o.live_overruns = run_stats.overruns;
      stats.push_back(truth.finish());
      tap.reset();
      if (k == 0) traces.push_back(truth.take_trace());
      if (k == 0 && name == log_method) log_scene = truth.take_scene();
    }
  }

  RunResult r;
  r.scenario = s.name;
  const double ds = sc.filter.barriers.barrier.safety_distance;
  std::vector<MethodSummary> summaries;
  for (const auto& name : sc.methods) summaries.push_back(summarise(name, stats));
  for (const auto& m : summaries) {
    const std::string& n = m.method;
    r.metrics.push_back({n + "_min_clearance_mm",
                         n + ": smallest robot-person clearance (all runs)", 1e3 * m.min_clearance,
                         "mm"});
    r.metrics.push_back({n + "_min_clearance_mujoco_mm",
                         n + ": smallest robot/tool-person distance by MuJoCo (all runs; capped at "
                             "the search margin)",
                         1e3 * m.min_clearance_mujoco, "mm"});
    r.metrics.push_back({n + "_min_hand_clearance_mm",
                         n + ": smallest clearance to the true reaching hand and forearm",
                         1e3 * m.min_hand_clearance, "mm"});
    r.metrics.push_back({n + "_guarded_cycles",
                         n + ": cycles with a body part guarded by its grown capsule, all runs",
                         static_cast<double>(m.guarded_cycles), ""});
    r.metrics.push_back(
        {n + "_guard_unknown_cycles",
         n + ": cycles a guarded part grew past the limit (person unknown), all runs",
         static_cast<double>(m.guard_unknown_cycles), ""});
    r.metrics.push_back(
        {n + "_max_growth_mm", n + ": largest growth of a guarded part", 1e3 * m.max_growth, "mm"});
    r.metrics.push_back({n + "_max_guard_escape_mm",
                         n + ": how far a true part stuck out of its guarded capsule (<= 0: "
                             "always inside; -inf: never guarded)",
                         1e3 * m.max_guard_escape, "mm"});
    r.metrics.push_back({n + "_max_occlusion_guard_escape_mm",
                         n + ": the same from a scripted occlusion's begin to 1 s after its end "
                             "(-inf: none, or nothing guarded then)",
                         1e3 * m.max_occlusion_guard_escape, "mm"});
    r.metrics.push_back({n + "_min_clearance_feasible_mm",
                         n + ": smallest clearance in runs without infeasible cycles",
                         m.feasible_runs > 0 ? 1e3 * m.min_clearance_feasible : NAN, "mm"});
    r.metrics.push_back(
        {n + "_time_below_ds_s", n + ": time below D_s per run, mean", m.time_below_ds, "s"});
    r.metrics.push_back({n + "_cycles",
                         n + ": path progress per run (nominal time / cycle time), mean", m.cycles,
                         ""});
    r.metrics.push_back({n + "_deviation_max_mm",
                         n + ": largest tip deviation from the nominal path, mean",
                         1e3 * m.deviation_max, "mm"});
    r.metrics.push_back({n + "_deviation_rms_mm",
                         n + ": tip deviation from the nominal path, per-run RMS, mean",
                         1e3 * m.deviation_rms, "mm"});
    r.metrics.push_back({n + "_infeasible_cycles", n + ": infeasible (fallback) cycles, all runs",
                         static_cast<double>(m.infeasible_cycles), ""});
    r.metrics.push_back({n + "_stop_cycles", n + ": cycles stopped for an unknown person, all runs",
                         static_cast<double>(m.stop_cycles), ""});
    r.metrics.push_back({n + "_feasible_runs", n + ": runs without infeasible cycles",
                         static_cast<double>(m.feasible_runs), ""});
    if (n == "ssm")
      r.metrics.push_back({"ssm_protective_stops",
                           "ssm: red-zone (protective stop) cycles, all runs",
                           static_cast<double>(m.protective_stops), ""});
  }
  if (!sc.perfect_tracking) {
    double rms = 0.0, worst = 0.0, occl = 0.0;
    for (const auto& st : stats)
      rms += st.fused_error_rms / static_cast<double>(stats.size()),
          worst = std::max(worst, st.fused_error_max), occl = std::max(occl, st.occluded_error_max);
    r.metrics.push_back(
        {"fused_error_rms_mm", "fused joint positions vs truth, RMS", 1e3 * rms, "mm"});
    r.metrics.push_back(
        {"fused_error_max_mm", "fused joint positions vs truth, max", 1e3 * worst, "mm"});
    if (!sc.occlusions.empty())
      r.metrics.push_back({"occluded_error_max_mm",
                           "fused error while a camera (or both) is occluded, max", 1e3 * occl,
                           "mm"});
  }
  auto find = [&](const std::string& n) -> const MethodSummary* {
    for (const auto& m : summaries)
      if (m.method == n) return &m;
    return nullptr;
  };
  const MethodSummary* cbf = find("cbf");
  const MethodSummary* ssm = find("ssm");
  if (cbf && ssm && ssm->cycles > 0)
    r.metrics.push_back(
        {"cbf_vs_ssm_progress", "path progress, CBF / SSM", cbf->cycles / ssm->cycles, "x"});
  bool both_lost = false;
  for (const auto& oc : sc.occlusions) both_lost |= oc.camera < 0 && oc.joints.empty();
  if (both_lost)
    for (const auto& m : summaries) {
      r.metrics.push_back(
          {m.method + "_lost_speed_max",
           m.method + ": tip speed from 0.5 s after the fusion's timeout, both cameras blind, max",
           m.lost_speed_max, "m/s"});
      r.metrics.push_back({m.method + "_speed_before_lost",
                           m.method + ": tip speed in the 0.5 s before both cameras go blind, max",
                           m.speed_before_lost, "m/s"});
      r.metrics.push_back(
          {m.method + "_unknown_missed",
           m.method + ": cycles blind past the timeout with the person still 'known'",
           static_cast<double>(m.unknown_missed), ""});
    }

  // Checks (scenario.checks bounds the ones a person sets; these are the issue's).
  // The issue asks for D_s - 1 cm in every run where a feasible motion exists. With tracked
  // people the QP goes infeasible for moments in every run (a hand by the links near the base,
  // which can barely give way, or an estimate that steps), so that would check nothing: every
  // run, infeasible moments included, must keep D_s - 1 cm (the stronger check).
  if (cbf && cbf->min_clearance < ds - 0.01)
    r.failed_checks.push_back(fmt::format(
        "cbf: clearance {:.1f} mm < D_s - 10 mm ({} of {} runs without infeasible cycles)",
        1e3 * cbf->min_clearance, cbf->feasible_runs, cbf->runs));
  if (cbf && ssm && !(cbf->cycles > ssm->cycles))
    r.failed_checks.push_back(fmt::format("cbf completes {:.2f} cycles, not more than ssm's {:.2f}",
                                          cbf->cycles, ssm->cycles));
  if (both_lost)
    for (const auto& m : summaries) {
      if (m.lost_speed_max > 0.01)
        r.failed_checks.push_back(
            fmt::format("{}: the robot still moves at {:.3f} m/s with the person lost", m.method,
                        m.lost_speed_max));
      if (m.unknown_missed > 0)
        r.failed_checks.push_back(
            fmt::format("{}: {} cycles with both cameras blind but the person still known",
                        m.method, m.unknown_missed));
    }

  // The run folder.
  r.folder = start_run_folder(o, s);
  {
    std::ofstream csv(r.folder / "runs.csv");
    csv << "method,seed,min_clearance_m,min_clearance_mujoco_m,min_hand_clearance_m,"
           "t_min_clearance_s,time_below_ds_s,progress_cycles,deviation_max_m,deviation_rms_m,"
           "infeasible_cycles,stop_cycles,constrained_cycles,guarded_cycles,"
           "guard_unknown_cycles,max_growth_m,fused_error_rms_m,fused_error_max_m,"
           "occluded_error_max_m,lost_speed_max_m_s,max_guard_escape_m,t_max_guard_escape_s,"
           "max_occlusion_guard_escape_m\n";
    for (const auto& st : stats)
      csv << fmt::format(
          "{},{},{:.5f},{:.5f},{:.5f},{:.3f},{:.3f},{:.4f},{:.5f},{:.5f},{},{},{},{},{},{:.4f},"
          "{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.3f},{:.5f}\n",
          st.method, st.seed, st.min_clearance, st.min_clearance_mujoco, st.min_hand_clearance,
          st.t_min_clearance, st.time_below_ds, st.cycles, st.deviation_max, st.deviation_rms,
          st.infeasible_cycles, st.stop_cycles, st.constrained_cycles, st.guarded_cycles,
          st.guard_unknown_cycles, st.max_growth, st.fused_error_rms, st.fused_error_max,
          st.occluded_error_max, st.lost_speed_max, st.max_guard_escape, st.t_max_guard_escape,
          st.max_occlusion_guard_escape);
  }
  std::vector<Series> clearance, cycles, top, side;
  top.push_back({"nominal", {}, {}});
  side.push_back({"nominal", {}, {}});
  for (const auto& p : nominal)
    top[0].x.push_back(p.x()), top[0].y.push_back(p.y()), side[0].x.push_back(p.y()),
        side[0].y.push_back(p.z());
  double t_end = 0.0;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const runtime::Recorder& tr = *traces[i];
    const std::string& n = sc.methods[i];
    const std::vector<double> t = tr.values("t"), x = tr.values("tip_x"), y = tr.values("tip_y"),
                              z = tr.values("tip_z");
    if (!t.empty()) t_end = std::max(t_end, t.back());
    std::vector<double> mm;
    for (double c : tr.values("clearance_m")) mm.push_back(1e3 * std::min(c, 2.0));
    clearance.push_back({n, t, mm});
    cycles.push_back({n, t, tr.values("cycles")});
    top.push_back({n, x, y});
    side.push_back({n, y, z});
    tr.write_csv(r.folder / fmt::format("trace-{}.csv", n));
  }
  clearance.push_back({"D_s", {0.0, t_end}, {1e3 * ds, 1e3 * ds}});
  std::vector<std::pair<double, double>> occluded;
  for (const auto& oc : sc.occlusions) occluded.push_back({oc.begin, oc.end});
  write_svg(
      r.folder / "clearance.svg",
      render_svg_plot(
          {fmt::format("Robot-person clearance, person {} (capped at 2 m; shaded: camera occluded)",
                       s.cell.seed),
           "time [s]", "clearance [mm]", clearance, occluded}));
  write_svg(r.folder / "paths.svg",
            render_svg_stack({{"Tip path, top view (person " + std::to_string(s.cell.seed) + ")",
                               "x [m]",
                               "y [m]",
                               top,
                               {}},
                              {"Tip path, side view", "y [m]", "z [m]", side, {}}}));
  write_svg(r.folder / "progress.svg",
            render_svg_plot({"Path progress", "time [s]", "cycles completed", cycles, {}}));
  std::vector<std::string> images = {"clearance.svg", "paths.svg", "progress.svg"};
  if (!sc.perfect_tracking && !traces.empty()) {
    std::vector<double> mm;
    for (double e : traces[0]->values("hand_error_m")) mm.push_back(1e3 * e);
    write_svg(r.folder / "tracking.svg",
              render_svg_plot({"Fused reaching-hand position vs truth (" + sc.methods[0] + " run)",
                               "time [s]",
                               "error [mm]",
                               {{"hand", traces[0]->values("t"), mm}},
                               occluded}));
    images.push_back("tracking.svg");
  }
  for (std::size_t i = 0; i < sc.methods.size(); ++i) {
    const RunStats* st = nullptr;
    for (const auto& x : stats)
      if (x.method == sc.methods[i] && x.seed == s.cell.seed) st = &x;
    if (!st || !std::isfinite(st->min_clearance)) continue;
    const std::string file = "scene-" + sc.methods[i] + ".svg";
    write_text_file(r.folder / file,
                    closest_approach_svg(kin, tool, human, *st, *traces[i], nominal, ds));
    images.push_back(file);
  }
  write_summary(r);
  std::string mcap_note;
  for (std::size_t i = 0; i < sc.methods.size(); ++i)
    if (sc.methods[i] == log_method && log_scene) {
      const auto [bytes, seconds] =
          write_safety_log(r.folder / "run.mcap", s, kin, tool, human, *traces[i], *log_scene, nominal, log_method);
      mcap_note = fmt::format(", {:.1f} MB, built and written in {:.2f} s", 1e-6 * static_cast<double>(bytes), seconds);
    }

  std::string table =
      fmt::format("{:<16} {:>9} {:>11} {:>10} {:>9} {:>9} {:>8} {:>9} {:>10} {:>7} {:>8}\n",
                  "method", "min [mm]", "MuJoCo [mm]", "hand [mm]", "feas [mm]", "<Ds [s]",
                  "cycles", "dev [mm]", "infeasible", "stops", "guarded");
  for (const auto& m : summaries)
    table += fmt::format(
        "{:<16} {:>9.1f} {:>11.1f} {:>10.1f} {:>9.1f} {:>9.2f} {:>8.2f} {:>9.1f} {:>10} {:>7} "
        "{:>8}\n",
        m.method, 1e3 * m.min_clearance, 1e3 * m.min_clearance_mujoco, 1e3 * m.min_hand_clearance,
        1e3 * m.min_clearance_feasible, m.time_below_ds, m.cycles, 1e3 * m.deviation_max,
        m.infeasible_cycles, m.stop_cycles, m.guarded_cycles);
  write_run_report(
      r,
      s.description +
          fmt::format(
              "\n\n{} methods x {} people (seeds {}..{}), {:g} s each, safety layer at {:g} Hz.",
              sc.methods.size(), sc.people, s.cell.seed, s.cell.seed + sc.people - 1, s.duration,
              1.0 / sc.filter.period),
      "Files: runs.csv (one row per method and person), trace-<method>.csv, config.yaml, "
      "summary.json, run.mcap (the " + log_method + " run of the first person: scene, plots, events" +
          mcap_note + "; open it in Foxglove or Lichtblick).",
      {{"Comparison (means over people; min and feas are the smallest over runs)", table, {}},
       {"Plots (first person)", "", images}});
  return r;
}

}  // namespace tandem::app
