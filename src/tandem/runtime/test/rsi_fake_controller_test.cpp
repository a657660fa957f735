// RsiDriver against the loopback fake controller on 127.0.0.1: the two real implementations of
// the two ends of an RSI link, each in its own thread, in real time (about 3 s in all).
#include "tandem/runtime/rsi_fake_controller.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/runtime/rsi_driver.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::runtime {
namespace {

const model::RobotDescription& ur5() {
  static const model::RobotDescription r = model::load_robot(model::find_robot_file("ur5"));
  return r;
}

/// One link: a driver on a free port and a controller sending to it, run for `seconds`.
struct Link {
  /// With `cell`, the controller runs that cell (and `hook`) instead of its own.
  explicit Link(RsiFakeControllerParams fp = {}, std::unique_ptr<sim::Cell> cell = nullptr,
                RsiCellHook* hook = nullptr) {
    RsiDriverParams dp;
    dp.port = 0;
    dp.timeout = 0.3;  // s: generous, a shared test machine may stall a process for ~0.1 s
    dp.start_timeout = 1.0;
    driver = std::make_unique<RsiDriver>(dp);
    fp.sensor_port = driver->local_port();
    controller = cell ? std::make_unique<RsiFakeController>(ur5(), ur5().home, fp, std::move(cell), hook)
                      : std::make_unique<RsiFakeController>(ur5(), ur5().home, fp);
  }
  ~Link() {
    controller->request_stop();
    if (thread.joinable()) thread.join();
  }
  /// `seconds`: the controller's longest run; the tests stop it once they have served their
  /// cycles, so give room for a loaded machine's overruns (ctest -j2 beside builds: 92 of them
  /// in 177 cycles once, and 1 s of cycles was not enough for 200 answers).
  void start(double seconds) {
    thread = std::thread([this, seconds] { controller->run(seconds); });
    driver->start(ur5().home);
  }
  /// Runs the sensor side until the driver faults or `cycles` were read; `command(i, m, c)`
  /// sets the command of cycle i and returns false to leave that packet unanswered.
  template <class Command>
  int serve(int cycles, Command&& command) {
    DriverMeasurement m;
    DriverCommand c;
    c.q_set = driver->q_start();
    for (int i = 0; i < cycles; ++i) {
      if (!usable(driver->read(m)) && driver->fault() != DriverFault::late_packet &&
          driver->fault() != DriverFault::lost_packet)
        return i;
      if (command(i, m, c)) driver->write(c);
    }
    return cycles;
  }
  void join() {
    if (thread.joinable()) thread.join();
  }
  std::unique_ptr<RsiDriver> driver;
  std::unique_ptr<RsiFakeController> controller;
  std::thread thread;
};

TEST(RsiFakeController, RobotFollowsTheCommandedOffsetWithinItsLimits) {
  Link link;
  link.start(3.0);
  const JointVec q0 = link.driver->q_start();
  JointVec offset = JointVec::Zero(6);
  offset[0] = 1.0;  // rad: long enough to reach the velocity limit (sqrt(a_max x 1 rad) > v_max)
  offset[2] = -0.05;
  const double vmax = ur5().velocity_limits()[0];
  double fastest = 0.0;
  JointVec q_prev = q0;
  std::int64_t stamp_prev = 0;
  const int served = link.serve(200, [&](int, const DriverMeasurement& m, DriverCommand& c) {
    if (stamp_prev != 0)  // the IPOC step, in case a packet was lost
      fastest = std::max(fastest, std::abs(m.q[0] - q_prev[0]) /
                                      (1e-9 * static_cast<double>(m.stamp_ns - stamp_prev)));
    q_prev = m.q;
    stamp_prev = m.stamp_ns;
    c.q_set = q0 + offset;
    return true;
  });
  link.controller->request_stop();
  link.join();
  EXPECT_EQ(served, 200);
  const JointVec q = link.controller->q();
  EXPECT_NEAR(q[0], q0[0] + 1.0, 1e-6);
  EXPECT_NEAR(q[2], q0[2] - 0.05, 1e-6);
  EXPECT_NEAR(q[1], q0[1], 1e-9);
  // The step was larger than a period at full speed: the interpolator limited it, and the
  // speed seen by the sensor side never exceeds the description's limit.
  EXPECT_GT(link.controller->counters().limited, 10u);
  EXPECT_LE(fastest, vmax * (1 + 1e-6));
  EXPECT_GT(fastest, 0.9 * vmax);  // and it did use it
  EXPECT_FALSE(link.controller->stopped());
  // Late answers here come only from this machine's load (the sensor side answers at once);
  // they are reported, and with HOLDON 1 they do not disturb the motion.
  const RsiFakeCounters& k = link.controller->counters();
  std::printf("late answers %llu of %llu cycles (stale %llu, own overruns %llu)\n",
              static_cast<unsigned long long>(k.late_answers),
              static_cast<unsigned long long>(k.cycles),
              static_cast<unsigned long long>(k.stale_answers),
              static_cast<unsigned long long>(k.overruns));
  EXPECT_LT(k.late_answers, k.cycles / 4);
  EXPECT_EQ(link.driver->counters().malformed, 0u);
}

TEST(RsiFakeController, LateAnswersBeyondTheLimitStopItAndTheDriverTimesOut) {
  RsiFakeControllerParams p;
  p.late_limit = 3;
  Link link(p);
  link.start(2.0);
  DriverFault last = DriverFault::none;
  const int served = link.serve(400, [&](int i, const DriverMeasurement&, DriverCommand&) {
    return i < 50;  // answer 50 cycles, then none
  });
  last = link.driver->fault();
  link.join();
  EXPECT_LT(served, 400);
  EXPECT_EQ(last, DriverFault::timeout);
  EXPECT_TRUE(link.controller->stopped());
  EXPECT_STREQ(link.controller->stop_reason(), "late_limit");
  EXPECT_EQ(link.controller->counters().max_late_in_row, 4u);  // limit 3: the 4th stops it
  EXPECT_GE(link.controller->counters().late_answers, 4u);
}

/// Reaches an offset, then leaves `skipped` answers out, then answers again.
struct HoldonRun {
  bool stopped;
  std::string reason;
  double min_offset;  // rad, smallest offset of joint 0 seen after the gap
};
HoldonRun holdon_run(int holdon) {
  RsiFakeControllerParams p;
  p.holdon = holdon;
  p.late_limit = 20;  // far above the 2 injected ones: a loaded machine adds some
  Link link(p);
  link.start(3.0);
  const JointVec q0 = link.driver->q_start();
  double min_offset = 1e9;
  link.serve(150, [&](int i, const DriverMeasurement& m, DriverCommand& c) {
    c.q_set = q0;
    c.q_set[0] += 0.2;
    if (i > 100) min_offset = std::min(min_offset, m.q[0] - q0[0]);
    return i < 90 || i >= 92;  // two late answers, within the limit
  });
  link.controller->request_stop();
  link.join();
  return {link.controller->stopped(), link.controller->stop_reason(), min_offset};
}

TEST(RsiFakeController, HoldonOneRepeatsTheLastCorrection) {
  const HoldonRun r = holdon_run(1);
  EXPECT_FALSE(r.stopped) << r.reason;
  EXPECT_NEAR(r.min_offset, 0.2, 1e-6);  // never pulled back toward the start pose
}

TEST(RsiFakeController, HoldonZeroJumpsToTheStartPoseAndFaults) {
  const HoldonRun r = holdon_run(0);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.reason, "holdon0_jump");
}

