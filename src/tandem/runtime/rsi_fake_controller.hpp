#pragma once
/// A loopback KUKA RSI controller: the robot side of RsiDriver, for tests and for
/// `tandem fake-controller rsi`. Every period (4 or 12 ms, on absolute deadlines) it sends a <Rob>
/// (AIPos, ASPos, RIst zeros, Delay, IPOC in ms) to the sensor side, waits until the end of the
/// cycle for the <Sen> with the same IPOC, and moves its simulated robot toward q_start + AK:
///   - always through its own interpolator, which keeps the set-point within the robot's joint
///     position, velocity and acceleration limits (models/robots/*.yaml) and tracks a moving
///     target (it brakes toward the target's velocity, not to rest);
///   - optionally (use_mujoco) the MuJoCo cell (sim::Cell, its joint servo and dynamics) tracks
///     that set-point and AIPos is the cell's measured joints; otherwise AIPos is the set-point.
///     As a KRC's fine interpolator does, the drive gets the set-point at its own rate
///     (servo.command_period), on a ramp from the last cycle's to this cycle's: a 4 ms step
///     would jolt the drive 250 times a second.
///
/// Until the first answer arrives it only sends (as if the robot program started RSI once the
/// sensor side is up, the order the drivers' manuals prescribe); from then on:
/// Faults as a KRC models them (the RSI ETHERNET object's parameters):
///   - an answer missing at the end of its cycle, or with another IPOC, is late (when this
///     process itself woke late, as a real controller never does, the window ends no earlier
///     than half a period after it woke); more than
///     late_limit late answers in a row stop the motion: it stops sending (the sensor side's
///     read() then times out) and stop_reason() says why;
///   - HOLDON = 1: a late answer repeats the last correction;
///     HOLDON = 0: a late answer resets the correction to 0, which with absolute corrections is a
///     jump back to the start pose; when that jump is more than one period of the velocity limit
///     it stops, as a real controller does (it faults on the command jump);
///   - <Stop>1</Stop> in an answer stops the motion.
/// Outgoing packets can be delayed (latency + uniform jitter) and dropped (loss), from a seed.
/// Network: 127.0.0.1 by default.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/model/robot_description.hpp"

namespace tandem::sim {
class Cell;
}

namespace tandem::runtime {

struct RsiFakeControllerParams {
  /// Where the sensor side (RsiDriver) listens: a loopback address (127.x; ConfigError else).
  std::string sensor_address = "127.0.0.1";
  int sensor_port = 49152;
  double period = 0.004;    ///< s, 0.004 or 0.012
  double latency = 0.0;     ///< s added before each <Rob> is sent
  double jitter = 0.0;      ///< s, uniform extra delay in [0, jitter]
  double loss = 0.0;        ///< probability that a <Rob> is not sent
  int late_limit = 10;      ///< late answers in a row tolerated; one more stops the motion
  int holdon = 1;           ///< HOLDON of the correction: 1 repeat the last, 0 reset to 0
  bool use_mujoco = false;  ///< run the MuJoCo cell behind the interpolator
  /// Send the extension elements (rsi_protocol.hpp): <FT> (the cell's F/T sensor, with
  /// use_mujoco) and <Enable> (the value of `enabling`).
  bool send_extensions = true;
  bool enabling = true;  ///< the simulated enabling switch, when send_extensions
  std::uint64_t seed = 1;
  /// Throws ConfigError for values out of range.
  void validate() const;

