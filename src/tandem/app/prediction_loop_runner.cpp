#include "tandem/app/prediction_loop_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "tandem/app/live_person_stage.hpp"
#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/prediction_loop_log.hpp"
#include "tandem/app/prediction_stage.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/safety_cell.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_cover.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/prediction/sann.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/sim/cell.hpp"
#include "tandem/sim/mujoco_clearance.hpp"
#include "tandem/sim/reaching_human.hpp"

namespace tandem::app {

namespace {

/// What happened to one reach of the live person, against the robot.
struct ReachOutcome {
  sim::LiveReach reach;
  bool toward = false;               ///< for the tool, or an object on the robot's future path
  bool paused = false;               ///< a pause was attributed to it
  bool entered = false;              ///< the hand (and forearm) came within D_s of the robot
  double entry_time = 0.0;           ///< s, first time within D_s
  double entry_tip_speed = 0.0;      ///< m/s, true tip speed then
  double min_hand_clearance = kInf;  ///< m, while the reach was the person's current one
};

struct LoopStats {
  std::string config;
  int seed = 0;
  bool tuned = true;
  double min_clearance = kInf, min_clearance_mujoco = kInf, min_hand_clearance = kInf;
  double t_min_clearance = 0.0;
  double time_below_ds = 0.0;
  double cycles = 0.0;
  long infeasible_cycles = 0, stop_cycles = 0, constrained_cycles = 0;
  long pauses = 0, false_pauses = 0, unattributed_pauses = 0;
  int reaches = 0, outward = 0, toward = 0, toward_entered = 0, toward_late = 0;
  int elsewhere = 0, elsewhere_paused = 0, waited = 0, went_round = 0;
  double duration_min = kInf, duration_max = 0.0, peak_speed_max = 0.0;
  double wall_s = 0.0;
  std::vector<ReachOutcome> outcomes;
  std::vector<PredictionEvent> events;  ///< decisions and pauses
  std::vector<int> event_reach;         ///< per event: the reach it belongs to, -1 none
};

/// The truth each period, after everything else: the true robot against the true person
/// (capsules and MuJoCo), the true tip speed, and per reach when the hand first came within D_s.
class LoopTruth : public runtime::Stage {
 public:
  LoopTruth(const SafetyScenario& s, const model::Kinematics& kin,
            const std::vector<safety::RobotCapsuleSpec>& tool, const model::HumanModel& human,
            const std::string& cell_mjcf, double duration, const runtime::SimProbe& probe,
            const LivePersonStage& person, const PickPlaceSource& source,
            const PredictionStage* prediction)
      : s_(s),
        probe_(probe),
        person_(person),
        source_(source),
        prediction_(prediction),
        body_(kin, tool),
        mujoco_(cell_mjcf, kin.dof(), human, s.mujoco_margin),
        ds_(s.filter.barriers.barrier.safety_distance),
        every_(std::max(1L, std::lround(1.0 / (s.filter.period * 50.0)))),
        trace_(std::make_unique<runtime::Recorder>(
            std::vector<std::string>{"t", "clearance_m", "clearance_mujoco_m", "hand_clearance_m",
                                     "tip_speed_m_s", "path_rate", "reaction_rate", "paused",
                                     "hand_moving", "reach", "cycles"},
            static_cast<std::size_t>(duration / s.filter.period) /
                    static_cast<std::size_t>(every_) +
                4)) {
    reach_min_.reserve(4096);
    entry_.reserve(4096);
  }
  const char* name() const noexcept override { return "loop_truth"; }

