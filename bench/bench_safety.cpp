// BM_SafetyCycle (issue 6): one cycle of the whole-body safety filter on a UR5 with a person
// next to it — robot capsules and their point kinematics, distances for 6 links x 12 body
// capsules, the barrier rows of eq. (6.8)-(6.16), and the QP of eq. (6.17). The inputs are a
// recorded closed loop (1 kHz, the tip going back and forth along a line that the person's
// left forearm and hand reach across), replayed in order so that the warm start sees a real
// sequence. Counters: mean and p99 of the per-cycle time (steady_clock around update()), the
// share of cycles with an active barrier and of fallback cycles.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "tandem/model/data_paths.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/safety/cartesian_pd.hpp"
#include "tandem/safety/potential_field.hpp"
#include "tandem/safety/safety_filter.hpp"
#include "tandem/safety/speed_separation.hpp"

namespace {

using namespace tandem;
using namespace tandem::safety;

struct Recording {
  std::vector<SafetyFilterInput> inputs;
  std::vector<model::HumanBody> bodies;
};

/// A person standing 0.75 m in front of the robot (robot on a 0.8 m table), the left arm
/// reaching over the table: elbow, wrist and hand swing across the tip's path every 2 s.
model::HumanBody person(const model::HumanModel& h, double t) {
  Pose X;
  X.position = Vec3(-0.75, -0.1, -0.8);  // facing +x, towards the robot
  model::SkeletonFrame s = model::standing_skeleton(h, X, t);
  const double phase = 0.5 - 0.5 * std::cos(M_PI * t);  // 0..1..0, period 2 s
  const auto at = [&](model::SkeletonJoint j) -> Vec3& {
    return s.position[static_cast<std::size_t>(model::index(j))];
  };
  const Vec3 shoulder = at(model::SkeletonJoint::shoulder_left);
  const Vec3 reach = Vec3(0.55 * phase, -0.1 * phase, 0.35 + 0.1 * phase);  // forward and up
  at(model::SkeletonJoint::elbow_left) = shoulder + reach.normalized() * 0.33;
  at(model::SkeletonJoint::wrist_left) =
      at(model::SkeletonJoint::elbow_left) + reach.normalized() * 0.26;
  at(model::SkeletonJoint::hand_left) =
      at(model::SkeletonJoint::wrist_left) + reach.normalized() * 0.08;
  model::HumanBody b;
  model::build_human_body(h, s, nullptr, b);
  return b;
}

Recording record(const model::RobotDescription& robot, const model::HumanModel& human,
                 const model::Kinematics& kin, int n) {
  Recording r;
  r.bodies.reserve(static_cast<std::size_t>(n));
  r.inputs.reserve(static_cast<std::size_t>(n));
  SafetyFilterParams p;
  SafetyFilter f(p, kin);
  const CartesianPd pd(CartesianPdParams{});
  JointVec q = robot.home, qd = JointVec::Zero(6);
  const Pose tip0 = kin.fk(q);
  for (int k = 0; k < n; ++k) {
    const double t = k * p.period;
    // Endpoint velocities of the capsules by central differences of the scripted motion.
    model::HumanBody b = person(human, t);
    const model::HumanBody bp = person(human, t + 1e-4), bm = person(human, t - 1e-4);
    for (std::size_t i = 0; i < b.parts.size(); ++i) {
      b.parts[i].velocity_a = (bp.parts[i].capsule.a - bm.parts[i].capsule.a) / 2e-4;
      b.parts[i].velocity_b = (bp.parts[i].capsule.b - bm.parts[i].capsule.b) / 2e-4;
    }
    r.bodies.push_back(b);
    CartesianReference ref;
    ref.pose = tip0;
    const double s = 0.25 * std::sin(0.5 * M_PI * t);  // ±0.25 m along y, period 4 s
    ref.pose.position = tip0.position + Vec3(0.0, s, 0.0);
    ref.twist[1] = 0.25 * 0.5 * M_PI * std::cos(0.5 * M_PI * t);
    Jacobian6 J;
    kin.jacobian(q, J);
    SafetyFilterInput in;
    in.q = q;
    in.qd = qd;
    pd.update(ref, kin.fk(q), J * qd, in.xdd_des);
    r.inputs.push_back(in);
    SafetyFilterOutput out;
    in.human = &r.bodies.back();
    f.update(in, out);
    q = out.q_cmd;
    qd = out.qd_cmd;
  }
  for (std::size_t k = 0; k < r.inputs.size(); ++k) r.inputs[k].human = &r.bodies[k];
  return r;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

void safety_cycle(benchmark::State& st, int rows_per_link) {
  const auto robot = model::load_robot(model::find_robot_file("ur5"));
  const auto human = model::load_human(model::find_human_file("default"));
  model::Kinematics kin(robot);
  const Recording rec = record(robot, human, kin, 8000);
  SafetyFilterParams p;
  p.barriers.capsules_per_link = rows_per_link;
  SafetyFilter f(p, kin);
  SafetyFilterOutput out;
  std::vector<double> us;
  us.reserve(1 << 22);
  std::size_t k = 0;
  long constrained = 0, fallback = 0, cycles = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    f.update(rec.inputs[k], out);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(out.qdd.data());
    if (us.size() < us.capacity())
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    constrained += out.mode == SafetyMode::constrained ? 1 : 0;
    fallback += out.mode == SafetyMode::fallback ? 1 : 0;
    ++cycles;
    if (++k == rec.inputs.size()) k = 0;
  }
  double mean = 0.0;
  for (double x : us) mean += x;
  mean /= std::max<std::size_t>(1, us.size());
  st.counters["mean_us"] = mean;
  st.counters["p99_us"] = percentile(us, 0.99);
  st.counters["max_us"] = percentile(us, 1.0);
  st.counters["rows"] = out.rows;
  st.counters["constrained_share"] = static_cast<double>(constrained) / std::max(1L, cycles);
  st.counters["fallback_share"] = static_cast<double>(fallback) / std::max(1L, cycles);
}
// One barrier row per robot capsule (eq. 6.8, the thesis).
void BM_SafetyCycle(benchmark::State& st) { safety_cycle(st, 1); }
BENCHMARK(BM_SafetyCycle);
// Rows against the 3 nearest body parts, the row count of the safety scenarios.
void BM_SafetyCycleThreeRows(benchmark::State& st) { safety_cycle(st, 3); }
BENCHMARK(BM_SafetyCycleThreeRows);

// The two baselines on the same recording, for the comparison table.
void BM_PotentialFieldCycle(benchmark::State& st) {
  const auto robot = model::load_robot(model::find_robot_file("ur5"));
  const auto human = model::load_human(model::find_human_file("default"));
  model::Kinematics kin(robot);
  const Recording rec = record(robot, human, kin, 2000);
  PotentialField f(PotentialFieldParams{}, kin);
  PotentialFieldOutput out;
  std::size_t k = 0;
  for (auto _ : st) {
    f.update(rec.inputs[k], out);
    benchmark::DoNotOptimize(out.qdd.data());
    if (++k == rec.inputs.size()) k = 0;
  }
}
BENCHMARK(BM_PotentialFieldCycle);

void BM_SpeedSeparationCycle(benchmark::State& st) {
  const auto robot = model::load_robot(model::find_robot_file("ur5"));
  const auto human = model::load_human(model::find_human_file("default"));
  model::Kinematics kin(robot);
  const Recording rec = record(robot, human, kin, 2000);
  RobotBody body(kin);
  SpeedSeparationMonitor m(SsmParams{});
  SsmOutput out;
  std::size_t k = 0;
  for (auto _ : st) {
    body.update(rec.inputs[k].q, rec.inputs[k].qd);
    m.update(body, rec.inputs[k].human, 1e-3, out);
    benchmark::DoNotOptimize(out.scale);
    if (++k == rec.inputs.size()) k = 0;
  }
}
BENCHMARK(BM_SpeedSeparationCycle);

}  // namespace
