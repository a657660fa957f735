#include "tandem/runtime/supervisor.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/realtime_executor.hpp"

namespace tandem::runtime {
namespace supervisor_test {

constexpr int kDof = 3;
constexpr double kPeriod = 0.001;
constexpr double kVelocityLimit = 1.0;  // rad/s, every joint

// A later stage of the cell: commands a sine on every joint (peak 0.8 rad/s, under the limit)
// whenever the supervisor says ok; otherwise leaves the command alone, as a guiding stage would.
class SineStage final : public Stage {
 public:
  explicit SineStage(const Supervisor& s) : s_(s) {}
  const char* name() const noexcept override { return "sine"; }
  void update(Cycle& c) noexcept override {
    if (s_.mode() != SupervisorMode::ok) return;
    c.command->q_set = JointVec::Constant(kDof, 0.4 * std::sin(2.0 * c.time));
  }

 private:
  const Supervisor& s_;
};

std::size_t count_events(const EventLog& log, const char* kind, const char* detail) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < log.size(); ++i)
    n += std::strcmp(log[i].kind, kind) == 0 && std::strcmp(log[i].detail, detail) == 0;
  return n;
}

struct CellRun {
  std::vector<SupervisorMode> mode;  // per period
  std::vector<JointVec> q_set;       // what the driver received, per period
  std::vector<bool> stop;            // the stop output, per period
  EventLog events{64};
  double max_step = 0.0;  // rad, largest per-period change of q_set
};

// The real executor, stepped by hand (no thread, no sleep): FakeDriver -> supervisor, sine,
// supervisor output -> FakeDriver.
// autonomous_from >= 0: require_enabling(false) from that period on (a playback's start).
CellRun run_cell(std::vector<FakeFaultWindow> script, int periods, int autonomous_from = -1) {
  FakeDriverParams dp;
  dp.dof = kDof;
  dp.period = kPeriod;
  dp.frozen_limit = 10;
  dp.q_start = JointVec::Zero(kDof);
  dp.script = std::move(script);
  FakeDriver driver(dp);
  Supervisor supervisor({JointVec::Constant(kDof, kVelocityLimit)});
  SineStage sine(supervisor);
  Pipeline pipeline;
  pipeline.add(supervisor);
  pipeline.add(sine);
  pipeline.add(supervisor.output_stage());
  RealtimeExecutorParams ep;
  ep.event_capacity = 64;
  RealtimeExecutor exec(driver, pipeline, ep);
  exec.reset(JointVec::Zero(kDof));
  CellRun r;
  for (int k = 0; k < periods; ++k) {
    supervisor.require_enabling(autonomous_from < 0 || k < autonomous_from);
    exec.run_one_period();
    r.mode.push_back(supervisor.mode());
    r.q_set.push_back(driver.last_command().q_set);
    r.stop.push_back(driver.last_command().stop);
    if (k > 0)
      r.max_step = std::max(r.max_step, (r.q_set[k] - r.q_set[k - 1]).cwiseAbs().maxCoeff());
  }
  for (std::size_t i = 0; i < exec.events().size(); ++i) {
    const Event& e = exec.events()[i];
    r.events.add(e.time, e.kind, e.detail, e.value);
  }
  return r;
}

struct FaultCase {
  FakeFault injected;
  DriverFault logged;
  SupervisorMode mode;  // during the fault
  int detect_delay;     // periods from the window's start to the driver reporting it
};

class SupervisorFault : public ::testing::TestWithParam<FaultCase> {};