  void update(runtime::Cycle& c) noexcept override {
    const double t = c.time, dt = s_.filter.period;
    body_.update(probe_.true_q(), JointVec::Zero(body_.dof()));
    const model::HumanBody& hb = person_.body();
    const auto hand = static_cast<std::size_t>(
        model::index(person_.person().params().body.right_hand ? model::BodyPart::hand_right
                                                               : model::BodyPart::hand_left));
    double clearance = kInf, hand_clearance = kInf;
    for (int k = 0; k < body_.size(); ++k)
      for (std::size_t j = 0; j < hb.parts.size(); ++j) {
        if (!hb.parts[j].usable) continue;
        const double d =
            model::capsule_distance(body_.capsule(k).capsule, hb.parts[j].capsule).distance;
        clearance = std::min(clearance, d);
        if (j == hand || j + 1 == hand) hand_clearance = std::min(hand_clearance, d);
      }
    const double mj = mujoco_.distance(probe_.true_q(), person_.frame());
    min_mujoco_ = std::min(min_mujoco_, mj);
    if (clearance < min_clearance_) min_clearance_ = clearance, t_min_ = t;
    min_hand_ = std::min(min_hand_, hand_clearance);
    if (clearance < ds_) below_ += dt;
    const Vec3 tip = body_.tip_pose().position;
    const double speed = ticks_ > 0 ? (tip - last_tip_).norm() / dt : 0.0;
    last_tip_ = tip;
    ++ticks_;
    // Per reach: the person's current one, from its request on.
    const int r = person_.person().current_reach();
    if (r >= 0) {
      while (static_cast<int>(reach_min_.size()) <= r &&
             reach_min_.size() < reach_min_.capacity()) {
        reach_min_.push_back(kInf);
        entry_.push_back({-1.0, 0.0});
      }
      if (r < static_cast<int>(reach_min_.size())) {
        auto& m = reach_min_[static_cast<std::size_t>(r)];
        m = std::min(m, hand_clearance);
        auto& e = entry_[static_cast<std::size_t>(r)];
        if (hand_clearance < ds_ && e.first < 0.0) e = {t, speed};
      }
    }
    if (ticks_ % every_ == 1 || every_ == 1) {
      const double row[] = {t,
                            clearance,
                            mj,
                            hand_clearance,
                            speed,
                            source_.rate(),
                            prediction_ ? *prediction_->rate() : 1.0,
                            prediction_ && prediction_->paused() ? 1.0 : 0.0,
                            person_.person().moving() ? 1.0 : 0.0,
                            static_cast<double>(r),
                            source_.cycles()};
      trace_->add_row(row, std::size(row));
    }
  }

  void finish(LoopStats& st) {
    st.min_clearance = min_clearance_;
    st.min_clearance_mujoco = min_mujoco_;
    st.min_hand_clearance = min_hand_;
    st.t_min_clearance = t_min_;
    st.time_below_ds = below_;
    st.cycles = source_.cycles();
    trace_->commit();
  }
  double reach_min(int r) const {
    return r < static_cast<int>(reach_min_.size()) ? reach_min_[static_cast<std::size_t>(r)] : kInf;
  }
  std::pair<double, double> entry(int r) const {
    return r < static_cast<int>(entry_.size()) ? entry_[static_cast<std::size_t>(r)]
                                               : std::pair<double, double>{-1.0, 0.0};
  }
  std::unique_ptr<runtime::Recorder> take_trace() { return std::move(trace_); }