  /// The keys a scenario sets in `cell.runtime.fake_rsi` (the port and period come from the
  /// command line, the seed from `cell.seed`).
  template <class V>
  void visit(V& v) {
    v("latency", latency, Range::closed(0.0, 1.0), "s");
    v("jitter", jitter, Range::closed(0.0, 1.0), "s");
    v("loss", loss, Range::closed(0.0, 1.0));
    v("late_limit", late_limit, Range::closed(0, 100000));
    v("holdon", holdon, Range::closed(0, 1));
    v("send_extensions", send_extensions);
    v("enabling", enabling);
  }
};

struct RsiFakeCounters {
  std::uint64_t cycles = 0;         ///< periods run
  std::uint64_t sent = 0;           ///< <Rob> sent
  std::uint64_t dropped = 0;        ///< <Rob> not sent (injected loss)
  std::uint64_t answers = 0;        ///< answers in time with the right IPOC
  std::uint64_t late_answers = 0;   ///< cycles whose answer was missing or late
  std::uint64_t stale_answers = 0;  ///< answers received with an old IPOC (arrived too late)
  std::uint64_t malformed_answers = 0;
  std::uint64_t max_late_in_row = 0;
  std::uint64_t overruns = 0;  ///< our own cycles that started late (load on this machine)
  double max_wake_late = 0.0;  ///< s, the latest start of one of our own cycles
  std::uint64_t limited = 0;   ///< cycles in which the interpolator limited the motion
  std::uint64_t waiting = 0;   ///< cycles before the first answer (not counted as late)
};

/// What moves in the fake controller's cell beside the robot, e.g. a scenario's operator who
/// pushes the tool (app/walkthrough_rsi.hpp). Called on the controller's thread before each
/// drive sample of the cell (period / servo.command_period times a cycle: 4 at 4 ms and 1 kHz);
/// cell time 0 is the first answer of the sensor side. Real-time safe.
class RsiCellHook {
 public:
  virtual ~RsiCellHook() = default;
  virtual void before_step(sim::Cell& cell) noexcept = 0;
};

class RsiFakeController {
 public:
  /// robot: the description whose limits apply (its dof ≤ 6); q_start: rad, where RSI starts.
  /// Opens a UDP socket on 127.0.0.1 (any port). Throws ConfigError / std::runtime_error.
  RsiFakeController(const model::RobotDescription& robot, const JointVec& q_start,
                    const RsiFakeControllerParams& p);
  /// With a cell built by the caller (its tool and operator's hand; reset here to q_start)
  /// instead of the bare robot: use_mujoco is implied. With a hook, the cell stands still until
  /// the sensor side's first answer (so an operator's script starts with the program), the hook
  /// runs every cycle after that, and <Enable> is the hand's grasp when the cell has a hand.
  RsiFakeController(const model::RobotDescription& robot, const JointVec& q_start,
                    const RsiFakeControllerParams& p, std::unique_ptr<sim::Cell> cell,
                    RsiCellHook* hook = nullptr);
  ~RsiFakeController();
  RsiFakeController(const RsiFakeController&) = delete;
  RsiFakeController& operator=(const RsiFakeController&) = delete;

  /// Runs cycles on the calling thread until `seconds` have passed, request_stop() is called,
  /// or the motion is stopped by a fault. Returns the number of cycles run.
  std::uint64_t run(double seconds);
  /// Thread-safe: makes run() return at the end of the current cycle.
  void request_stop() noexcept { quit_.store(true); }

  /// Thread-safe: true once a fault or a <Stop> stopped the motion.
  bool stopped() const noexcept { return stopped_.load(); }
  /// Static text: "" while running, "late_limit", "holdon0_jump", "stop_requested".
  const char* stop_reason() const noexcept { return stop_reason_.load(); }
  /// Read after run() returned (or from its thread).
  const RsiFakeCounters& counters() const noexcept { return counters_; }
  /// rad: the robot's measured joints (what AIPos reports), and the correction target.
  const JointVec& q() const noexcept { return q_meas_; }
  const JointVec& q_target() const noexcept { return q_target_; }
  const JointVec& q_start() const noexcept { return q_start_; }
  std::int64_t ipoc() const noexcept { return ipoc_; }

 private:
  void stop_motion(const char* reason) noexcept;
  void step_robot() noexcept;  // one period of the interpolator (and the cell)
  bool wait_answer(std::int64_t deadline_ns) noexcept;

  RsiFakeControllerParams p_;
  model::RobotDescription robot_;
  int n_ = 0;
  int fd_ = -1;
  std::unique_ptr<sim::Cell> cell_;
  RsiCellHook* hook_ = nullptr;
  JointVec q_start_, q_set_, qd_set_, q_meas_, q_target_, lower_, upper_, vmax_, amax_;
  JointVec q_target_last_;  // last cycle's target (its velocity is tracked)
  JointVec q_set_last_, q_fine_;  // the cycle's start set-point, and the drive's between them
  std::array<double, 6> ak_{};  // deg, the correction in force
  std::int64_t ipoc_ = 0;
  std::mt19937_64 rng_;
  RsiFakeCounters counters_;
  std::uint64_t late_in_row_ = 0;
  bool connected_ = false;  // a first answer arrived: from now on missing answers are late
  std::atomic<bool> quit_{false}, stopped_{false};
  std::atomic<const char*> stop_reason_{""};
};

}  // namespace tandem::runtime
