// SimDriver + SimExecutor: the cell behind the driver interface, in lock-step.
#include "tandem/runtime/sim_executor.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/sim_probe.hpp"

namespace tandem::runtime {
namespace {

constexpr double kPeriod = 0.001;  // s, two physics steps of 0.5 ms

sim::HandBehaviour grasp_between(double t0, double t1) {
  sim::HandBehaviour h;
  h.grasps = {{t0, t1}};
  return h;
}

struct Robot {
  model::RobotDescription robot = model::load_robot(model::find_robot_file("ur5"));
  model::ToolDescription tool = model::load_tool(model::find_tool_file("spray_gun"));
};

/// A joint-space wave around home, as a function of the cycle's time.
JointVec wave(const JointVec& home, double t) {
  JointVec q = home;
  for (int i = 0; i < q.size(); ++i) q[i] += 0.2 * std::sin(2.0 * t + i);
  return q;
}

class WaveStage : public Stage {
 public:
  explicit WaveStage(JointVec home) : home_(std::move(home)) {}
  const char* name() const noexcept override { return "wave"; }
  void update(Cycle& c) noexcept override {
    c.command->q_set = wave(home_, c.time);
    last_q_ = c.measurement->q;
  }
  JointVec home_, last_q_;
};

/// The same wave as the runners did it: a CellController of its own.
class WaveController : public sim::CellController {
 public:
  explicit WaveController(JointVec home) : home_(std::move(home)) {}
  double period() const override { return kPeriod; }
  void tick(sim::Cell& cell) override { cell.command_joint_positions(wave(home_, cell.time())); }
  JointVec home_;
};

TEST(SimExecutor, RunsBitIdenticallyToTheCellsOwnControllerLoop) {
  const Robot r;
  sim::Cell direct(r.robot, r.tool, {}, true, grasp_between(0.1, 0.3));
  WaveController controller(r.robot.home);
  direct.add_controller(controller);
  for (int k = 0; k < 1000; ++k) direct.step();

  sim::Cell cell(r.robot, r.tool, {}, true, grasp_between(0.1, 0.3));
  SimDriver driver(cell, kPeriod);
  WaveStage stage(r.robot.home);
  Pipeline pipeline;
  pipeline.add(stage);
  EventLog events;
  SimExecutor exec(cell, driver, pipeline, events);
  exec.start(r.robot.home);
  SimRunLimits limits;
  limits.max_steps = 1000;
  const SimRunStats s = exec.run(limits);
  EXPECT_EQ(s.steps, 1000);
  EXPECT_EQ(exec.periods(), 500);
  EXPECT_EQ(cell.time(), direct.time());
  for (int i = 0; i < r.robot.dof(); ++i) EXPECT_EQ(cell.true_q()[i], direct.true_q()[i]) << "joint " << i;
  EXPECT_EQ(cell.read_ft().force, direct.read_ft().force);
  EXPECT_EQ(events.total(), 0u);
}

TEST(SimExecutor, PacedRunsTheSameStepsNoFasterThanThePaceAndAccountsForEveryStep) {
  const Robot r;
  SimRunStats stats[2];
  JointVec q[2];
  JitterHistogram lateness;
  for (int paced = 0; paced < 2; ++paced) {
    sim::Cell cell(r.robot, r.tool, {}, true, grasp_between(0.1, 0.3));
    SimDriver driver(cell, kPeriod);
    WaveStage stage(r.robot.home);
    Pipeline pipeline;
    pipeline.add(stage);
    EventLog events;
    SimExecutor exec(cell, driver, pipeline, events);
    exec.start(r.robot.home);
    SimRunLimits limits;
    limits.max_steps = 400;  // 0.2 s of cell time
    if (paced) limits.pace = 4.0, limits.lateness = &lateness;  // 50 ms of wall time at least
    stats[paced] = exec.run(limits);
    q[paced] = cell.true_q();
  }
  EXPECT_EQ(q[1], q[0]);  // pacing only sleeps
  EXPECT_EQ(stats[0].overruns, 0);
  EXPECT_GE(stats[1].wall_time, 0.2 / 4.0);
  // Every paced step was either on time (its lateness counted) or an overrun.
  EXPECT_EQ(static_cast<long>(lateness.count()) + stats[1].overruns, stats[1].steps);
}

TEST(SimDriver, MeasuresWhatTheRobotWouldReportAndEnablingFromTheScript) {
  const Robot r;
  sim::Cell cell(r.robot, r.tool, {}, true, grasp_between(0.1, 0.3));
  SimDriver driver(cell, kPeriod);
  EXPECT_EQ(driver.info().name, "sim");
  EXPECT_EQ(driver.info().dof, r.robot.dof());
  EXPECT_EQ(driver.info().pacing, Pacing::clock);
  driver.start(r.robot.home);
  DriverMeasurement m;
  JointVec previous;
  int enabled_periods = 0;
  for (int k = 0; k < 400; ++k) {  // 0.2 s, a wave commanded
    if (k % 2 == 0) {
      ASSERT_EQ(driver.read(m), Status::ok);
      EXPECT_EQ(m.q, cell.read_joint_state().q);
      EXPECT_EQ(m.stamp_ns, std::llround(cell.time() * 1e9));
      if (k > 0) {
        for (int i = 0; i < m.q.size(); ++i) EXPECT_DOUBLE_EQ(m.qd[i], (m.q[i] - previous[i]) / kPeriod);
      } else {
        EXPECT_EQ(m.qd.norm(), 0.0);
      }
      previous = m.q;
      EXPECT_TRUE(m.ft_valid);
      EXPECT_TRUE(m.estop_ok);
      if (std::abs(cell.time() - 0.1) > 1e-6) {
        EXPECT_EQ(m.enabling, cell.time() > 0.1);
      }
      enabled_periods += m.enabling;
      DriverCommand c;
      c.q_set = wave(r.robot.home, cell.time());
      EXPECT_EQ(driver.write(c), Status::ok);
    }
    cell.step();
  }
  EXPECT_GT(enabled_periods, 90);
  EXPECT_GT((m.q - r.robot.home).norm(), 0.01) << "the wave moved the arm";
}

TEST(SimDriver, HoldsTheLastSetPointOnStopAndOnAnInvalidCommand) {
  const Robot r;
  sim::Cell cell(r.robot, r.tool, {});
  SimDriver driver(cell, kPeriod);
  EXPECT_THROW(driver.start(JointVec::Zero(r.robot.dof() + 1)), ConfigError);
  driver.start(r.robot.home);
  DriverCommand c;
  c.q_set = wave(r.robot.home, 0.5);
  ASSERT_EQ(driver.write(c), Status::ok);
  c.q_set[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(driver.write(c), Status::fault);
  EXPECT_EQ(driver.fault(), DriverFault::invalid_value);
  EXPECT_EQ(cell.servo_setpoint().size(), r.robot.dof());
  EXPECT_EQ(driver.held_setpoint(), wave(r.robot.home, 0.5));
  c.q_set = wave(r.robot.home, 0.9);
  c.stop = true;
  EXPECT_EQ(driver.write(c), Status::ok);
  EXPECT_EQ(driver.held_setpoint(), wave(r.robot.home, 0.5)) << "a stop holds, it does not follow";
  EXPECT_EQ(driver.fault(), DriverFault::none);
}

TEST(SimDriver, RejectsAPeriodOffThePhysicsGrid) {
  const Robot r;
  sim::Cell cell(r.robot, r.tool, {});
  EXPECT_THROW(SimDriver(cell, 0.00075), ConfigError);
}

/// Posts a job in period 5 and notes when its result shows.
class PostingStage : public Stage {
 public:
  struct Sum : Job {
    double result = 0;
    void run() override { result = 42; }
  };
  explicit PostingStage(WorkerLane& lane) : lane_(lane) {}
  const char* name() const noexcept override { return "posting"; }
  void update(Cycle& c) noexcept override {
    if (c.index == 5) lane_.post(job_);
    if (job_.done() && seen_ < 0) seen_ = c.index, value_ = job_.result;
    if (c.index == 20) c.command->q_set[0] = std::numeric_limits<double>::quiet_NaN();
    if (c.index == 21) c.command->q_set[0] = 0.0;
  }
  WorkerLane& lane_;
  Sum job_;
  std::int64_t seen_ = -1;
  double value_ = 0;
};

TEST(SimExecutor, RunsWorkerJobsInLockStepAndLogsEachWriteFaultOnce) {
  const Robot r;
  sim::Cell cell(r.robot, r.tool, {});
  SimDriver driver(cell, kPeriod);
  WorkerLane lane(WorkerLane::Mode::simulated, 2, 2);
  PostingStage stage(lane);
  Pipeline pipeline;
  pipeline.add(stage);
  EventLog events(16);
  SimExecutor exec(cell, driver, pipeline, events, &lane);
  exec.start(r.robot.home);
  SimRunLimits limits;
  limits.max_steps = 100000;
  limits.done = [&] { return exec.periods() >= 30; };
  int progress_calls = 0;
  limits.progress_every = 10;
  limits.progress = [&](double f) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    ++progress_calls;
  };
  const SimRunStats stats = exec.run(limits);
  // The 30th period ticks in the 59th physics step (periods tick before steps 0, 2, ..., 58).
  EXPECT_EQ(exec.periods(), 30);
  EXPECT_EQ(stats.steps, 59);
  EXPECT_EQ(progress_calls, 5);
  EXPECT_EQ(stage.seen_, 5 + 1 + 2) << "posted in 5, two periods of modelled latency";
  EXPECT_EQ(stage.value_, 42);
  // Period 20 sent NaN: held, logged once, cleared once in period 21.
  EXPECT_EQ(exec.write_faults(), 1u);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_STREQ(events[0].kind, "write_fault");
  EXPECT_STREQ(events[0].detail, "invalid_value");
  EXPECT_STREQ(events[1].kind, "write_fault_cleared");
}

/// What the base pipeline hands the rate group each period, and what the group hands back.
struct BaseSample {
  std::int64_t index = -1;
  double q0 = 0.0;  // rad, measured joint 1
};
struct GroupSample {
  std::int64_t run = -1;
  std::int64_t base_index = -1;  // of the BaseSample the run read
  double q0 = 0.0;
};

/// Base side: publishes its index and measured q, reads the group's latest output.
class BaseSide : public Stage {
 public:
  BaseSide(Latest<BaseSample>& out, Latest<GroupSample>& in) : out_(out), in_(in) { seen.reserve(1000); }
  const char* name() const noexcept override { return "base_side"; }
  void update(Cycle& c) noexcept override {
    out_.write(BaseSample{c.index, c.measurement->q[0]});
    GroupSample g;
    const bool fresh = in_.read(g);
    seen.push_back({c.index, fresh ? g.base_index : -1, g.q0});
  }
  struct Seen {
    std::int64_t index, fresh_from;  // fresh_from: the base index the group read, -1: not fresh
    double q0;
    bool operator==(const Seen&) const = default;
  };
  std::vector<Seen> seen;