 private:
  const SafetyScenario& s_;
  const runtime::SimProbe& probe_;
  const LivePersonStage& person_;
  const PickPlaceSource& source_;
  const PredictionStage* prediction_;
  safety::RobotBody body_;
  sim::MujocoClearance mujoco_;
  double ds_;
  long every_, ticks_ = 0;
  std::unique_ptr<runtime::Recorder> trace_;
  double min_clearance_ = kInf, min_mujoco_ = kInf, min_hand_ = kInf, t_min_ = 0.0, below_ = 0.0;
  Vec3 last_tip_{Vec3::Zero()};
  std::vector<double> reach_min_;
  std::vector<std::pair<double, double>> entry_;  ///< (time, tip speed); time < 0: never
};

/// Tracks of simulated reaching people at this cell (the nominal path as the robot), cut at
/// tracker gaps, for the S-ANN.
std::vector<std::vector<Vec3>> training_tracks(const PredictionLoopScenario& pl,
                                               const PickPlacePath& path) {
  sim::ReachingSceneParams scene;
  scene.home = pl.person.home;
  scene.objects = pl.person.objects;
  if (scene.objects.empty()) scene.objects.push_back(pl.person.home + Vec3(-0.1, -0.3, 0.0));
  const double period = pl.prediction.intention.sample_period;
  scene.sample_period = period;
  std::vector<std::vector<Vec3>> tracks;
  for (int i = 0; i < pl.train_people; ++i) {
    const auto seed = static_cast<std::uint64_t>(pl.train_seed + i);
    const sim::ReachingPerson person = sim::sample_person(scene, i, seed);
    const sim::ReachingSession s = sim::simulate_reaching(
        person, scene, [&](double t) { return path.at(t).position; }, pl.train_movements, seed);
    std::vector<Vec3> cur;
    int movement = -2;
    double last = -1e300;
    for (const auto& f : s.frames) {
      const bool ok = f.valid && f.measured.allFinite() && f.stamp > last + 0.5 * period;
      const bool contiguous = ok && f.stamp < last + 1.5 * period && f.movement == movement;
      if (!contiguous && !cur.empty()) {
        if (cur.size() >= 14) tracks.push_back(std::move(cur));
        cur.clear();
      }
      if (!ok) continue;
      last = f.stamp;
      movement = f.movement;
      if (f.movement >= 0) cur.push_back(f.measured);
    }
    if (cur.size() >= 14) tracks.push_back(std::move(cur));
  }
  return tracks;
}

struct ConfigSummary {
  std::string config;
  int runs = 0;
  double min_clearance = kInf, min_clearance_mujoco = kInf, min_hand_clearance = kInf;
  double time_below_ds = 0.0, cycles = 0.0;
  long infeasible = 0, pauses = 0, false_pauses = 0;
  int reaches = 0, toward = 0, toward_entered = 0, toward_late = 0, elsewhere = 0,
      elsewhere_paused = 0;
  double wall_s = 0.0;
  /// Over the reaches toward the robot that did come within D_s: a reach that never came that
  /// close says nothing about stopping (the barriers or the person kept it out).
  double toward_stopped_share() const {
    return toward_entered > 0
               ? static_cast<double>(toward_entered - toward_late) / toward_entered
               : NAN;
  }
  double elsewhere_free_share() const {
    return elsewhere > 0 ? static_cast<double>(elsewhere - elsewhere_paused) / elsewhere : NAN;
  }
};

/// `which`: 0 all runs, 1 tuned, 2 held out.
ConfigSummary summarise(const std::string& config, const std::vector<LoopStats>& all, int which) {
  ConfigSummary m;
  m.config = config;
  for (const auto& r : all) {
    if (r.config != config || (which == 1 && !r.tuned) || (which == 2 && r.tuned)) continue;
    ++m.runs;
    m.min_clearance = std::min(m.min_clearance, r.min_clearance);
    m.min_clearance_mujoco = std::min(m.min_clearance_mujoco, r.min_clearance_mujoco);
    m.min_hand_clearance = std::min(m.min_hand_clearance, r.min_hand_clearance);
    m.time_below_ds += r.time_below_ds;
    m.cycles += r.cycles;
    m.infeasible += r.infeasible_cycles;
    m.pauses += r.pauses;
    m.false_pauses += r.false_pauses;
    m.reaches += r.reaches;
    m.toward += r.toward;
    m.toward_entered += r.toward_entered;
    m.toward_late += r.toward_late;
    m.elsewhere += r.elsewhere;
    m.elsewhere_paused += r.elsewhere_paused;
    m.wall_s += r.wall_s;
  }
  if (m.runs > 0) m.time_below_ds /= m.runs, m.cycles /= m.runs;
  return m;
}

std::string pct(double x) { return std::isfinite(x) ? fmt::format("{:.1f} %", 100.0 * x) : "-"; }

}  // namespace

RunResult run_prediction_loop(const Scenario& s, const RunOptions& o) {
  const SafetyScenario& sc = s.safety;
  const PredictionLoopScenario& pl = s.prediction_loop;
  const model::RobotDescription& robot = s.robot_description;
  const SafetyCell sc_cell(s);
  const model::Kinematics& kin = sc_cell.kin;
  const std::vector<safety::RobotCapsuleSpec>& tool = sc_cell.tool;
  const model::HumanModel& human = sc_cell.human;
  const model::HumanModel& seen_human = sc_cell.seen;
  const model::HumanModel& seen_human_one_camera = sc_cell.seen_one_camera;
  const PickPlacePath path(sc.path);
  const Pose& X_start = sc_cell.X_start;
  const JointVec& q_start = sc_cell.q_start;
  const std::vector<Vec3> nominal = path.sample(0.01);
  PolylineDistance path_distance(nominal);  // stateful: it remembers the last segment
  const double ds = sc.filter.barriers.barrier.safety_distance;

  // The S-ANN of the prediction configurations, trained now on other simulated people.
  const bool any_prediction = std::any_of(pl.configurations.begin(), pl.configurations.end(),
                                          [](const std::string& c) { return c != "cbf"; });
  std::optional<prediction::SannModel> sann;
  double train_s = 0.0;
  std::size_t train_tracks = 0;
  if (any_prediction && pl.prediction.intention.predicted_points > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto tracks = training_tracks(pl, path);
    train_tracks = tracks.size();
    prediction::SannTrainParams tp;
    tp.sample_period = pl.prediction.intention.sample_period;
    tp.future_points = std::max(10, pl.prediction.intention.predicted_points);
    tp.hidden = {pl.hidden};
    tp.train.epochs = pl.epochs;
    tp.train.seed = static_cast<std::uint64_t>(pl.train_seed);
    sann = prediction::train_sann(tracks, tp);
    train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  std::vector<LoopStats> stats;
  std::vector<std::unique_ptr<runtime::Recorder>> traces;  // the first person of each config
  for (const auto& config : pl.configurations) {
    const bool with_prediction = config != "cbf";
    const SafetyMethod method = config == "prediction" ? SafetyMethod::none : SafetyMethod::cbf;
    for (int k = 0; k < pl.people; ++k) {
      const auto wall0 = std::chrono::steady_clock::now();
      const int seed = s.cell.seed + k;
      sim::CellParams cp = s.cell;
      cp.seed = seed;
      sim::Cell cell(robot, s.tool_description, cp);
      cell.reset(q_start);
      const double period = sc.filter.period;
      runtime::SimRig rig(cell, period);
      sim::LivePersonParams lp = pl.person;
      lp.seed = seed;
      LivePersonStage person(lp, human, kin, tool, rig.probe);
      runtime::Latest<TrackedPerson> tracked;
      SafetyTrackingStage tracking(sc, seed, seen_human, seen_human_one_camera, human, false,
                                   person, tracked);
      PickPlaceSource source(sc.path, X_start.orientation, period);
      SafetyStage safety(sc, method, kin, tool, source, tracked, person.body(), q_start);
      std::optional<PredictionStage> pred;
      if (with_prediction)
        pred.emplace(pl.prediction, source, safety, person.person().hand_joint(),
                     sann ? &*sann : nullptr);
      PathRateGovernor governor(source, safety, sc.governor_start, sc.governor_stop,
                                pred ? pred->rate() : nullptr);
      LoopTruth truth(sc, kin, tool, human, cell.mjcf(), s.duration, rig.probe, person, source,
                      pred ? &*pred : nullptr);
      rig.add(o.stages_before).add(person).add(tracking).add(source).add(safety);
      if (pred) rig.add(*pred);
      rig.add(governor).add(truth).add(o.stages_after);
      run_with_progress(rig, q_start, fmt::format("{} {} person {}", s.name, config, seed), o.progress,
                        s.duration, std::lround(s.duration / cell.physics_dt()));

      LoopStats st;
      st.config = config;
      st.seed = seed;
      st.tuned = k < pl.tuned_people;
      truth.finish(st);
      const SafetyCounters& n = safety.counters();
      st.infeasible_cycles = n.infeasible;
      st.stop_cycles = n.stops;
      st.constrained_cycles = n.constrained;
      // Reaches, and the pauses they caused: a pause belongs to the reach whose request (or
      // wait) came before the decided movement's onset and whose successor came after it.
      const auto& reaches = person.person().reaches();
      for (std::size_t i = 0; i < reaches.size(); ++i) {
        const sim::LiveReach& rr = reaches[i];
        if (rr.t_end <= 0.0) continue;  // not finished within the run
        ReachOutcome out;
        out.reach = rr;
        out.toward =
            rr.target == sim::LiveTarget::tool ||
            (rr.target == sim::LiveTarget::object &&
             path_distance(person.person().objects()[static_cast<std::size_t>(rr.object)]) <
                 pl.near_path);
        out.min_hand_clearance = truth.reach_min(static_cast<int>(i));
        const auto [te, ve] = truth.entry(static_cast<int>(i));
        out.entered = te >= 0.0;
        out.entry_time = te;
        out.entry_tip_speed = ve;
        st.outcomes.push_back(out);
      }
      if (pred) {
        st.pauses = pred->pauses();
        for (const PredictionEvent& e : pred->events()) {
          int at = -1;
          for (std::size_t i = 0; i < st.outcomes.size(); ++i) {
            const double begin = st.outcomes[i].reach.t_request - 0.2;
            const double end =
                i + 1 < st.outcomes.size() ? st.outcomes[i + 1].reach.t_request - 0.2 : kInf;
            if (e.onset_time >= begin && e.onset_time < end) at = static_cast<int>(i);
          }
          st.events.push_back(e);
          st.event_reach.push_back(at);
          if (!e.pause_started) continue;
          if (at < 0) {
            ++st.unattributed_pauses;
            ++st.false_pauses;
            continue;
          }
          ReachOutcome& ro = st.outcomes[static_cast<std::size_t>(at)];
          if (!ro.toward) ++st.false_pauses;
          ro.paused = true;
        }
      }
      for (const ReachOutcome& ro : st.outcomes) {
        ++st.reaches;
        if (ro.reach.target != sim::LiveTarget::home) ++st.outward;
        st.waited += ro.reach.waited;
        st.went_round += ro.reach.went_round;
        st.duration_min = std::min(st.duration_min, ro.reach.duration);
        st.duration_max = std::max(st.duration_max, ro.reach.duration);
        st.peak_speed_max = std::max(st.peak_speed_max, ro.reach.peak_speed);
        if (ro.toward) {
          ++st.toward;
          if (ro.entered) {
            ++st.toward_entered;
            if (ro.entry_tip_speed >= pl.stopped_speed) ++st.toward_late;
          }
        } else {
          ++st.elsewhere;
          if (ro.paused) ++st.elsewhere_paused;
        }
      }
      st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      stats.push_back(std::move(st));
      if (k == 0) traces.push_back(truth.take_trace());
    }
  }

  // Metrics: per configuration over all people, and the tuned / held-out split.
  RunResult r;
  r.scenario = s.name;
  auto key = [](std::string c) {
    std::replace(c.begin(), c.end(), '+', '_');
    return c;
  };
  std::vector<ConfigSummary> summaries;
  for (const auto& c : pl.configurations) summaries.push_back(summarise(c, stats, 0));
  for (const auto& m : summaries) {
    const std::string n = key(m.config), c = m.config;
    r.metrics.push_back({n + "_min_clearance_mm",
                         c + ": smallest robot-person surface distance of the true capsules "
                             "(absolute, not relative to D_s; negative: overlap; all runs)",
                         1e3 * m.min_clearance, "mm"});
    r.metrics.push_back({n + "_min_clearance_mujoco_mm",
                         c + ": smallest robot/tool-person geom distance by MuJoCo (absolute; "
                             "all runs)",
                         1e3 * m.min_clearance_mujoco, "mm"});
    r.metrics.push_back({n + "_min_hand_clearance_mm",
                         c + ": smallest surface distance to the hand and forearm (absolute)",
                         1e3 * m.min_hand_clearance, "mm"});
    r.metrics.push_back(
        {n + "_time_below_ds_s", c + ": time below D_s per run, mean", m.time_below_ds, "s"});
    r.metrics.push_back({n + "_infeasible_cycles", c + ": infeasible QP cycles, all runs",
                         static_cast<double>(m.infeasible), ""});
    r.metrics.push_back(
        {n + "_cycles", c + ": path progress per run (cycles), mean", m.cycles, ""});
    r.metrics.push_back(
        {n + "_pauses", c + ": pauses, all runs", static_cast<double>(m.pauses), ""});
    r.metrics.push_back({n + "_false_pauses",
                         c + ": pauses for reaches not toward the robot, all runs",
                         static_cast<double>(m.false_pauses), ""});
    r.metrics.push_back({n + "_reaches", c + ": reaches (all movements of the hand), all runs",
                         static_cast<double>(m.reaches), ""});
    r.metrics.push_back({n + "_toward_reaches",
                         c + ": reaches for the tool or the robot's path, all runs",
                         static_cast<double>(m.toward), ""});
    r.metrics.push_back({n + "_toward_within_ds", c + ": of those, the hand came within D_s",
                         static_cast<double>(m.toward_entered), ""});
    r.metrics.push_back({n + "_toward_never_within_ds",
                         c + ": of those, the hand never came within D_s (not judged)",
                         static_cast<double>(m.toward - m.toward_entered), ""});
    r.metrics.push_back({n + "_toward_late", c + ": of those, the tip still above 1 cm/s then",
                         static_cast<double>(m.toward_late), ""});
    r.metrics.push_back(
        {n + "_toward_stopped_share",
         c + ": of the reaches toward the robot that came within D_s, the tip below 1 cm/s then",
         m.toward_stopped_share(), ""});
    r.metrics.push_back({n + "_elsewhere_free_share", c + ": reaches elsewhere without a pause",
                         m.elsewhere_free_share(), ""});
  }
  auto find = [&](const std::string& n) -> const ConfigSummary* {
    for (const auto& m : summaries)
      if (m.config == n) return &m;
    return nullptr;
  };
  const ConfigSummary* cbf = find("cbf");
  const ConfigSummary* both = find("cbf+prediction");
  if (cbf && both)
    r.metrics.push_back(
        {"infeasible_ratio", "infeasible QP cycles, CBF + prediction / CBF",
         cbf->infeasible > 0 ? static_cast<double>(both->infeasible) / cbf->infeasible : NAN, "x"});
  if (sann) {
    r.metrics.push_back({"sann_training_tracks", "S-ANN training tracks (simulated people)",
                         static_cast<double>(train_tracks), ""});
    r.metrics.push_back({"sann_training_s", "S-ANN training time", train_s, "s"});
  }

  // Checks (the acceptance, on every person, tuned and held out alike).
  if (both)
    for (const auto& st : stats)
      if (st.config == "cbf+prediction" && st.min_clearance < ds - 0.01)
        r.failed_checks.push_back(
            fmt::format("cbf+prediction, person {}: clearance {:.1f} mm < D_s - 10 mm", st.seed,
                        1e3 * st.min_clearance));
  for (const auto& m : summaries) {
    if (m.config == "cbf") continue;
    if (m.toward_entered > 0 && m.toward_stopped_share() < 0.9)
      r.failed_checks.push_back(fmt::format(
          "{}: {} of the {} reaches toward the robot that came within D_s ({}) saw the tip "
          "stopped by then, below 90 % ({} never came within D_s)",
          m.config, m.toward_entered - m.toward_late, m.toward_entered,
          pct(m.toward_stopped_share()), m.toward - m.toward_entered));
    if (m.elsewhere > 0 && m.elsewhere_free_share() < 0.9)
      r.failed_checks.push_back(fmt::format(
          "{}: {} of {} reaches elsewhere ({}) without a pause, below 90 %", m.config,
          m.elsewhere - m.elsewhere_paused, m.elsewhere, pct(m.elsewhere_free_share())));
  }
  if (cbf && both && !(2 * both->infeasible <= cbf->infeasible))
    r.failed_checks.push_back(
        fmt::format("infeasible QP cycles {} with prediction, not at most half of CBF only's {}",
                    both->infeasible, cbf->infeasible));

  // The run folder.
  r.folder = start_run_folder(o, s);
  {
    std::ofstream csv(r.folder / "runs.csv");
    csv << "config,seed,set,min_clearance_m,min_clearance_mujoco_m,min_hand_clearance_m,"
           "t_min_clearance_s,time_below_ds_s,progress_cycles,infeasible_cycles,stop_cycles,"
           "pauses,false_pauses,reaches,outward,toward,toward_within_ds,toward_late,elsewhere,"
           "elsewhere_paused,waited,went_round,duration_min_s,duration_max_s,peak_speed_max_m_s,"
           "wall_s\n";
    for (const auto& st : stats)
      csv << fmt::format(
          "{},{},{},{:.5f},{:.5f},{:.5f},{:.3f},{:.3f},{:.4f},{},{},{},{},{},{},{},{},{},{},{},{},"
          "{},{:.3f},{:.3f},{:.3f},{:.2f}\n",
          st.config, st.seed, st.tuned ? "tuned" : "held_out", st.min_clearance,
          st.min_clearance_mujoco, st.min_hand_clearance, st.t_min_clearance, st.time_below_ds,
          st.cycles, st.infeasible_cycles, st.stop_cycles, st.pauses, st.false_pauses, st.reaches,
          st.outward, st.toward, st.toward_entered, st.toward_late, st.elsewhere,
          st.elsewhere_paused, st.waited, st.went_round, st.duration_min, st.duration_max,
          st.peak_speed_max, st.wall_s);
  }
  {
    std::ofstream csv(r.folder / "reaches.csv");
    csv << "config,seed,index,target,object,toward,t_request,t_start,t_end,duration_s,"
           "peak_speed_m_s,waited,went_round,paused,within_ds,entry_time,entry_tip_speed_m_s,"
           "min_hand_clearance_m\n";
    for (const auto& st : stats)
      for (const auto& ro : st.outcomes)
        csv << fmt::format(
            "{},{},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{},{},{:.3f},{:.4f},{:.4f}"
            "\n",
            st.config, st.seed, ro.reach.index, sim::to_string(ro.reach.target), ro.reach.object,
            ro.toward ? 1 : 0, ro.reach.t_request, ro.reach.t_start, ro.reach.t_end,
            ro.reach.duration, ro.reach.peak_speed, ro.reach.waited ? 1 : 0,
            ro.reach.went_round ? 1 : 0, ro.paused ? 1 : 0, ro.entered ? 1 : 0, ro.entry_time,
            ro.entry_tip_speed, ro.min_hand_clearance);
  }
  {
    std::ofstream csv(r.folder / "decisions.csv");
    csv << "config,seed,time,onset_time,intention,command,pause_started,rms_m,reach,reach_target,"
           "reach_toward\n";
    for (const auto& st : stats)
      for (std::size_t i = 0; i < st.events.size(); ++i) {
        const PredictionEvent& e = st.events[i];
        const int at = st.event_reach[i];
        const ReachOutcome* ro = at >= 0 ? &st.outcomes[static_cast<std::size_t>(at)] : nullptr;
        csv << fmt::format("{},{},{:.3f},{:.3f},{},{},{},{:.4f},{},{},{}\n", st.config, st.seed,
                           e.time, e.onset_time, prediction::to_string(e.intention),
                           prediction::to_string(e.command), e.pause_started ? 1 : 0, e.rms, at,
                           ro ? sim::to_string(ro->reach.target) : "none",
                           ro ? (ro->toward ? 1 : 0) : 0);
      }
  }
  std::vector<Series> clearance, progress, rates;
  double t_end = 0.0;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const runtime::Recorder& tr = *traces[i];
    const std::string& n = pl.configurations[i];
    const std::vector<double> t = tr.values("t");
    if (!t.empty()) t_end = std::max(t_end, t.back());
    std::vector<double> mm;
    for (double c : tr.values("clearance_m")) mm.push_back(1e3 * std::min(c, 1.0));
    clearance.push_back({n, t, mm});
    progress.push_back({n, t, tr.values("cycles")});
    if (n != "cbf") rates.push_back({n + " reaction rate", t, tr.values("reaction_rate")});
    tr.write_csv(r.folder / fmt::format("trace-{}.csv", key(n)));
  }
  clearance.push_back({"D_s", {0.0, t_end}, {1e3 * ds, 1e3 * ds}});
  std::vector<std::pair<double, double>> moving;
  if (!traces.empty()) {
    const std::vector<double> t = traces[0]->values("t"), mv = traces[0]->values("hand_moving");
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (mv[i] > 0.5 && (i == 0 || mv[i - 1] < 0.5)) moving.push_back({t[i], t[i]});
      if (mv[i] > 0.5 && !moving.empty()) moving.back().second = t[i];
    }
  }
  write_svg(r.folder / "clearance.svg",
            render_svg_plot({fmt::format("Robot-person clearance, person {} (capped at 1 m; "
                                         "shaded: the hand is moving)",
                                         s.cell.seed),
                             "time [s]", "clearance [mm]", clearance, moving}));
  write_svg(r.folder / "progress.svg",
            render_svg_plot({"Path progress", "time [s]", "cycles completed", progress, {}}));
  std::vector<std::string> images = {"clearance.svg", "progress.svg"};
  if (!rates.empty()) {
    write_svg(r.folder / "reaction.svg",
              render_svg_plot({"Reaction rate (1 go on, 0 paused); shaded: the hand is moving",
                               "time [s]", "rate", rates, moving}));
    images.push_back("reaction.svg");
  }
  // run.mcap: CBF + prediction's first person when that configuration ran, else the first's.
  if (!traces.empty()) {
    std::size_t logged = 0;
    for (std::size_t i = 0; i < pl.configurations.size() && i < traces.size(); ++i)
      if (pl.configurations[i] == "cbf+prediction") logged = i;
    const std::string& config = pl.configurations[logged];
    for (const auto& st : stats)
      if (st.config == config && st.seed == s.cell.seed) {
        write_prediction_loop_log(r.folder / "run.mcap", s, config, st.seed, *traces[logged], st.events, ds);
        break;
      }
  }
  write_summary(r);

