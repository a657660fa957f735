// The walk-through behind a Supervisor, as it runs through RSI, in the simulated cell: a fault
// in the middle of the playback holds the robot; after the operator's press the playback goes
// on from where it was held, on the taught path (no dash in joint space), and still ends.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tandem/app/walkthrough_painter.hpp"
#include "tandem/app/walkthrough_stage.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/runtime/supervisor.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {
namespace walkthrough_supervised_test {

constexpr int kFaultPeriods = 150, kReleasedPeriods = 20;

/// Before the supervisor: 1 s into the playback, kFaultPeriods reads fail (protocol_error);
/// then the enabling switch reads released, then pressed (the operator's re-enable).
class FaultInjector final : public runtime::Stage {
 public:
  explicit FaultInjector(const WalkthroughStage& w) : w_(w) {}
  const char* name() const noexcept override { return "fault_injector"; }
  void update(runtime::Cycle& c) noexcept override {
    if (start_ < 0 && w_.phase() == WalkthroughPhase::playback && w_.playback_time() > 1.0)
      start_ = c.index;
    if (start_ < 0) return;
    const std::int64_t k = c.index - start_;
    if (k < kFaultPeriods) {
      c.read_status = Status::fault;
      c.fault = runtime::DriverFault::protocol_error;
    } else if (k < kFaultPeriods + 2 * kReleasedPeriods) {
      copy_ = *c.measurement;
      copy_.enabling = k >= kFaultPeriods + kReleasedPeriods;
      c.measurement = &copy_;
    }
  }
  std::int64_t start_ = -1;

 private:
  const WalkthroughStage& w_;
  runtime::DriverMeasurement copy_;
};

/// After the program: the painter, and the supervisor's policy for the next period.
class PainterAndPolicy final : public runtime::Stage {
 public:
  PainterAndPolicy(const WalkthroughStage& w, runtime::Supervisor& s, const WalkthroughOperator& op,
                   runtime::SimPerson& person)
      : w_(w), s_(s), painter_(op.path, op.handle_offset, person) {}
  const char* name() const noexcept override { return "painter_and_policy"; }
  void update(runtime::Cycle& c) noexcept override {
    painter_.act(c.time, w_.branch());
    s_.require_enabling(w_.phase() == WalkthroughPhase::teach);
  }

 private:
  const WalkthroughStage& w_;
  runtime::Supervisor& s_;
  WalkthroughPainter painter_;
};

/// Last: what the driver is sent against the playback's own set-point at its playback time.
class PlaybackGap final : public runtime::Stage {
 public:
  explicit PlaybackGap(const WalkthroughStage& w) : w_(w) {}
  const char* name() const noexcept override { return "playback_gap"; }
  void update(runtime::Cycle& c) noexcept override {
    if (w_.branch() != WalkthroughPhase::playback || w_.playback() == nullptr) return;
    w_.playback()->sample(w_.playback_time(), q_, qd_, qdd_, spray_);
    max_gap = std::max(max_gap, (c.command->q_set - q_).cwiseAbs().maxCoeff());
  }
  double max_gap = 0.0;  // rad

 private:
  const WalkthroughStage& w_;
  JointVec q_, qd_, qdd_;
  bool spray_ = false;
};

TEST(WalkthroughSupervised, AHoldInThePlaybackWaitsAndGoesOnFromWhereItWasHeld) {
  const Scenario s = load_scenario(model::data_dir() / "scenarios/walkthrough-painting.yaml");
  const model::RobotDescription& robot = s.robot_description;
  const WalkthroughOperator op = walkthrough_operator(s);
  sim::Cell cell(robot, *s.tool_description, s.cell, true, op.hand);
  const double period = 1.0 / s.controller_rate;
  runtime::SimRig rig(cell, period);
  WalkthroughStage program(s, op.path, period, rig.lane);
  runtime::SupervisorParams sp;
  sp.velocity_limit = robot.velocity_limits();
  runtime::Supervisor supervisor(sp);
  program.follow(supervisor);
  FaultInjector faults(program);
  PainterAndPolicy painter(program, supervisor, op, rig.person);
  PlaybackGap gap(program);
  rig.add(faults).add(supervisor).add(program).add(painter).add(supervisor.output_stage()).add(gap);
  runtime::SimRunLimits limits;
  limits.max_steps = std::numeric_limits<long>::max();
  limits.done = [&] { return program.done() || cell.time() > 60.0; };
  rig.run(robot.home, limits);

  ASSERT_GE(faults.start_, 0) << "the playback started";
  EXPECT_TRUE(program.done()) << "and ended after the hold";
  EXPECT_EQ(program.held_periods(), kFaultPeriods + kReleasedPeriods);  // held until the press
  EXPECT_EQ(rig.events.count("supervisor_resume"), 3u);  // teach grasp, autonomous start, press
  // Sent = the playback's own set-point at its (stopped, then resumed) time, always: the hold
  // and the resume moved the robot along the path, not across to a reference that ran ahead.
  EXPECT_LT(gap.max_gap, 1e-9);
}

}  // namespace walkthrough_supervised_test
}  // namespace tandem::app
