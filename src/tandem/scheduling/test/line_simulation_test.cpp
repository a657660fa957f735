// Line simulation: every executed cycle is a valid execution (each task once, precedences,
// no overlap), runs are reproducible, and without variability the static plan is replayed.
#include "tandem/scheduling/line_simulation.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace tandem::scheduling {
namespace {

TaskModel counterweight() {
  return load_task_model(std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/counterweight-line.yaml");
}

/// Empty when the trace executes every task once successfully, respects precedences and
/// never runs two tasks at once on a worker.
std::string trace_violations(const TaskModel& m, const CycleMetrics& c) {
  std::vector<int> ok(static_cast<std::size_t>(m.task_count()), 0);
  std::vector<double> end(static_cast<std::size_t>(m.task_count()), 0.0);
  for (const auto& e : c.executed) {
    if (!m.can_do(e.task, e.worker)) return "task on a worker that cannot do it";
    if (!e.failed)
      ++ok[static_cast<std::size_t>(e.task)], end[static_cast<std::size_t>(e.task)] = e.end;
  }
  for (int i = 0; i < m.task_count(); ++i)
    if (ok[static_cast<std::size_t>(i)] != 1)
      return "task " + m.tasks[static_cast<std::size_t>(i)].name + " not done exactly once";
  double last = 0.0;
  for (const auto& e : c.executed) {
    last = std::max(last, e.end);
    for (int p : m.tasks[static_cast<std::size_t>(e.task)].predecessors)
      if (e.start < end[static_cast<std::size_t>(p)] - 1e-9)
        return "precedence violated by " + m.tasks[static_cast<std::size_t>(e.task)].name;
    for (const auto& f : c.executed)
      if (&f != &e && f.worker == e.worker && f.start < e.end - 1e-9 && e.start < f.end - 1e-9)
        return "overlap on a worker";
  }
  if (std::abs(last - c.cycle_time) > 1e-9) return "cycle time is not the last end";
  return {};
}

TEST(LineSimulation, EveryMethodProducesValidReproducibleCycles) {
  const TaskModel m = counterweight();
  MilpParams mp;
  mp.max_nodes = 200;
  MilpPlannerService layer1(mp);
  LineSimParams p;
  p.robot_failure_probability = 0.3;  // make failures and re-plans happen in few cycles
  p.out_of_plan_probability = 0.5;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  int replans = 0, failures = 0, oop = 0;
  for (Method me : {Method::static_plan, Method::two_layer, Method::greedy})
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const CycleMetrics c = sim.run_cycle(me, seed);
      ASSERT_TRUE(c.completed);
      EXPECT_EQ(trace_violations(m, c), "") << to_string(me) << " seed " << seed;
      EXPECT_GE(c.robot_idle, -1e-9);
      EXPECT_GE(c.human_idle, -1e-9);
      const CycleMetrics again = sim.run_cycle(me, seed);
      EXPECT_EQ(again.cycle_time, c.cycle_time);
      EXPECT_EQ(again.replans, c.replans);
      if (me == Method::two_layer) replans += c.replans;
      failures += c.robot_failures;
      oop += c.out_of_plan;
    }
  EXPECT_GT(replans, 0);  // the scenario exercises layer 1 re-planning
  EXPECT_GT(failures, 0);
  EXPECT_GT(oop, 0);
  EXPECT_EQ(layer1.calls(), replans * 2);  // each two_layer cycle ran twice
}

TEST(LineSimulation, WithoutVariabilityTheStaticPlanIsReplayed) {
  const TaskModel m = counterweight();
  MilpPlannerService layer1;
  LineSimParams p;
  p.human_sigma = p.human_pace_sigma = p.pause_probability = 0.0;
  p.robot_failure_probability = p.out_of_plan_probability = 0.0;
  const Schedule plan = solve_schedule(m);
  LineSimulation sim(m, plan, layer1, p);
  for (Method me : {Method::static_plan, Method::two_layer}) {
    const CycleMetrics c = sim.run_cycle(me, 3);
    EXPECT_NEAR(c.cycle_time, plan.makespan, 1e-9) << to_string(me);
    EXPECT_EQ(c.replans, 0);
  }
}

TEST(LineSimulation, OeDtwPredictsHumanFinishBetterThanTheNominalDuration) {
  const TaskModel m = counterweight();
  MilpPlannerService layer1;
  LineSimParams p;
  p.human_pace_sigma = 0.3;  // operators clearly slower or faster than nominal
  p.robot_failure_probability = p.out_of_plan_probability = 0.0;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  double dtw = 0.0, nominal = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CycleMetrics c = sim.run_cycle(Method::static_plan, seed);
    dtw += c.prediction_abs_error_sum;
    nominal += c.nominal_abs_error_sum;
  }
  EXPECT_LT(dtw, 0.4 * nominal);  // measured 0.29 (3913 s against 13 331 s over the 10 seeds)
}