// Fault in periods [300, 400); the operator lets go of the switch in [500, 520) and presses it
// again at 520. Nothing may move from the fault's start until 520.
TEST_P(SupervisorFault, LoggedOnceCommandHeldResumesOnlyAfterClearAndReEnable) {
  const FaultCase fc = GetParam();
  constexpr int kStart = 300, kEnd = 400, kRelease = 500, kPress = 520, kPeriods = 900;
  std::vector<FakeFaultWindow> script{{fc.injected, kStart, kEnd}};
  const bool is_enabling = fc.injected == FakeFault::enabling_released;
  if (!is_enabling) script.push_back({FakeFault::enabling_released, kRelease, kPress});
  const CellRun r = run_cell(script, kPeriods);
  const int seen = kStart + fc.detect_delay;  // the first period the fault is visible
  const int resume = is_enabling ? kEnd : kPress;

  // Logged once when it starts, once when it clears.
  EXPECT_EQ(count_events(r.events, "fault_start", to_string(fc.logged)), 1u);
  EXPECT_EQ(count_events(r.events, "fault_clear", to_string(fc.logged)), 1u);
  EXPECT_EQ(r.events.count("supervisor_resume"), 1u);
  EXPECT_LE(r.events.size(), 5u);  // never an event per period

  // Moving before, held from the period it was seen until the re-enable, moving after.
  for (int k = 10; k < seen; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::ok) << k;
  for (int k = seen; k < kEnd; ++k) ASSERT_EQ(r.mode[k], fc.mode) << k;
  for (int k = kEnd; k < resume; ++k) ASSERT_NE(r.mode[k], SupervisorMode::ok) << k;
  for (int k = resume; k < kPeriods; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::ok) << k;
  for (int k = seen; k < resume; ++k) {
    ASSERT_EQ(r.q_set[k], r.q_set[seen - 1]) << "q_set moved while held, period " << k;
    ASSERT_EQ(r.stop[k], r.mode[k] == SupervisorMode::stopped) << k;
  }
  // The sine went on meanwhile (tens of mrad away): unlimited, the resume would jump there.
  // Instead q_set walks back onto it at exactly the limit, one period at a time.
  const double gap = std::abs(0.4 * std::sin(2.0 * resume * kPeriod) - r.q_set[resume - 1][0]);
  ASSERT_GT(gap, 0.02);
  for (int n = 0; n < 10; ++n)
    EXPECT_NEAR(std::abs(r.q_set[resume + n][0] - r.q_set[resume - 1][0]),
                (n + 1) * kVelocityLimit * kPeriod, 1e-12)
        << n;
  EXPECT_LE(r.max_step, kVelocityLimit * kPeriod * (1 + 1e-12));
}

INSTANTIATE_TEST_SUITE_P(
    EachFault, SupervisorFault,
    ::testing::Values(
        FaultCase{FakeFault::lost_packet, DriverFault::lost_packet, SupervisorMode::holding, 0},
        FaultCase{FakeFault::late_packet, DriverFault::late_packet, SupervisorMode::holding, 0},
        FaultCase{FakeFault::stale_stamp, DriverFault::stale_stamp, SupervisorMode::holding, 0},
        FaultCase{FakeFault::nan_q, DriverFault::invalid_value, SupervisorMode::holding, 0},
        FaultCase{FakeFault::frozen_joints, DriverFault::frozen_joints, SupervisorMode::holding,
                  10},
        FaultCase{FakeFault::enabling_released, DriverFault::enabling_released,
                  SupervisorMode::holding, 0},
        FaultCase{FakeFault::timeout, DriverFault::timeout, SupervisorMode::stopped, 0},
        FaultCase{FakeFault::estop, DriverFault::estop, SupervisorMode::stopped, 0}),
    [](const ::testing::TestParamInfo<FaultCase>& i) {
      return std::string(to_string(i.param.injected));
    });

// Teaching ends, the operator lets go (a fault while guiding), the program starts its
// playback: the start resumes the robot, with the switch still released.
TEST(Supervisor, AutonomousStartResumesWithoutTheSwitch) {
  const CellRun r = run_cell({{FakeFault::enabling_released, 300, 900}}, 900, 400);
  for (int k = 300; k < 400; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::holding) << k;
  for (int k = 400; k < 900; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::ok) << k;
  EXPECT_EQ(count_events(r.events, "supervisor_resume", "autonomous_start"), 1u);
  EXPECT_EQ(count_events(r.events, "fault_clear", "enabling_released"), 1u);
  EXPECT_LE(r.max_step, kVelocityLimit * kPeriod * (1 + 1e-12));  // walks back, no jump
}

// A fault during autonomous motion holds it; the fault's end alone does not resume, a press
// of the switch (released -> pressed) with no fault does.
TEST(Supervisor, AFaultDuringAutonomousMotionNeedsAPress) {
  const CellRun r = run_cell({{FakeFault::nan_q, 500, 550},
                              {FakeFault::enabling_released, 600, 620}},
                             900, 400);
  for (int k = 400; k < 500; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::ok) << k;
  for (int k = 500; k < 620; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::holding) << k;
  for (int k = 620; k < 900; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::ok) << k;
  EXPECT_EQ(count_events(r.events, "supervisor_resume", "re-enabled"), 1u);
  EXPECT_EQ(r.q_set[619], r.q_set[499]);
}

// The start command is refused while a fault is active: the robot stays held after the fault
// clears, until a press.
TEST(Supervisor, AnAutonomousStartDuringAFaultIsRefused) {
  const CellRun r = run_cell({{FakeFault::nan_q, 380, 450}}, 900, 400);
  for (int k = 380; k < 900; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::holding) << k;
  EXPECT_EQ(r.events.count("supervisor_resume"), 0u);
}

