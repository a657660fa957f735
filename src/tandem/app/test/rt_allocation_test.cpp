// Ported runners on the runtime: their real-time stages allocate nothing, period after period,
// over a whole run (a malloc guard opened before and closed after the runner's stages).
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "tandem/app/coaching_runner.hpp"
#include "tandem/app/excitation_runner.hpp"
#include "tandem/app/guiding_runner.hpp"
#include "tandem/app/safety_runner.hpp"
#include "tandem/app/scenario_runner.hpp"
#include "tandem/app/walkthrough_runner.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::app {
namespace {

/// Counts the allocations made between its open and close stages in each period.
struct AllocationCount {
  std::optional<MallocGuard> guard;
  long allocations = 0, periods = 0, periods_allocating = 0;
  double first_time = -1;  // s, first period that allocated
  double last_time = 0;    // s, last period seen
};

class OpenGuard : public runtime::Stage {
 public:
  explicit OpenGuard(AllocationCount& a) : a_(a) {}
  const char* name() const noexcept override { return "open_malloc_guard"; }
  void update(runtime::Cycle&) noexcept override { a_.guard.emplace(); }
  AllocationCount& a_;
};

class CloseGuard : public runtime::Stage {
 public:
  explicit CloseGuard(AllocationCount& a) : a_(a) {}
  const char* name() const noexcept override { return "close_malloc_guard"; }
  void update(runtime::Cycle& c) noexcept override {
    const long n = a_.guard->count();
    a_.guard.reset();
    a_.allocations += n;
    if (n > 0 && a_.periods_allocating++ == 0) a_.first_time = c.time;
    ++a_.periods;
    a_.last_time = c.time;
  }
  AllocationCount& a_;
};

RunOptions guarded(OpenGuard& open, CloseGuard& close, const char* folder) {
  RunOptions o;
  o.runs_root = std::filesystem::temp_directory_path() / folder;
  o.progress = false;
  o.stages_before = {&open};
  o.stages_after = {&close};
  return o;
}

// The walk-through's stage over the whole run (teaching, pause, the playback start that the
// worker lane builds, approach, re-zeroing, playback): > 10 s simulated, no allocation.
TEST(RealTimeStages, WalkthroughAllocatesNothingOverTheRunIncludingThePlaybackStart) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  const Scenario s = load_scenario(model::data_dir() / "scenarios/walkthrough-painting.yaml");
  const RunResult r = run_walkthrough(s, guarded(open, close, "tandem_rt_allocation_walkthrough"));
  EXPECT_GT(a.last_time, 10.0);
  EXPECT_GT(r.metric("playback_duration_s"), 0.0) << "the playback started";
  EXPECT_GT(r.metric("playback_peak_speed"), 1.0) << "and ran";
  EXPECT_EQ(a.allocations, 0) << a.periods_allocating << " of " << a.periods
                              << " periods allocated, the first at t = " << a.first_time << " s";
}

// The demo's stages (IK tracking, the operator's intent, the recorder tap) over 10 s.
TEST(RealTimeStages, DemoTrackingAllocatesNothingOverTenSeconds) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  RunOptions o = guarded(open, close, "tandem_rt_allocation_demo");
  o.duration = 10.0;
  const Scenario s = with_options(load_scenario(model::data_dir() / "scenarios/demo.yaml"), o);
  run_scenario(s, o);
  EXPECT_GT(a.periods, 9999);
  EXPECT_EQ(a.allocations, 0) << a.periods_allocating << " of " << a.periods
                              << " periods allocated, the first at t = " << a.first_time << " s";
}

// The guiding stage (admittance, stability adaptation, the person's pacing and the 1 kHz
// traces into reserved buffers) over the 12 s push task.
TEST(RealTimeStages, GuidingAllocatesNothingOverThePushTask) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  const Scenario s = load_scenario(model::data_dir() / "scenarios/oscillation-push.yaml");
  const GuidingRun run = simulate_guiding(s, false, {&open}, {&close});
  EXPECT_GT(a.last_time, 10.0);
  EXPECT_GT(run.metrics.adaptations, 0) << "the adaptation ran";
  EXPECT_EQ(a.allocations, 0) << a.periods_allocating << " of " << a.periods
                              << " periods allocated, the first at t = " << a.first_time << " s";
}