 private:
  Latest<BaseSample>& out_;
  Latest<GroupSample>& in_;
};

/// Group side: reads the base's sample, publishes what it made of it.
class GroupSide : public Stage {
 public:
  GroupSide(const SimExecutor*& exec, Latest<BaseSample>& in, Latest<GroupSample>& out)
      : exec_(exec), in_(in), out_(out) { runs.reserve(1000); }
  const char* name() const noexcept override { return "group_side"; }
  void update(Cycle& c) noexcept override {
    BaseSample b;
    in_.read(b);
    out_.write(GroupSample{c.index, b.index, b.q0});
    runs.push_back({c.index, exec_->periods(), b.index, b.q0, c.period,
                    c.measurement == nullptr && c.command == nullptr});
  }
  struct Run {
    std::int64_t index, base_period, read_base_index;
    double q0, period;
    bool no_driver;
    bool operator==(const Run&) const = default;
  };
  std::vector<Run> runs;

 private:
  const SimExecutor*& exec_;
  Latest<BaseSample>& in_;
  Latest<GroupSample>& out_;
};

struct GroupedRun {
  std::vector<BaseSide::Seen> seen;
  std::vector<GroupSide::Run> runs;
  JointVec true_q;
};

/// 500 periods of the wave with a group of period 7.2 ms (7 periods), phase 3.
GroupedRun run_with_group(const Robot& r, bool with_group) {
  sim::Cell cell(r.robot, r.tool, {});
  SimDriver driver(cell, kPeriod);
  Latest<BaseSample> to_group;
  Latest<GroupSample> from_group;
  const SimExecutor* exec_ptr = nullptr;
  WaveStage wave_stage(r.robot.home);
  BaseSide base(to_group, from_group);
  GroupSide group(exec_ptr, to_group, from_group);
  Pipeline pipeline, slow;
  pipeline.add(wave_stage);
  pipeline.add(base);
  slow.add(group);
  EventLog events;
  SimExecutor exec(cell, driver, pipeline, events);
  exec_ptr = &exec;
  RateGroupParams p;
  p.period = 0.0072;
  p.phase = 3;
  if (with_group) {
    EXPECT_EQ(exec.add_rate_group(slow, p), 0u);
  }
  exec.start(r.robot.home);
  SimRunLimits limits;
  limits.max_steps = 1000;
  exec.run(limits);
  EXPECT_EQ(exec.periods(), 500);
  if (with_group) {
    EXPECT_EQ(exec.rate_group_runs(0), static_cast<std::int64_t>(group.runs.size()));
  }
  return {base.seen, group.runs, cell.true_q()};
}

// Lock-step: the group runs exactly in the base periods 3, 10, 17, ... (index % 7 == 3), after
// the base pipeline (it reads the base's sample of that very period) and the base reads the
// group's output in the next period; two runs are identical, and the base's run is the one it
// has without the group.
TEST(SimExecutor, RunsARateGroupInLockStepAtItsIndicesAfterTheBasePipeline) {
  const Robot r;
  const GroupedRun a = run_with_group(r, true);
  ASSERT_EQ(a.runs.size(), 71u);  // 3, 10, ..., 493
  for (std::size_t j = 0; j < a.runs.size(); ++j) {
    const GroupSide::Run& g = a.runs[j];
    const auto expected = static_cast<std::int64_t>(3 + 7 * j);
    EXPECT_EQ(g.index, static_cast<std::int64_t>(j));
    EXPECT_EQ(g.base_period, expected) << "run " << j;
    EXPECT_EQ(g.read_base_index, expected) << "the base's sample of the same period";
    EXPECT_DOUBLE_EQ(g.period, 0.007);
    EXPECT_TRUE(g.no_driver);
  }
  ASSERT_EQ(a.seen.size(), 500u);
  for (const BaseSide::Seen& s : a.seen) {
    const bool after_group = s.index >= 4 && (s.index - 4) % 7 == 0;
    EXPECT_EQ(s.fresh_from, after_group ? s.index - 1 : -1) << "period " << s.index;
  }
  const GroupedRun b = run_with_group(r, true);
  EXPECT_TRUE(a.seen == b.seen);
  EXPECT_TRUE(a.runs == b.runs);
  const GroupedRun alone = run_with_group(r, false);
  for (int i = 0; i < r.robot.dof(); ++i) {
    EXPECT_EQ(a.true_q[i], b.true_q[i]) << "joint " << i;
    EXPECT_EQ(a.true_q[i], alone.true_q[i]) << "joint " << i;
  }
  EXPECT_GT(std::abs(a.runs.back().q0 - a.runs.front().q0), 1e-3) << "the robot moved";
}

TEST(SimExecutor, RefusesARateGroupFasterThanTheBase) {
  const Robot r;
  sim::Cell cell(r.robot, r.tool, {});
  SimDriver driver(cell, kPeriod);
  Pipeline pipeline, slow;
  EventLog events;
  SimExecutor exec(cell, driver, pipeline, events);
  RateGroupParams p;
  p.period = 0.0005;
  EXPECT_THROW(exec.add_rate_group(slow, p), ConfigError);
  EXPECT_EQ(exec.rate_groups(), 0u);
}

}  // namespace
}  // namespace tandem::runtime