TEST(Supervisor, DoesNotResumeWithoutAReEnable) {
  const CellRun r = run_cell({{FakeFault::nan_q, 100, 150}}, 400);
  EXPECT_EQ(r.mode[99], SupervisorMode::ok);
  for (int k = 100; k < 400; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::holding) << k;
  EXPECT_EQ(r.q_set[399], r.q_set[99]);
  EXPECT_EQ(r.events.count("supervisor_resume"), 0u);
}

TEST(Supervisor, APressDuringTheFaultDoesNotCount) {
  // Released and pressed again while q is still NaN: the press came before the clear.
  const CellRun r =
      run_cell({{FakeFault::nan_q, 100, 200}, {FakeFault::enabling_released, 120, 150}}, 400);
  for (int k = 100; k < 400; ++k) ASSERT_EQ(r.mode[k], SupervisorMode::holding) << k;
  EXPECT_EQ(count_events(r.events, "fault_start", "enabling_released"), 1u);
  EXPECT_EQ(count_events(r.events, "fault_start", "invalid_value"), 1u);
}

TEST(Supervisor, OverlappingFaultsAreEachLoggedOnce) {
  const CellRun r = run_cell({{FakeFault::estop, 100, 200},
                              {FakeFault::lost_packet, 150, 250},
                              {FakeFault::enabling_released, 300, 310}},
                             400);
  EXPECT_EQ(count_events(r.events, "fault_start", "estop"), 1u);
  EXPECT_EQ(count_events(r.events, "fault_clear", "estop"), 1u);
  EXPECT_EQ(count_events(r.events, "fault_start", "lost_packet"), 1u);
  EXPECT_EQ(count_events(r.events, "fault_clear", "lost_packet"), 1u);
  EXPECT_EQ(r.mode[120], SupervisorMode::stopped);
  // While packets are lost the e-stop chain is not known to be closed again: still stopped.
  EXPECT_EQ(r.mode[220], SupervisorMode::stopped);
  EXPECT_EQ(r.mode[260], SupervisorMode::holding);
  EXPECT_EQ(r.mode[310], SupervisorMode::ok);
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    if (std::strcmp(r.events[i].kind, "fault_clear") == 0 &&
        std::strcmp(r.events[i].detail, "estop") == 0) {
      EXPECT_NEAR(r.events[i].time, 0.250, 1e-9);
    }
  }
}

TEST(Supervisor, AStageJumpIsLimitedAndNaNFromAStageIsHeld) {
  struct Jumper final : Stage {
    const char* name() const noexcept override { return "jumper"; }
    void update(Cycle& c) noexcept override {
      c.command->q_set = JointVec::Constant(kDof, c.index < 50 ? 1.0 : std::nan(""));
    }
  } jumper;
  FakeDriverParams dp;
  dp.dof = kDof;
  FakeDriver driver(dp);
  Supervisor supervisor({JointVec::Constant(kDof, kVelocityLimit)});
  Pipeline pipeline;
  pipeline.add(supervisor);
  pipeline.add(jumper);
  pipeline.add(supervisor.output_stage());
  RealtimeExecutor exec(driver, pipeline);
  exec.reset(JointVec::Zero(kDof));
  for (int k = 0; k < 50; ++k) exec.run_one_period();
  // 50 periods toward 1 rad at 1 rad/s: 50 steps of 1 mrad.
  EXPECT_NEAR(driver.last_command().q_set[0], 0.050, 1e-12);
  const JointVec before_nan = driver.last_command().q_set;
  MallocGuard guard;
  for (int k = 0; k < 20; ++k) exec.run_one_period();
  EXPECT_EQ(guard.count(), 0);
  EXPECT_EQ(driver.last_command().q_set, before_nan);
}

TEST(Supervisor, BadLimitsAreConfigErrors) {
  EXPECT_THROW(Supervisor({JointVec()}), ConfigError);
  EXPECT_THROW(Supervisor({JointVec::Constant(2, -1.0)}), ConfigError);
  EXPECT_THROW(Supervisor({JointVec::Constant(2, 1.0), 0}), ConfigError);
}