// The end estimates a live view shows (CycleMetrics::end_estimates): each belongs to a person's
// task while it runs, and OE-DTW's last estimate before a task ends is nearer its true end than
// the model's nominal duration (pace sigma 0.3; the first estimates are the nominal ones).
TEST(LineSimulation, EndEstimatesFollowTheRunningHumanTaskTowardsItsEnd) {
  const TaskModel m = counterweight();
  MilpPlannerService layer1;
  LineSimParams p;
  p.human_pace_sigma = 0.3;
  p.robot_failure_probability = p.out_of_plan_probability = 0.0;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  double last_error = 0.0, nominal_error = 0.0;
  int tasks = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CycleMetrics c = sim.run_cycle(Method::two_layer, seed);
    ASSERT_FALSE(c.end_estimates.empty());
    for (std::size_t k = 1; k < c.end_estimates.size(); ++k) ASSERT_GE(c.end_estimates[k].t, c.end_estimates[k - 1].t);
    for (const ExecutedTask& e : c.executed) {
      const EndEstimate* last = nullptr;
      for (const EndEstimate& x : c.end_estimates) {
        if (x.task != e.task || x.worker != e.worker || x.start != e.start) continue;
        ASSERT_GE(x.t, e.start);
        ASSERT_LE(x.t, e.end);
        ASSERT_TRUE(std::isfinite(x.predicted_end));
        ASSERT_NEAR(x.nominal_end, e.start + m.duration(e.task, e.worker), 1e-12);
        last = &x;
      }
      if (last == nullptr) continue;  // a robot's task, or a person's without a hand path
      last_error += std::abs(last->predicted_end - e.end);
      nominal_error += std::abs(last->nominal_end - e.end);
      ++tasks;
    }
  }
  ASSERT_GT(tasks, 20);
  std::printf("last OE-DTW estimate before the end: mean error %.2f s, nominal %.2f s (%d tasks)\n",
              last_error / tasks, nominal_error / tasks, tasks);
  // Measured 0.048 s against 4.16 s (30 tasks, seeds 1-10): the last tick is less than one tracker
  // period before the end, and the pace so far is the task's (uniform time-scaling here).
  EXPECT_LT(last_error / tasks, p.sample_period);
  EXPECT_LT(last_error, 0.02 * nominal_error);
}

// Layer 2 on people whose pace varies within a task (pauses and speed changes along the hand
// path), not only a uniform time-scaling of the reference, for which OE-DTW's rate estimate is
// right by construction. Same seeds, same per-task durations in both settings (the within-task
// pace comes from its own stream); no robot failures or out-of-plan tasks, so the dispatches of
// layer 2 are the only difference between the methods.
struct PaceFigures {
  double dtw_error = 0.0, nominal_error = 0.0;  // s, mean |predicted - true end| at 20-80 %
  double idle_static = 0.0, idle_two_layer = 0.0;  // s, robot idle per cycle
};
PaceFigures pace_figures(const TaskModel& m, const LineSimParams& p, int cycles) {
  MilpPlannerService layer1;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  PaceFigures f;
  long samples = 0;
  for (int c = 1; c <= cycles; ++c) {
    const auto seed = static_cast<std::uint64_t>(c);
    const CycleMetrics two = sim.run_cycle(Method::two_layer, seed);
    const CycleMetrics stat = sim.run_cycle(Method::static_plan, seed);
    f.dtw_error += two.prediction_abs_error_sum;
    f.nominal_error += two.nominal_abs_error_sum;
    samples += two.prediction_samples;
    f.idle_two_layer += two.robot_idle / cycles;
    f.idle_static += stat.robot_idle / cycles;
  }
  f.dtw_error /= static_cast<double>(samples);
  f.nominal_error /= static_cast<double>(samples);
  return f;
}