  std::string table = fmt::format(
      "{:<15} {:>5} {:>8} {:>9} {:>10} {:>9} {:>8} {:>7} {:>10} {:>7} {:>6} {:>14} {:>13} {:>7}\n",
      "config", "seed", "set", "min [mm]", "MuJoCo[mm]", "<Ds [s]", "infeas", "cycles", "pauses",
      "false", "reach", "toward late/in", "else paused", "wall s");
  for (const auto& st : stats)
    table += fmt::format(
        "{:<15} {:>5} {:>8} {:>9.1f} {:>10.1f} {:>9.2f} {:>8} {:>7.2f} {:>10} {:>7} {:>6} "
        "{:>14} {:>13} {:>7.1f}\n",
        st.config, st.seed, st.tuned ? "tuned" : "held-out", 1e3 * st.min_clearance,
        1e3 * st.min_clearance_mujoco, st.time_below_ds, st.infeasible_cycles, st.cycles,
        st.config == "cbf" ? std::string("-") : std::to_string(st.pauses),
        st.config == "cbf" ? std::string("-") : std::to_string(st.false_pauses), st.reaches,
        fmt::format("{}/{} of {}", st.toward_late, st.toward_entered, st.toward),
        st.config == "cbf" ? std::string("-")
                           : fmt::format("{} of {}", st.elsewhere_paused, st.elsewhere),
        st.wall_s);
  std::string split =
      fmt::format("{:<15} {:>9} {:>9} {:>10} {:>8} {:>8} {:>12} {:>16} {:>12}\n", "config", "set",
                  "min [mm]", "MuJoCo[mm]", "infeas", "cycles", "stopped", "within/never Ds",
                  "else free");
  for (const auto& c : pl.configurations)
    for (int which : {1, 2}) {
      const ConfigSummary m = summarise(c, stats, which);
      if (m.runs == 0) continue;
      split += fmt::format(
          "{:<15} {:>9} {:>9.1f} {:>10.1f} {:>8} {:>8.2f} {:>12} {:>16} {:>12}\n", c,
          which == 1 ? "tuned" : "held-out", 1e3 * m.min_clearance, 1e3 * m.min_clearance_mujoco,
          m.infeasible, m.cycles, pct(m.toward_stopped_share()),
          fmt::format("{}/{}", m.toward_entered, m.toward - m.toward_entered),
          c == "cbf" ? std::string("-") : pct(m.elsewhere_free_share()));
    }
  write_run_report(
      r,
      s.description +
          fmt::format("\n\n{} configurations x {} people (seeds {}..{}; tuned on the first {}, "
                      "the others held out), {:g} s each, D_s = {:.0f} mm. Clearances are "
                      "absolute surface distances (true robot capsules against the true "
                      "person's capsules; MuJoCo: its geoms), not relative to D_s; the "
                      "acceptance asks for at least D_s - 10 mm.",
                      pl.configurations.size(), pl.people, s.cell.seed, s.cell.seed + pl.people - 1,
                      pl.tuned_people, s.duration, 1e3 * ds),
      "Files: runs.csv (one row per configuration and person), reaches.csv (one row per reach), "
      "decisions.csv (one row per Alg. 2 decision or pause), "
      "trace-<config>.csv (first person, 50 Hz), config.yaml, summary.json, run.mcap (the first person "
      "of cbf+prediction: clearance, decisions, events; `tandem serve --replay`).",
      {{"Per configuration and person", table, {}},
       {"Tuned vs held-out people (stopped: of the reaches toward the robot whose hand came "
        "within D_s, the share with the tip below 1 cm/s by then; within/never: how many came "
        "within D_s and how many never did, the latter not judged)",
        split,
        {}},
       {"Plots (first person)", "", images}});
  return r;
}

}  // namespace tandem::app