// Reads that fail from the very first period: a stage's command must not reach the driver;
// the executor's start command (q_expected) is held instead.
TEST(Supervisor, ReadsFailingFromTheStartHoldTheExpectedPose) {
  struct Pusher final : Stage {
    const char* name() const noexcept override { return "pusher"; }
    void update(Cycle& c) noexcept override { c.command->q_set = JointVec::Constant(kDof, 1.0); }
  } pusher;
  const JointVec q0 = JointVec::Constant(kDof, 0.2);
  FakeDriverParams dp;
  dp.dof = kDof;
  dp.q_start = q0;
  dp.script = {{FakeFault::lost_packet, 0, 30}};
  FakeDriver driver(dp);
  Supervisor supervisor({JointVec::Constant(kDof, kVelocityLimit)});
  Pipeline pipeline;
  pipeline.add(supervisor);
  pipeline.add(pusher);
  pipeline.add(supervisor.output_stage());
  RealtimeExecutor exec(driver, pipeline);
  exec.reset(q0);
  for (int k = 0; k < 40; ++k) {
    exec.run_one_period();
    ASSERT_EQ(driver.last_command().q_set, q0) << "period " << k;
    ASSERT_NE(supervisor.mode(), SupervisorMode::ok) << k;  // the fault demands a re-enable
  }
}

// The Supervisor alone, fed the reads a driver-paced driver such as RsiDriver gives.
class SupervisorReads : public ::testing::Test {
 protected:
  SupervisorReads() {
    m_.q = m_.qd = JointVec::Zero(kDof);
    m_.enabling = true;
    command_.q_set = JointVec::Zero(kDof);
  }
  SupervisorMode step(Status s, DriverFault f = DriverFault::none, bool advance = true) {
    Cycle c;
    c.index = k_;
    c.time = static_cast<double>(k_) * kPeriod;
    c.period = kPeriod;
    c.read_status = s;
    c.fault = f;
    c.measurement = &m_;
    c.command = &command_;
    c.events = &log_;
    if (advance) m_.stamp_ns += 1'000'000;
    sup_.update(c);
    sup_.output_stage().update(c);
    ++k_;
    return sup_.mode();
  }
  Supervisor sup_{{JointVec::Constant(kDof, kVelocityLimit), 3}};
  DriverMeasurement m_;
  DriverCommand command_;
  EventLog log_{32};
  std::int64_t k_ = 0;
};

// One late or lost packet that still brings fresh data must not stop the cell; a run of more
// than late_reads_to_fault does, as a fault of its own.
TEST_F(SupervisorReads, LateReadsWithFreshDataAreToleratedUpToTheLimit) {
  for (int i = 0; i < 10; ++i) ASSERT_EQ(step(Status::ok), SupervisorMode::ok);
  EXPECT_EQ(step(Status::invalid_input, DriverFault::late_packet), SupervisorMode::ok);
  EXPECT_EQ(step(Status::invalid_input, DriverFault::late_packet), SupervisorMode::ok);
  EXPECT_EQ(step(Status::ok), SupervisorMode::ok);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(step(Status::invalid_input, DriverFault::lost_packet), SupervisorMode::ok) << i;
  EXPECT_EQ(log_.count("fault_start"), 0u);
  EXPECT_EQ(step(Status::invalid_input, DriverFault::lost_packet), SupervisorMode::holding);
  EXPECT_EQ(count_events(log_, "fault_start", "lost_packet"), 1u);
  EXPECT_EQ(step(Status::ok), SupervisorMode::holding);  // cleared, but a re-enable is due
  EXPECT_EQ(count_events(log_, "fault_clear", "lost_packet"), 1u);
  EXPECT_EQ(sup_.late_or_lost_reads(), 6);
  EXPECT_EQ(log_.count("packet_late_start"), 2u);  // once per episode, not per packet
}

// The controller restarted its clock (RsiDriver: IPOC far back): one stale_stamp episode, and
// the new stamps count from there; without the re-baseline every later read would be stale.
TEST_F(SupervisorReads, AStampRestartIsOneEpisodeThenTheNewStampsCount) {
  m_.stamp_ns = 5'000'000'000;
  for (int i = 0; i < 10; ++i) ASSERT_EQ(step(Status::ok), SupervisorMode::ok);
  m_.stamp_ns = 8'000'000;
  EXPECT_EQ(step(Status::invalid_input, DriverFault::stale_stamp, false), SupervisorMode::holding);
  for (int i = 0; i < 5; ++i) step(Status::ok);
  EXPECT_EQ(count_events(log_, "fault_start", "stale_stamp"), 1u);
  EXPECT_EQ(count_events(log_, "fault_clear", "stale_stamp"), 1u);
  m_.enabling = false;  // the operator re-enables
  step(Status::ok);
  m_.enabling = true;
  EXPECT_EQ(step(Status::ok), SupervisorMode::ok);
  EXPECT_EQ(sup_.active_faults(), 0u);
}

}  // namespace supervisor_test
}  // namespace tandem::runtime