// The coaching stages (the operator, the coaching cycle with its state machine and trajectory
// record, the ground-truth bookkeeping and both recorders) over the whole of coaching-single
// (8.3 s simulated: tracking, a grasp, the correction, the release whose joined path the worker
// lane builds, the rejoin while the tank restores the stiffness, tracking to the end).
TEST(RealTimeStages, CoachingAllocatesNothingOverTheRunIncludingAReleaseAndItsJoin) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  const Scenario s = load_scenario(model::data_dir() / "scenarios/coaching-single.yaml");
  const CoachingRun run = simulate_coaching(s, false, {&open}, {&close});
  EXPECT_GT(a.last_time, s.duration - 0.01) << "the whole scenario";
  EXPECT_GE(run.metric("releases_detected"), 1) << "a release";
  EXPECT_GT(run.metric("join_reach_time_max_s"), 0.0) << "its joined path was built and reached the old path";
  EXPECT_GE(run.metric("rejoins"), 1) << "and the robot rejoined";
  EXPECT_EQ(a.allocations, 0) << a.periods_allocating << " of " << a.periods
                              << " periods allocated, the first at t = " << a.first_time << " s";
}

// The tool-excitation stage (multi-sine set-points, contact sensing, the identification samples
// into their reserved buffer) over the whole excitation.
TEST(RealTimeStages, ToolExcitationAllocatesNothingOverTheRun) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  const Scenario s = load_scenario(model::data_dir() / "scenarios/tool-excitation.yaml");
  const RunResult r = run_excitation(s, guarded(open, close, "tandem_rt_allocation_excitation"));
  EXPECT_GT(a.last_time, s.excitation.duration - 0.01) << "the whole excitation";
  EXPECT_GT(r.metric("samples"), 0.9 * s.excitation.duration * s.controller_rate) << "samples were kept";
  EXPECT_EQ(a.allocations, 0) << a.periods_allocating << " of " << a.periods
                              << " periods allocated, the first at t = " << a.first_time << " s";
}

// The safety run's stages (the simulated person, cameras and fusion, the lost-part guard, the
// pick-and-place reference, the CBF filter, the ground truth and its 50 Hz trace) over 10 s of
// safety-lost-hand, one person: the reaching hand is hidden from both cameras from 9.6 s, so
// the guard grows its capsules in the last 0.4 s.
TEST(RealTimeStages, SafetyAllocatesNothingOverTenSecondsOfTheLostHand) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  RunOptions o = guarded(open, close, "tandem_rt_allocation_safety");
  o.duration = 10.0;
  Scenario s = with_options(load_scenario(model::data_dir() / "scenarios/safety-lost-hand.yaml"), o);
  s.safety.people = 1;
  const RunResult r = run_safety(s, o);
  EXPECT_GT(a.periods, 9999);
  EXPECT_GT(r.metric("cbf_guarded_cycles"), 0.0) << "the lost hand was guarded";
  EXPECT_EQ(a.allocations, 0) << a.periods_allocating << " of " << a.periods
                              << " periods allocated, the first at t = " << a.first_time << " s";
}

/// Allocates in one period: the harness itself must see it.
class AllocatingStage : public runtime::Stage {
 public:
  const char* name() const noexcept override { return "allocating"; }
  void update(runtime::Cycle& c) noexcept override {
    if (c.index == 100) kept_ = std::make_unique<double>(c.time);
  }
  std::unique_ptr<double> kept_;
};

TEST(RealTimeStages, TheCountSeesAStageThatAllocates) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  AllocationCount a;
  OpenGuard open(a);
  CloseGuard close(a);
  AllocatingStage allocating;
  RunOptions o = guarded(open, close, "tandem_rt_allocation_check");
  o.stages_before.push_back(&allocating);
  o.duration = 4.0;  // the shortest the demo takes (twice its ramp)
  const Scenario s = with_options(load_scenario(model::data_dir() / "scenarios/demo.yaml"), o);
  run_scenario(s, o);
  EXPECT_EQ(a.allocations, 1);
  EXPECT_EQ(a.periods_allocating, 1);
  EXPECT_NEAR(a.first_time, 0.1, 1e-9);
}

}  // namespace
}  // namespace tandem::app
