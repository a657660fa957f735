#include "tandem/app/coaching_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <Eigen/LU>
#include <fmt/format.h>

#include "tandem/app/csv_log.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/progress_bar.hpp"
#include "tandem/app/report_html.hpp"
#include "tandem/app/rms_accumulator.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/interaction/coaching_controller.hpp"
#include "tandem/motion/dmp_obstacle_coupling.hpp"
#include "tandem/motion/path_join.hpp"
#include "tandem/motion/quaternion_dmp.hpp"
#include "tandem/motion/trajectory_record.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

double CoachingRun::metric(const std::string& key) const {
  for (const auto& m : metrics)
    if (m.key == key) return m.value;
  throw std::out_of_range("no metric " + key);
}

namespace {

using interaction::CoachingPhase;
using interaction::CoachingReference;

/// J: a limited draw leaves T = δ up to the rounding of T − (T − δ) (a few ulp of a 1-10 J tank,
/// ~1e-15 J); a full draw that happens to leave less than this above δ is counted too.
constexpr double kTankFloorRounding = 1e-12;
constexpr double kBooksTolerance = 1e-9;      ///< J, see the checks
constexpr double kDenseJoinTolerance = 1e-8;  ///< m, rad, see the checks

/// Eq. 4.30 solved independently of motion::PathJoiner (which eliminates the constraints and
/// factorises the banded reduced system): the full dense KKT system [2H Aᵀ; A 0][y; λ] =
/// [2 y_rtn; b], H = I + ε DᵀD, by LU with partial pivoting, in the chart of join_pose_path
/// (positions; log(q q_release⁻¹)). Returns the largest difference to `j.joined` over the
/// samples and the 6 coordinates (m, rad).
double dense_join_deviation(const CoachingJoin& j, double eps) {
  const auto n = static_cast<Eigen::Index>(j.retained.size());
  const Quat qi = j.release.orientation.normalized().conjugate();
  auto coords = [&](const Pose& X) -> Vec6 {
    Vec6 v;
    v << X.position, quat_log(X.orientation * qi);
    return v;
  };
  MatX K = MatX::Zero(n + 2, n + 2);
  for (Eigen::Index i = 0; i + 2 < n; ++i) {  // 2 ε DᵀD, D the second difference
    const Eigen::Index c[3] = {i, i + 1, i + 2};
    const double d[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) K(c[a], c[b]) += 2.0 * eps * d[a] * d[b];
  }
  K.topLeftCorner(n, n).diagonal().array() += 2.0;
  K(n, 0) = K(0, n) = 1.0;                    // y[0] = y_cr[N]
  K(n + 1, 0) = K(0, n + 1) = 1.0;            // y[0] − y[1] = y_cr[N−1] − y_cr[N]
  K(n + 1, 1) = K(1, n + 1) = -1.0;
  MatX rhs(n + 2, 6);
  for (Eigen::Index i = 0; i < n; ++i)
    rhs.row(i) = 2.0 * coords(j.retained[static_cast<std::size_t>(i)]).transpose();
  const Vec6 last = coords(j.release), prev = coords(j.release_prev);
  rhs.row(n) = last.transpose();
  rhs.row(n + 1) = (prev - last).transpose();
  const MatX y = K.partialPivLu().solve(rhs);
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

/// The nominal path: the pose DMP's rollout at the control period, in scenario time (the path
/// starts after lead_time; before it the start, after it the goal, both at rest).
class NominalPath {
 public:
  NominalPath(motion::PoseTrajectory traj, double lead, double dt)
      : traj_(std::move(traj)), lead_(lead), dt_(dt) {}
  CoachingReference at(double t) const {
    const double u = (t - lead_) / dt_;
    CoachingReference r;
    if (u <= 0.0) {
      r.pose = traj_.pose.front();
      return r;
    }
    const auto last = traj_.size() - 1;
    if (u >= static_cast<double>(last)) {
      r.pose = traj_.pose.back();
      return r;
    }
    const auto i = static_cast<std::size_t>(u);
    const double f = u - static_cast<double>(i);
    const Pose& a = traj_.pose[i];
    const Pose& b = traj_.pose[i + 1];
    r.pose.position = a.position + f * (b.position - a.position);
    r.pose.orientation = quat_slerp(a.orientation, b.orientation, f);
    r.velocity = (1 - f) * traj_.velocity[i].vector() + f * traj_.velocity[i + 1].vector();
    r.acceleration =
        (1 - f) * traj_.acceleration[i].vector() + f * traj_.acceleration[i + 1].vector();
    return r;
  }
  Pose pose(double t) const { return at(t).pose; }
  double end_time() const { return lead_ + dt_ * static_cast<double>(traj_.size() - 1); }
  const motion::PoseTrajectory& trajectory() const { return traj_; }

 private:
  motion::PoseTrajectory traj_;
  double lead_, dt_;
};

/// A joined path as a reference: samples `dt` apart from t0, velocities and accelerations by
/// central differences, linear in between.
class JoinedReference {
 public:
  JoinedReference(std::vector<Pose> poses, double t0, double dt)
      : p_(std::move(poses)), t0_(t0), dt_(dt) {
    const std::size_t n = p_.size();
    v_.assign(n, Vec6::Zero());
    a_.assign(n, Vec6::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(n - 1, i + 1);
      const double h = dt_ * static_cast<double>(hi - lo);
      v_[i].head<3>() = (p_[hi].position - p_[lo].position) / h;
      v_[i].tail<3>() = angular_velocity_between(p_[lo].orientation, p_[hi].orientation, h);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(n - 1, i + 1);
      a_[i] = (v_[hi] - v_[lo]) / (dt_ * static_cast<double>(hi - lo));
    }
  }
  double end_time() const { return t0_ + dt_ * static_cast<double>(p_.size() - 1); }
  CoachingReference at(double t) const {
    const double u = std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(p_.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(u), p_.size() - 2);
    const double f = u - static_cast<double>(i);
    CoachingReference r;
    r.pose.position = p_[i].position + f * (p_[i + 1].position - p_[i].position);
    r.pose.orientation = quat_slerp(p_[i].orientation, p_[i + 1].orientation, f);
    r.velocity = (1 - f) * v_[i] + f * v_[i + 1];
    r.acceleration = (1 - f) * a_[i] + f * a_[i + 1];
    return r;
  }

 private:
  std::vector<Pose> p_;
  std::vector<Vec6> v_, a_;
  double t0_, dt_;
};

/// The coaching experiment as one cell component at the control rate.
class CoachingProgram : public sim::CellController {
 public:
  CoachingProgram(const Scenario& s, const NominalPath& nominal, const Vec3& p_tcp_handle,
                  double period, CoachingRun& run)
      : s_(s),
        c_(s.coaching),
        nominal_(nominal),
        p_tcp_handle_(p_tcp_handle),
        period_(period),
        run_(run),
        controller_(s.robot_description, *s.tool_description, s.coaching.controller),
        record_(static_cast<std::size_t>(s.duration * s.coaching.record_rate) + 16,
                std::max<std::size_t>(1, s.coaching.corrections.size())),
        history_(static_cast<std::size_t>(std::lround(s.coaching.join_period / period)) + 2) {
    const auto n = static_cast<std::size_t>(s.duration / period) + 16;
    for (auto* v : {&run_.t, &run_.phase, &run_.force_x, &run_.force_y, &run_.force_z,
                    &run_.stiffness_x, &run_.stiffness_z, &run_.damping_x, &run_.braking,
                    &run_.tank, &run_.speed, &run_.tank_stored, &run_.tank_drawn})
      v->reserve(n);
    for (auto* v : {&run_.reference, &run_.setpoint, &run_.tcp, &run_.intent}) v->reserve(n);
    record_every_ = std::max(1L, std::lround(1.0 / (s.coaching.record_rate * period)));
    nominal_k_ = s.coaching.controller.coaching.stiffness.nominal;
  }
  double period() const override { return period_; }

  void tick(sim::Cell& cell) override {
    const double t = cell.time();
    const sim::RobotState st = cell.read_joint_state();
    const Wrench ft = cell.read_ft();
    if (first_) {
      controller_.reset(st.q, ft);
      first_ = false;
    }
    // The reference: the joined path after a release (it is the new path to track, to its end:
    // no jump where it meets the retained path), else the old (nominal) path.
    CoachingReference ref;
    bool on_path = true;
    if (join_ && t <= join_->end_time() && phase_ != CoachingPhase::correcting) {
      ref = join_->at(t);
      on_path = t >= reach_at_;
    } else {
      ref = nominal_.at(t);
    }
    // The operator: along the nominal path plus the correction offset while grasping; the hand
    // hovers at the handle otherwise (so that a grasp starts where the handle is).
    // Grasping, the person moves the hand on with the path from where the handle was at the
    // grasp, plus the correction offset (so the intent is continuous at the grasp).
    Vec3 intent = cell.handle_position();
    const CoachingCorrection* now = nullptr;
    for (const auto& corr : c_.corrections)
      if (t >= corr.start && t < corr.end) now = &corr;
    if (now != active_) {
      active_ = now;
      if (now) grasp_handle_ = cell.handle_position() - nominal_.pose(t) * p_tcp_handle_;
    }
    if (now)
      intent = nominal_.pose(t) * p_tcp_handle_ + grasp_handle_ +
               now->offset * correction_profile(*now, t);
    const Vec3 v_intent = have_intent_ ? Vec3((intent - last_intent_) / period_) : Vec3::Zero();
    last_intent_ = intent;
    have_intent_ = true;
    cell.set_hand_intent(intent, v_intent);

    const CoachingPhase before = phase_;
    interaction::CoachingInput in{st.q, ft, true, ref, on_path, period_};
    interaction::CoachingOutput out;
    const Status status = controller_.update(in, out);
    cell.command_joint_positions(out.q_command);
    const auto& co = out.coaching;
    phase_ = co.phase;
    history_[k_ % history_.size()] = co.admittance.setpoint;

    if (k_ % record_every_ == 0 && usable(status)) record_.record(t, out.sensing.X_WT);
    if (co.events.grasped) {
      ++grasps_;
      if (before == CoachingPhase::rejoining) ++interrupted_;  // a new correction before the rejoin
      if (record_.size() > 0 && !record_.correcting()) record_.mark_correction_start();
    }
    if (co.events.released) {
      ++releases_;
      if (record_.correcting()) record_.mark_correction_end();
      make_join(t, co.release_pose);
    }
    if (co.events.rejoined) {
      ++rejoins_;
      if (!(co.tank.stiffness.array() >= nominal_k_.array()).all()) ++rejoined_soft_;
      if (release_time_ >= 0) rejoin_times_.push_back(t - release_time_);
    }
    // Bookkeeping of the acceptance items, every period.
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
    const bool asks = co.tank.stiffening && !co.tank.waiting &&
                      co.tank.rate.dot(co.error.cwiseAbs2()) > 0.0;
    if (at_floor && (co.tank.drawn > 0.0 || asks)) ++limited_draws_;
    // The spring's books: what the stiffness rise of this period puts into the spring at the
    // period's error, ½ Σ Δk_i x̃_i² (eq. 4.25), is what was drawn. Not in a period with a grasp or
    // release (soften() lowers K_d after the update).
    if (!co.events.grasped && !co.events.released) {
      const Vec6 dk = (co.tank.stiffness - co.stiffness).cwiseMax(0.0);
      spring_books_error_ =
          std::max(spring_books_error_, std::abs(0.5 * dk.dot(co.error.cwiseAbs2()) - co.tank.drawn));
    }
    const bool soft = !(co.stiffness.array() >= nominal_k_.array()).all();
    if (before == CoachingPhase::rejoining && soft && !co.braking) ++unbraked_soft_;
    if (before == CoachingPhase::correcting) {
      peak_correcting_speed_ =
          std::max(peak_correcting_speed_, co.admittance.velocity.head<3>().norm());
      if (co.braking) braking_time_ += period_;
    }
    max_intervals_ = std::max(max_intervals_, co.tank.intervals);
    const Vec3 x = cell.tcp_pose().position;
    if (grasps_ == 0 && !cell.grasping() && t > s_.coaching.path.lead_time) {  // nobody touches yet
      tcp_error_.add((x - ref.pose.position).norm());
      setpoint_error_.add((co.admittance.setpoint.position - ref.pose.position).norm());
    }
    if (grasps_ > 0 && grasps_ == rejoins_ && phase_ == CoachingPhase::tracking && !cell.grasping())
      after_error_.add((x - ref.pose.position).norm());

    run_.t.push_back(t);
    run_.phase.push_back(static_cast<double>(phase_));
    const Vec6& F = out.sensing.wrench_tcp_W;
    run_.force_x.push_back(F[0]);
    run_.force_y.push_back(F[1]);
    run_.force_z.push_back(F[2]);
    run_.stiffness_x.push_back(co.stiffness[0]);
    run_.stiffness_z.push_back(co.stiffness[2]);
    run_.damping_x.push_back(co.damping[0]);
    run_.braking.push_back(co.braking ? 1.0 : 0.0);
    run_.tank.push_back(co.tank.tank_energy);
    run_.tank_stored.push_back(co.tank.stored);
    run_.tank_drawn.push_back(co.tank.drawn);
    run_.speed.push_back(co.admittance.velocity.head<3>().norm());
    run_.reference.push_back(ref.pose.position);
    run_.setpoint.push_back(co.admittance.setpoint.position);
    run_.tcp.push_back(x);
    run_.intent.push_back(intent);
    ++k_;
  }

  /// Eq. 4.30 at a release: from the release point, with the release step, to the old path
  /// from the corresponding point on, join_period apart.
  void make_join(double t, const Pose& release) {
    release_time_ = t;
    const double dt = c_.join_period;
    const double end = nominal_.end_time() + std::max(0.0, s_.coaching.path.tail_time - 0.2);
    const auto n = static_cast<std::size_t>(std::floor((end - t) / dt)) + 1;
    join_.reset();
    if (n < 3) return;  // released at the very end: the old path's goal is the reference
    CoachingJoin j;
    j.t_release = t;
    j.release = release;
    const auto back = static_cast<std::size_t>(std::lround(dt / period_));
    j.release_prev = history_[(k_ + history_.size() - back) % history_.size()];
    j.corresponding = nominal_.pose(t);
    for (std::size_t i = 0; i < n; ++i)
      j.retained.push_back(nominal_.pose(t + dt * static_cast<double>(i)));
    motion::PathJoinParams jp = c_.join;
    jp.epsilon = motion::equivalent_epsilon(c_.join.epsilon, c_.join_period_ref, dt);
    j.joined = motion::join_pose_path(j.retained, j.release_prev, j.release, jp);
    // Constraints of eq. 4.30 on the poses returned (positions; orientations in the release chart).
    const Quat qi = release.orientation.conjugate();
    auto coords = [&](const Pose& X) -> Vec6 {
      Vec6 v;
      v << X.position, quat_log(X.orientation * qi);
      return v;
    };
    const Vec6 y1 = coords(j.joined[0]), y2 = coords(j.joined[1]);
    const Vec6 cr_n = coords(j.release), cr_n1 = coords(j.release_prev);
    j.constraint_residual = std::max((y1 - cr_n).cwiseAbs().maxCoeff(),
                                     ((cr_n1 - cr_n) - (y1 - y2)).cwiseAbs().maxCoeff());
    auto gap = [&](std::size_t i) {
      return std::max((j.joined[i].position - j.retained[i].position).norm(),
                      orientation_error(j.retained[i].orientation, j.joined[i].orientation).norm());
    };
    std::size_t reach = n;
    for (std::size_t i = n; i-- > 0;) {
      if (gap(i) > c_.join_tolerance) break;
      reach = i;
    }
    j.final_gap = gap(n - 1);
    j.reach_time = reach < n ? dt * static_cast<double>(reach) : -1.0;
    reach_at_ = reach < n ? t + j.reach_time : std::numeric_limits<double>::infinity();
    join_ = std::make_unique<JoinedReference>(j.joined, t, dt);
    run_.joins.push_back(std::move(j));
  }

  const motion::TrajectoryRecord& record() const { return record_; }
  const interaction::CoachingController& controller() const { return controller_; }

  int grasps_ = 0, releases_ = 0, rejoins_ = 0, rejoined_soft_ = 0, max_intervals_ = 0,
      interrupted_ = 0;
  long unbraked_soft_ = 0, limited_draws_ = 0;
  double min_tank_ = std::numeric_limits<double>::infinity();
  double books_error_ = 0, spring_books_error_ = 0;  // J, largest over the periods
  double peak_correcting_speed_ = 0, braking_time_ = 0;
  std::vector<double> rejoin_times_;
  Accumulator tcp_error_, setpoint_error_, after_error_;
  CoachingPhase phase_ = CoachingPhase::tracking;

 private:
  const Scenario& s_;
  const CoachingScenario& c_;
  const NominalPath& nominal_;
  Vec3 p_tcp_handle_;
  double period_;
  CoachingRun& run_;
  interaction::CoachingController controller_;
  motion::TrajectoryRecord record_;
  std::vector<Pose> history_;  // set-points of the last periods (ring)
  std::unique_ptr<JoinedReference> join_;
  double tank_floor_ = c_.controller.coaching.stiffness.tank.min_energy;  // δ, J
  double last_tank_ = 0;
  bool have_tank_ = false;
  double reach_at_ = 0, release_time_ = -1;
  Vec6 nominal_k_{Vec6::Zero()};
  long record_every_ = 10, k_ = 0;
  bool first_ = true, have_intent_ = false;
  Vec3 last_intent_{Vec3::Zero()};
  const CoachingCorrection* active_ = nullptr;  // the correction the hand is doing now
  Vec3 grasp_handle_{Vec3::Zero()};             // handle minus nominal handle point at the grasp
};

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

}  // namespace

CoachingRun simulate_coaching(const Scenario& s, bool progress) {
  const auto t_start = std::chrono::steady_clock::now();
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
  for (int k = 0; k <= m; ++k) {
    demo_t.push_back(c.path.duration * k / m);
    demo_x.push_back(demo_pose(c.path, X_home, demo_t.back()));
  }
  motion::DmpParams dp = c.segmentation.dmp;
  dp.basis_count = basis_for(c.segmentation, c.path.duration);
  const motion::PoseDmp taught(dp, demo_t, demo_x);
  const NominalPath nominal(taught.rollout(period), c.path.lead_time, period);
  run.nominal = positions(taught.rollout(1.0 / c.record_rate));

  // 2. The cell with the operator grasping at each correction.
  sim::HandBehaviour hand = s.operator_behaviour;
  hand.grasps.clear();
  for (const auto& corr : c.corrections) hand.grasps.emplace_back(corr.start, corr.end);
  sim::Cell cell(robot, tool, s.cell, true, hand);
  CoachingProgram program(s, nominal, p_tcp_handle, period, run);
  cell.add_controller(program);
  ProgressBar bar(s.name, progress);
  const long steps = std::lround(s.duration / cell.physics_dt());
  for (long k = 0; k < steps; ++k) {
    cell.step();
    if (k % 400 == 0) bar.update(static_cast<double>(k) / static_cast<double>(steps));
  }
  bar.finish();
  const double sim_time = cell.time();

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
  const double join_eps = motion::equivalent_epsilon(c.join.epsilon, c.join_period_ref, c.join_period);
  for (auto& j : run.joins) {
    j.dense_deviation = dense_join_deviation(j, join_eps);
    dense_dev = std::max(dense_dev, j.dense_deviation);
    residual = std::max(residual, j.constraint_residual);
    final_gap = std::max(final_gap, j.final_gap);
    if (j.reach_time < 0) never_reached = true;
    reach = std::max(reach, j.reach_time);
  }
  const double rejoin_max =
      program.rejoin_times_.empty()
          ? 0.0
          : *std::max_element(program.rejoin_times_.begin(), program.rejoin_times_.end());
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const auto& nominal_k = c.controller.coaching.stiffness.nominal;
  auto& mv = run.metrics;
  mv = {
      {"corrections", "corrections configured", static_cast<double>(c.corrections.size()), ""},
      {"grasps_detected", "grasps detected (tracking/rejoining -> correcting)",
       static_cast<double>(program.grasps_), ""},
      {"releases_detected", "releases detected (correcting -> rejoining)",
       static_cast<double>(program.releases_), ""},
      {"rejoins", "back to tracking at nominal stiffness (rejoining -> tracking)",
       static_cast<double>(program.rejoins_), ""},
      {"interrupted_rejoins", "rejoining phases ended by a new grasp (braking damper on)",
       static_cast<double>(program.interrupted_), ""},
      {"min_tank_energy_j", "lowest tank energy over every period", program.min_tank_, "J"},
      {"tank_delta_j", "tank lower bound delta", run.tank_floor, "J"},
      {"tank_limited_draws",
       "periods whose stiffening draw the tank could not pay in full (eq. 4.27 plan unpaid)",
       static_cast<double>(program.limited_draws_), ""},
      {"tank_books_error_j", "largest |T - T_prev - (stored - drawn)| over the periods",
       program.books_error_, "J"},
      {"spring_books_error_j",
       "largest |1/2 sum dk_i e_i^2 - drawn| over the periods (stiffness rise paid by the tank)",
       program.spring_books_error_, "J"},
      {"stiffening_intervals_max", "most stiffening intervals after one release (eq. 4.27 steps)",
       static_cast<double>(program.max_intervals_), ""},
      {"rejoin_time_max_s", "release to tracking, longest", rejoin_max, "s"},
      {"unbraked_soft_periods",
       "rejoining periods below nominal stiffness without the braking damper",
       static_cast<double>(program.unbraked_soft_), ""},
      {"peak_correcting_speed", "peak TCP set-point speed while correcting",
       program.peak_correcting_speed_, "m/s"},
      {"braking_time_s", "time with the braking damper on while correcting", program.braking_time_,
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
       1e3 * program.tcp_error_.peak, "mm"},
      {"tracking_setpoint_error_max_mm",
       "set-point to reference while tracking, before anybody touches, max",
       1e3 * program.setpoint_error_.peak, "mm"},
      {"after_rejoin_tcp_error_max_mm",
       "TCP to reference while tracking after the last rejoin, max",
       1e3 * program.after_error_.peak, "mm"},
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
  if (program.grasps_ != n_corr)
    failed.push_back(fmt::format("{} grasps detected for {} corrections", program.grasps_, n_corr));
  if (program.releases_ != n_corr)
    failed.push_back(
        fmt::format("{} releases detected for {} corrections", program.releases_, n_corr));
  // Tank (T >= delta is the tank's own clamp, so it is reported, not checked): every period's
  // books close, the stiffness rise is what was paid for, and the eq. 4.27 plan was always paid.
  // 1e-9 J: the sums are of O(1 J) terms, each rounded to ~1e-16 J, over 1e4 periods at most.
  if (program.books_error_ > kBooksTolerance)
    failed.push_back(fmt::format("tank books off by {:.3g} J in a period (> {:g} J)",
                                 program.books_error_, kBooksTolerance));
  if (program.spring_books_error_ > kBooksTolerance)
    failed.push_back(fmt::format("stiffness rise and energy drawn differ by {:.3g} J (> {:g} J)",
                                 program.spring_books_error_, kBooksTolerance));
  if (program.limited_draws_ > 0)
    failed.push_back(fmt::format(
        "{} stiffening draws the tank could not pay in full (the eq. 4.27 plan was unpaid)",
        program.limited_draws_));
  // Stiffness back to nominal after every release, or the braking damper on until it is.
  if (program.rejoined_soft_ > 0)
    failed.push_back(fmt::format("{} rejoins below nominal stiffness", program.rejoined_soft_));
  if (program.unbraked_soft_ > 0)
    failed.push_back(
        fmt::format("{} rejoining periods below nominal stiffness without the braking damper",
                    program.unbraked_soft_));
  // A run may end while the stiffness is still coming back, as long as the braking damper is on.
  const bool still_braking =
      program.phase_ == CoachingPhase::rejoining && !run.braking.empty() &&
      run.braking.back() > 0.5 &&
      !(program.controller().coaching().stiffness().stiffness().array() >= nominal_k.array()).all();
  if (program.rejoins_ + program.interrupted_ + (still_braking ? 1 : 0) < program.releases_)
    failed.push_back(fmt::format(
        "{} releases but only {} rejoins at nominal stiffness ({} interrupted by a grasp)",
        program.releases_, program.rejoins_, program.interrupted_));
  if (static_cast<int>(run.joins.size()) != program.releases_)
    failed.push_back(
        fmt::format("{} joined paths for {} releases", run.joins.size(), program.releases_));
  // The constraints of eq. 4.30 hold by construction (the solver assigns the first two samples);
  // the optimum itself is checked against the dense solve. Both solves are exact up to rounding
  // amplified by cond(I + eps D'D) <= 1 + 16 eps = 2.6e7 (eps = 2 at 0.3 s carried to 10 ms):
  // 2.6e7 x 2.2e-16 x ~1 m = 6e-9 m, hence 1e-8 (measured 6e-11 to 1.2e-10 on the shipped
  // scenarios).
  if (dense_dev > kDenseJoinTolerance)
    failed.push_back(fmt::format(
        "joined path differs from the dense KKT solve of eq. 4.30 by {:.3g} (> {:g} m, rad)",
        dense_dev, kDenseJoinTolerance));
  if (never_reached || final_gap > c.join_tolerance)
    failed.push_back(fmt::format("a joined path ends {:.3f} mm from the retained path (> {:g} mm)",
                                 1e3 * final_gap, 1e3 * c.join_tolerance));
  if (1e3 * program.tcp_error_.peak > c.max_tracking_error_mm)
    failed.push_back(fmt::format("tracking error {:.3f} mm > {:g} mm before the first grasp",
                                 1e3 * program.tcp_error_.peak, c.max_tracking_error_mm));
  if (program.controller().event_count() > 0) {
    const auto& cc = program.controller();
    std::string kinds;
    for (std::size_t i = 0; i < cc.stored_events() && i < 5; ++i)
      kinds += fmt::format("{}{} at {:.3f} s", i ? ", " : "",
                           interaction::to_string(cc.event(i).event), cc.event(i).time);
    failed.push_back(fmt::format("{} controller fault events ({})", cc.event_count(), kinds));
  }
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
  const CoachingRun run = simulate_coaching(s, o.progress);
  RunResult r;
  r.scenario = s.name;
  r.metrics = run.metrics;
  r.failed_checks = run.failed_checks;
  r.folder = make_run_folder(o.runs_root, s.name);
  YAML::Emitter cfg;
  cfg << s.resolved();
  write_text_file(r.folder / "config.yaml",
                  std::string("# resolved configuration of this run\n") + cfg.c_str() + "\n");
  write_text_file(r.folder / "summary.json", r.to_json().dump(2) + "\n");

  // signals.csv at the scenario's record rate.
  SignalLog log(
      {"t",           "phase",     "force_x",    "force_y",     "force_z",    "stiffness_x",
       "stiffness_z", "damping_x", "braking",    "tank_energy", "speed",      "ref_x",
       "ref_y",       "ref_z",     "setpoint_x", "setpoint_y",  "setpoint_z", "tcp_x",
       "tcp_y",       "tcp_z",     "intent_x",   "intent_y",    "intent_z"},
      run.t.size() / 2 + 2);
  const long every = std::max(1L, std::lround(s.controller_rate / s.record_rate));
  for (std::size_t i = 0; i < run.t.size(); i += static_cast<std::size_t>(every)) {
    log.new_row();
    const double row[] = {run.t[i],
                          run.phase[i],
                          run.force_x[i],
                          run.force_y[i],
                          run.force_z[i],
                          run.stiffness_x[i],
                          run.stiffness_z[i],
                          run.damping_x[i],
                          run.braking[i],
                          run.tank[i],
                          run.speed[i],
                          run.reference[i].x(),
                          run.reference[i].y(),
                          run.reference[i].z(),
                          run.setpoint[i].x(),
                          run.setpoint[i].y(),
                          run.setpoint[i].z(),
                          run.tcp[i].x(),
                          run.tcp[i].y(),
                          run.tcp[i].z(),
                          run.intent[i].x(),
                          run.intent[i].y(),
                          run.intent[i].z()};
    for (std::size_t k = 0; k < std::size(row); ++k) log.set(k, row[k]);
  }
  log.write_csv(r.folder / "signals.csv");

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
  std::vector<Metric> table;
  for (const auto& m : r.metrics) table.push_back({m.label, m.value, m.unit});
  std::string text = s.description;
  text += r.passed() ? "\n\nAll checks passed." : "\n\nFailed checks:";
  for (const auto& f : r.failed_checks) text += "\n- " + f;
  write_report_html(
      r.folder / "report.html",
      render_report_html(
          "Tandem run: " + s.name, table,
          {{"Run", text + "\n\nFiles: signals.csv, config.yaml, summary.json.", {}},
           {"Coaching",
            "As thesis figs. 4.4-4.9: force, stiffness, braking damper, tank; joined paths; taught "
            "and "
            "modified paths; new start and goal; manual correction vs repulsive term.",
            figures}}));
  return r;
}

}  // namespace tandem::app