TEST(LineSimulation, OeDtwUnderUniformAndVaryingPaceWithinATask) {
  const TaskModel m = counterweight();
  LineSimParams uniform;
  uniform.human_pace_sigma = 0.3;  // operators clearly slower or faster than nominal
  uniform.pause_probability = 0.0;
  uniform.robot_failure_probability = uniform.out_of_plan_probability = 0.0;
  constexpr int kCycles = 20;  // seeds 1..20
  PaceFigures f[2][2];         // [within-task speed changes][pauses]
  for (int ws = 0; ws < 2; ++ws)
    for (int pp = 0; pp < 2; ++pp) {
      LineSimParams q = uniform;
      q.within_task_sigma = ws ? 0.5 : 0.0;  // five stretches at 0.6x-1.6x the task's pace (1 sigma)
      q.pause_probability = pp ? 0.3 : 0.0;  // a 5-20 s pause at 20-80 % of 30 % of the tasks
      f[ws][pp] = pace_figures(m, q, kCycles);
      std::printf("within-task sigma %.1f, pauses %.1f: predicted end OE-DTW %.2f s, nominal %.2f s; "
                  "robot idle static %.1f s, two-layer %.1f s\n",
                  q.within_task_sigma, q.pause_probability, f[ws][pp].dtw_error,
                  f[ws][pp].nominal_error, f[ws][pp].idle_static, f[ws][pp].idle_two_layer);
    }
  const PaceFigures& u = f[0][0];
  const PaceFigures& v = f[1][1];
  // Uniform time-scaling: the rate estimate is exact but for the match's quantisation (0.1 s
  // samples, scaled by the pace) and the 5 mm tracker noise: measured 0.176 s (nominal 3.24 s,
  // seeds 1-20); 0.25 s is 2.5 tracker periods.
  EXPECT_LT(u.dtw_error, 0.25);
  EXPECT_LT(u.dtw_error, 0.1 * u.nominal_error);
  // Pace varying within the task: the remaining time is scaled by the pace so far, which the
  // rest of the task does not keep (oe_dtw_test's KnownAnswerForAPauseAtTheStart): measured
  // 4.8 s, 27x the uniform case; still about half the nominal-duration error (10.3 s).
  EXPECT_GT(v.dtw_error, 5.0 * u.dtw_error);
  EXPECT_LT(v.dtw_error, 0.7 * v.nominal_error);
  // Each source alone hurts too (measured 1.9 s for speed changes, 4.1 s for pauses).
  EXPECT_GT(f[1][0].dtw_error, 3.0 * u.dtw_error);
  EXPECT_GT(f[0][1].dtw_error, 3.0 * u.dtw_error);
  RecordProperty("uniform_oe_dtw_end_error_s", std::to_string(u.dtw_error));
  RecordProperty("varying_oe_dtw_end_error_s", std::to_string(v.dtw_error));
}