TEST(RsiFakeController, MujocoCellTracksTheCorrection) {
  RsiFakeControllerParams p;
  p.use_mujoco = true;
  Link link(p);
  link.start(3.0);
  const JointVec q0 = link.driver->q_start();
  DriverMeasurement last;
  link.serve(150, [&](int, const DriverMeasurement& m, DriverCommand& c) {
    last = m;
    c.q_set = q0;
    c.q_set[1] += 0.05;
    return true;
  });
  // The extension elements came through: the cell's F/T sample and the enabling switch.
  EXPECT_TRUE(last.ft_valid);
  EXPECT_TRUE(last.enabling);
  EXPECT_TRUE(all_finite(last.ft.force));
  // The decoded wrench is the cell's sample, not the driver's default zeros: the unloaded cell
  // reads its sensor's noise (about 0.04 N), never exactly 0. (The values themselves are
  // checked digit for digit in the protocol tests.)
  EXPECT_GT(last.ft.force.norm() + last.ft.torque.norm(), 0.0);
  link.controller->request_stop();
  link.join();
  // The cell's servo and dynamics lag the set-point, but after 0.6 s at rest it is there.
  EXPECT_NEAR(link.controller->q()[1], q0[1] + 0.05, 2e-3);
  EXPECT_NEAR(link.controller->q()[0], q0[0], 2e-3);
  EXPECT_FALSE(link.controller->stopped());
}

