#pragma once
/// What a position-controlled robot offers the cell (README "Running on a real robot"), as one
/// interface that the MuJoCo cell (SimDriver), scripted faults (FakeDriver) and real controllers
/// (RsiDriver: KUKA RSI over UDP) implement. Units: rad, rad/s, N, N m, s; the wrench is in the
/// F/T sensor frame of the robot description, load convention (sim/ft_sensor.hpp).
///
/// Pacing: a driver-paced driver (RSI, EGM, FRI) blocks in read() until the controller's packet
/// arrives, and that packet sets the period; a clock-paced one returns at once and the executor
/// sleeps to absolute deadlines. read() and write() are real-time safe (no allocation, no
/// exception, bounded time apart from the driver-paced wait); start() and stop() are not.

#include <cstdint>
#include <string>

#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::runtime {

enum class Pacing : std::uint8_t {
  driver,  ///< the controller's packet sets the period; read() waits for it
  clock,   ///< the executor sleeps to absolute deadlines
};

struct DriverInfo {
  std::string name;       ///< "sim", "fake", "rsi", for logs and the CLI
  int dof = 0;            ///< joints commanded and measured
  double period = 0.001;  ///< s, control period (for a driver-paced driver: the controller's)
  Pacing pacing = Pacing::clock;
  /// s: a forward jump of the stamp larger than this is a restart of the controller's clock,
  /// not lost packets (the executor's driver-paced Cycle::time); 0: 25 periods.
  double max_stamp_gap = 0.0;
};

/// One measurement of the robot, as its controller reports it.
struct DriverMeasurement {
  std::int64_t stamp_ns = 0;  ///< ns, the controller's time stamp of q (monotonic, its own clock)
  JointVec q;                 ///< rad (m for prismatic joints), measured
  JointVec qd;                ///< rad/s; a driver whose robot reports none differentiates q
  Wrench ft;                  ///< F/T sample, sensor frame, load convention
  bool ft_valid = false;      ///< false: no sensor, or the sample is stale or saturated
  bool enabling = false;      ///< the enabling (dead-man) switch is held
  bool estop_ok = true;       ///< the emergency-stop chain is closed
};

/// What the cell sends each period.
struct DriverCommand {
  JointVec q_set;     ///< rad, absolute joint position set-point
  bool stop = false;  ///< stop output: the robot must stop (protective stop) and hold
};

/// Why read() or write() did not return Status::ok. One value per kind, so an executor can log
/// each fault once when it starts and once when it clears.
enum class DriverFault : std::uint8_t {
  none = 0,
  lost_packet,        ///< no measurement this period
  late_packet,        ///< the measurement or our answer missed its cycle
  stale_stamp,        ///< the time stamp did not advance (or jumped back)
  invalid_value,      ///< NaN/Inf or out-of-range values in the measurement
  frozen_joints,      ///< measured joints identical for longer than the driver allows
  enabling_released,  ///< the dead-man switch was let go
  estop,              ///< the emergency-stop chain opened
  timeout,            ///< no valid packet for longer than the driver's timeout: connection lost
  protocol_error,     ///< malformed packet, wrong joint count, repeated or skipped sequence number
};

/// Name of a fault, for logs and JSON ("lost_packet", ...).
const char* to_string(DriverFault f) noexcept;

class RobotDriver {
 public:
  virtual ~RobotDriver() = default;
  virtual DriverInfo info() const = 0;
  /// Connects and checks the robot against what the cell expects (joint count, start pose near
  /// q_expected). Not real-time. Throws ConfigError (exit 2) for a mismatch that configuration
  /// must fix, such as a wrong joint count, and std::runtime_error when the robot cannot be
  /// reached.
  virtual void start(const JointVec& q_expected) = 0;
  /// Fills m with the newest measurement. A driver-paced driver blocks until its packet arrives
  /// (bounded by its timeout). On anything but Status::ok, fault() says why; m then holds the
  /// last valid values.
  virtual Status read(DriverMeasurement& m) noexcept = 0;
  /// Sends the command of this period (or, for a driver-paced driver, the answer to the packet
  /// read last).
  virtual Status write(const DriverCommand& c) noexcept = 0;
  /// The fault behind the last non-ok read() or write(); none after an ok one.
  virtual DriverFault fault() const noexcept = 0;
  /// Stops the robot and disconnects. Not real-time; safe to call twice.
  virtual void stop() noexcept = 0;
};

}  // namespace tandem::runtime