// Figures of cycles run by the code before layer 2 was extracted into Coordinator (commit
// 88adb3c), printed as hexadecimal floats: the extraction must give the same bits. Counterweight
// line with many failures and out-of-plan tasks, then with pace varying within tasks and
// pauses; elevator panel with the defaults; three methods, seeds 1-3. On a difference the test
// prints the rows to compare (or, after an intended change of the simulation, to paste here with
// the reason).
struct StoredCycle {
  int setting, method;
  std::uint64_t seed;
  double cycle_time, robot_idle, human_idle, prediction_error, nominal_error;
  int replans, dispatches, robot_failures, out_of_plan, prediction_samples, executed;
  std::uint64_t trace_fnv;  // FNV-1a over every executed task's fields (times' bits)
};
std::uint64_t trace_hash(const std::vector<ExecutedTask>& trace) {
  std::uint64_t h = 14695981039346656037ULL;
  auto mix = [&](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) h = (h ^ ((v >> (8 * b)) & 0xffU)) * 1099511628211ULL;
  };
  for (const auto& e : trace) {
    mix(static_cast<std::uint64_t>(e.task));
    mix(static_cast<std::uint64_t>(e.worker));
    mix(std::bit_cast<std::uint64_t>(e.start));
    mix(std::bit_cast<std::uint64_t>(e.end));
    mix((e.failed ? 1U : 0U) | (e.out_of_order ? 2U : 0U) | (e.out_of_plan ? 4U : 0U));
  }
  return h;
}
// clang-format off
const std::vector<StoredCycle> kStoredCycles = {
    {0, 0, 1, 0x1.47c6acf3e73d6p+6, 0x1.6f8d59e7ce7acp+5, 0x1.66483af490fc8p+4, 0x1.897bad3699b01p+10, 0x1.85ae12e8be8a4p+11, 0, 0, 0, 3, 357, 12, 0x20db43572a02d8ed},
    {0, 0, 2, 0x1.193502c392b14p+6, 0x1.d3502c392b138p+2, 0x1.12a97a4fa1313p+5, 0x1.a118422eb194cp+5, 0x1.246406ce919e2p+8, 0, 0, 3, 2, 216, 15, 0x954a9fc87dbe6c95},
    {0, 0, 3, 0x1.bd60bc23ab2c1p+5, 0x1.582f08eacb04p-1, 0x1.0bbe8fdb109cdp+5, 0x1.db11e00fcedfep+3, 0x1.03ff3d9dee237p+8, 0, 0, 2, 1, 134, 14, 0x8330743858ee1d01},
    {0, 1, 1, 0x1.47c6acf3e73d6p+6, 0x1.6f8d59e7ce7acp+5, 0x1.66483af490fc8p+4, 0x1.897bad3699b01p+10, 0x1.85ae12e8be8a4p+11, 3, 0, 0, 3, 357, 12, 0x20db43572a02d8ed},
    {0, 1, 2, 0x1.067cc694123e4p+6, 0x1.53e634a091f24p+3, 0x1.a552f49f42622p+4, 0x1.afd347b528f65p+5, 0x1.59fd33bc13dbfp+8, 3, 0, 3, 2, 236, 15, 0x8270e9901f5f7b34},
    {0, 1, 3, 0x1.bd60bc23ab2c1p+5, 0x1.582f08eacb04p-1, 0x1.0bbe8fdb109cdp+5, 0x1.db11e00fcedfep+3, 0x1.03ff3d9dee237p+8, 1, 0, 2, 1, 134, 14, 0x8330743858ee1d01},
    {0, 2, 1, 0x1.a8c0a40de9e89p+5, 0x1.83029037a7a24p+3, 0x1.46483af490fc6p+4, 0x1.e22632266e4bep+4, 0x1.2bc16a9fead33p+7, 0, 0, 1, 0, 194, 13, 0x5b21f2455363e706},
    {0, 2, 2, 0x1.cc12e161bb234p+5, 0x1.3825c2c376468p+4, 0x1.38282093029dap+4, 0x1.3c0dbd26fdad9p+5, 0x1.ac389e554b91p+8, 0, 0, 1, 0, 228, 13, 0x2d70765bbbc21453},
    {0, 2, 3, 0x1.b07ccd9ff76d6p+5, 0x1.e1f3367fddb58p+3, 0x1.7381ada2a3deap+4, 0x1.406e42b02af4p+4, 0x1.53e974bf52e38p+8, 0, 0, 2, 0, 186, 14, 0x128688536a0b3343},
    {1, 0, 1, 0x1.47c6acf3e73d6p+6, 0x1.6f8d59e7ce7acp+5, 0x1.66483af490fc8p+4, 0x1.c1fe97b9d8555p+10, 0x1.85ae12e8be8a4p+11, 0, 0, 0, 3, 357, 12, 0x20db43572a02d8ed},
    {1, 0, 2, 0x1.f26a058725627p+5, 0x1.e9a8161c9589cp+3, 0x1.a552f49f42624p+4, 0x1.e9728d03f97ap+7, 0x1.246406ce919e2p+8, 0, 0, 1, 2, 216, 13, 0xcabcae659e49e5d0},
    {1, 0, 3, 0x1.299ccbfc64ae4p+6, 0x1.36732ff192b92p+4, 0x1.0bbe8fdb109ccp+5, 0x1.5138cd8128eb5p+10, 0x1.8c60847b750d3p+11, 0, 0, 2, 1, 247, 14, 0xf43f376a150ae618},
    {1, 1, 1, 0x1.47c6acf3e73d6p+6, 0x1.6f8d59e7ce7acp+5, 0x1.66483af490fc8p+4, 0x1.c1fe97b9d8555p+10, 0x1.85ae12e8be8a4p+11, 3, 0, 0, 3, 357, 12, 0x20db43572a02d8ed},
    {1, 1, 2, 0x1.f26a058725627p+5, 0x1.e9a8161c9589cp+3, 0x1.a552f49f42624p+4, 0x1.e9728d03f97ap+7, 0x1.246406ce919e2p+8, 2, 0, 1, 2, 216, 13, 0xcabcae659e49e5d0},
    {1, 1, 3, 0x1.299ccbfc64ae4p+6, 0x1.36732ff192b92p+4, 0x1.0bbe8fdb109ccp+5, 0x1.5138cd8128eb5p+10, 0x1.8c60847b750d3p+11, 1, 0, 2, 1, 247, 14, 0xf43f376a150ae618},
    {1, 2, 1, 0x1.a8c0a40de9e89p+5, 0x1.83029037a7a24p+3, 0x1.46483af490fc6p+4, 0x1.d2bf10c9dc1e1p+7, 0x1.2bc16a9fead33p+7, 0, 0, 1, 0, 194, 13, 0x5b21f2455363e706},
    {1, 2, 2, 0x1.cc12e161bb234p+5, 0x1.3825c2c376468p+4, 0x1.38282093029dap+4, 0x1.6d6609a57f729p+7, 0x1.ac389e554b91p+8, 0, 0, 1, 0, 228, 13, 0x2d70765bbbc21453},
    {1, 2, 3, 0x1.654ad5c065b3fp+6, 0x1.9295ab80cb67ep+5, 0x1.7381ada2a3decp+4, 0x1.086f50826029ap+11, 0x1.46d8ab4f39bc5p+12, 0, 0, 2, 0, 396, 14, 0xeb35087eb5725dab},
    {2, 0, 1, 0x1.2ef0990cbce63p+8, 0x1.dfc26432f398cp+6, 0x1.222d2c1717a16p+6, 0x1.3598f3b901a62p+12, 0x1.e754110644497p+12, 0, 0, 1, 3, 1379, 29, 0x3de366e3688e8c2b},
    {2, 0, 2, 0x1.1905c42766d11p+8, 0x1.f017109d9b444p+6, 0x1.9c3cf6178b168p+5, 0x1.2fa2bb77f2713p+12, 0x1.0b4c658d611f8p+13, 0, 0, 0, 2, 1378, 28, 0xd7ac0ecf49645b35},
    {2, 0, 3, 0x1.068ffbe069792p+8, 0x1.5c7fdf034bc94p+5, 0x1.be417de650ab6p+6, 0x1.7392f8a3fd82ep+8, 0x1.29911dbbec6e6p+12, 0, 0, 3, 1, 907, 31, 0x401b29e797f8d4eb},
    {2, 1, 1, 0x1.2576a6a87bc1ap+8, 0x1.3dda9aa1ef066p+6, 0x1.4c84dd7101e32p+6, 0x1.3595caa92e02cp+12, 0x1.d6abfd338a929p+12, 3, 2, 2, 3, 1264, 30, 0x6d65f4a65245a6f9},
    {2, 1, 2, 0x1.16416cea768e8p+8, 0x1.6d05b3a9da3a2p+6, 0x1.18df1878d8a3ep+6, 0x1.23045ca3af879p+12, 0x1.291de5bb7aa13p+13, 2, 0, 0, 2, 1247, 28, 0xfe3a3c2a75dd921d},
    {2, 1, 3, 0x1.0b8ffbe069792p+8, 0x1.847fdf034bc94p+5, 0x1.d2417de650ab6p+6, 0x1.7054ccc2d8e72p+8, 0x1.29890cc4be108p+12, 1, 0, 3, 1, 906, 31, 0x8a70ee802f87f50b},
    {2, 2, 1, 0x1.204c894821bf2p+8, 0x1.bd32252086fc8p+6, 0x1.6c7db283bb72p+5, 0x1.383616dd87a57p+12, 0x1.b8961f903bdaap+12, 0, 0, 1, 0, 1458, 29, 0x3deca89adf659e3d},
    {2, 2, 2, 0x1.22bfa25db7b45p+8, 0x1.a6fe8976ded14p+6, 0x1.1e85239ef3bp+5, 0x1.30edc940296bbp+12, 0x1.4708b85f140a7p+13, 0, 0, 1, 0, 1532, 29, 0x6b6acdbd747c3a9d},
    {2, 2, 3, 0x1.f39f703cd622ap+7, 0x1.767dc0f3588a8p+5, 0x1.f9d7ac264a964p+5, 0x1.b818589f297c6p+8, 0x1.07999873aca3fp+12, 0, 0, 2, 0, 1118, 30, 0xcf66539c5abce24d},
};
// clang-format on