/// Records, before each drive sample, the cell's time and the set-point the drive tracks.
struct DriveSamples : RsiCellHook {
  explicit DriveSamples(std::size_t n) { time.reserve(n), setpoint.reserve(n); }
  void before_step(sim::Cell& cell) noexcept override {
    if (time.size() == time.capacity()) return;  // no allocation on the controller's thread
    time.push_back(cell.time());
    setpoint.push_back(cell.servo_setpoint()[0]);
  }
  std::vector<double> time, setpoint;
};

// The fine interpolator: the cell's drive gets a set-point every 1 ms (its command period), on
// a ramp within each 4 ms cycle, and the cell's clock advances by exactly one cycle per cycle.
// With the 4 ms staircase it had before, three of every four steps of the drive's set-point
// were zero and the fourth four times as large.
TEST(RsiFakeController, TheCellsDriveGetsARampAtItsOwnRateNotA4msStaircase) {
  const model::RobotDescription& robot = ur5();
  auto cell = std::make_unique<sim::Cell>(robot, std::nullopt, sim::CellParams{});
  DriveSamples samples(4000);
  RsiFakeControllerParams p;
  Link link(p, std::move(cell), &samples);
  link.start(3.0);
  const JointVec q0 = link.driver->q_start();
  const double rate = 0.2, T = p.period;  // rad/s on A1, well within its limits
  int cycles = 0;
  link.serve(200, [&](int i, const DriverMeasurement&, DriverCommand& c) {
    c.q_set = q0;
    c.q_set[0] += rate * T * i;
    cycles = i + 1;
    return true;
  });
  link.controller->request_stop();
  link.join();
  const std::size_t n = samples.time.size();
  ASSERT_GT(n, 4u * 150u) << cycles << " cycles";
  // Four drive samples a cycle, 1 ms apart on the cell's clock, to the last one.
  for (std::size_t j = 1; j < n; ++j)
    ASSERT_NEAR(samples.time[j] - samples.time[j - 1], 0.001, 1e-9) << "sample " << j;
  // Once the interpolator has caught up with the moving correction (the middle of the run),
  // every 1 ms step of the drive's set-point is rate x 1 ms (0.2 mrad): a ramp, not a staircase
  // (0 and 0.8 mrad). Tolerance: AK goes as degrees with 6 decimals, 1.7e-8 rad a cycle.
  for (std::size_t j = n / 3; j < 2 * n / 3; ++j)
    ASSERT_NEAR(samples.setpoint[j] - samples.setpoint[j - 1], rate * 0.001, 2e-8) << "sample " << j;
}

TEST(RsiFakeController, RefusesACellWhoseDriveSamplesDoNotFitTheCycle) {
  sim::CellParams cp;
  cp.servo.command_period = 0.003;  // 4 ms / 3 ms: uneven drive samples
  auto cell = std::make_unique<sim::Cell>(ur5(), std::nullopt, cp);
  RsiFakeControllerParams p;
  EXPECT_THROW(RsiFakeController(ur5(), ur5().home, p, std::move(cell), nullptr), ConfigError);
}

TEST(RsiFakeController, RejectsBadParameters) {
  RsiFakeControllerParams p;
  p.holdon = 2;
  EXPECT_THROW(RsiFakeController(ur5(), ur5().home, p), ConfigError);
  p = {};
  p.period = 0.005;
  EXPECT_THROW(RsiFakeController(ur5(), ur5().home, p), ConfigError);
  p = {};
  EXPECT_THROW(RsiFakeController(ur5(), JointVec::Zero(5), p), ConfigError);
}

}  // namespace
}  // namespace tandem::runtime