TEST(LineSimulation, SameCyclesAsBeforeTheCoordinatorExtraction) {
  const TaskModel cw = counterweight();
  // The elevator panel: layer 2 dispatches there (none in the counterweight settings).
  const TaskModel ep =
      load_task_model(std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/elevator-panel.yaml");
  MilpParams mp;
  mp.max_nodes = 200;  // as the scheduling runner's re-plans
  MilpPlannerService layer1(mp);
  const Schedule cw_plan = solve_schedule(cw), ep_plan = solve_schedule(ep);
  LineSimParams settings[3];
  settings[0].robot_failure_probability = 0.3;
  settings[0].out_of_plan_probability = 0.5;
  settings[1].within_task_sigma = 0.5;
  settings[1].pause_probability = 0.3;
  std::string rows;
  int k = 0, differ = 0;
  for (int st = 0; st < 3; ++st) {
    LineSimulation sim(st < 2 ? cw : ep, st < 2 ? cw_plan : ep_plan, layer1, settings[st]);
    for (int me = 0; me < 3; ++me)
      for (std::uint64_t seed = 1; seed <= 3; ++seed, ++k) {
        const CycleMetrics c = sim.run_cycle(static_cast<Method>(me), seed);
        const StoredCycle now{st,
                              me,
                              seed,
                              c.cycle_time,
                              c.robot_idle,
                              c.human_idle,
                              c.prediction_abs_error_sum,
                              c.nominal_abs_error_sum,
                              c.replans,
                              c.dispatches,
                              c.robot_failures,
                              c.out_of_plan,
                              c.prediction_samples,
                              static_cast<int>(c.executed.size()),
                              trace_hash(c.executed)};
        rows += fmt::format(
            "    {{{}, {}, {}, {:a}, {:a}, {:a}, {:a}, {:a}, {}, {}, {}, {}, {}, {}, {:#x}}},\n",
            st, me, seed, now.cycle_time, now.robot_idle, now.human_idle, now.prediction_error,
            now.nominal_error, now.replans, now.dispatches, now.robot_failures, now.out_of_plan,
            now.prediction_samples, now.executed, now.trace_fnv);
        if (static_cast<std::size_t>(k) >= kStoredCycles.size()) {
          ++differ;
          continue;
        }
        const StoredCycle& s = kStoredCycles[static_cast<std::size_t>(k)];
        auto tie = [](const StoredCycle& x) {
          return std::tie(x.setting, x.method, x.seed, x.cycle_time, x.robot_idle, x.human_idle,
                          x.prediction_error, x.nominal_error, x.replans, x.dispatches,
                          x.robot_failures, x.out_of_plan, x.prediction_samples, x.executed,
                          x.trace_fnv);
        };
        differ += tie(s) != tie(now);
      }
  }
  EXPECT_EQ(differ, 0) << "rows now:\n" << rows;
  EXPECT_EQ(kStoredCycles.size(), static_cast<std::size_t>(k));
}

}  // namespace
}  // namespace tandem::scheduling
