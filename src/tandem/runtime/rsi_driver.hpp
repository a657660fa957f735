#pragma once
/// RsiDriver: a KUKA controller running RSI (Robot Sensor Interface) behind the RobotDriver
/// interface. Driver-paced: every cycle (4 ms or 12 ms, IPOC steps of 4 or 12) the controller
/// sends a <Rob> datagram to our UDP port; read() waits for it, write() answers with a <Sen>
/// carrying AK = q_set - q_start (deg) and the same IPOC, to the address the <Rob> came from.
/// q_start is the set-point (ASPos) of the first packet, where the robot's RSI context was
/// started (the corrections are absolute, relative to it: configure the AXISCORR object that
/// way, as the ROS-Industrial kuka_rsi_hw_interface does); a controller that sends no ASPos for
/// all dof axes: its actual pose (AIPos) instead. start() prints one line on stderr when the
/// first packet has no <Enable>: the enabling input then reads released and hand guiding stays
/// off (the safe default) until <Enable> is configured.
///
/// What read() reports (fault(); m keeps the last valid values when nothing new arrived):
///   ok                          a fresh packet, answer it with write()
///   lost_packet (invalid_input) fresh, but IPOC skipped cycles: packets were lost
///   late_packet (invalid_input) fresh, but older packets were queued unanswered (we were late)
///                               or it arrived more than late_factor periods after the last
///                               (both answerable: the Supervisor tolerates a few in a row)
///   stale_stamp (invalid_input) fresh, but IPOC jumped back more than restart_jump_periods:
///                               the controller restarted; counted from this packet on
///   protocol_error (fault)      malformed/truncated XML, wrong joint count, repeated IPOC
///                               (equal, or at most restart_jump_periods back), a flood of
///                               more than 64 datagrams none of them ours: counted, not
///                               answered
///   invalid_value (fault)       a non-finite number in the packet
///   timeout (fault)             no packet for `timeout` s: the controller stopped RSI
/// Units: rad (RSI's degrees are converted), s; stamp_ns = IPOC x 1e6.

#include <array>
#include <cstdint>
#include <string>

#include <netinet/in.h>

#include "tandem/core/config.hpp"
#include "tandem/runtime/robot_driver.hpp"
#include "tandem/runtime/rsi_protocol.hpp"

namespace tandem::runtime {

struct RsiDriverParams {
  std::string bind_address = "127.0.0.1";  ///< local IPv4 address (0.0.0.0: all interfaces)
  int port = 49152;            ///< local UDP port the controller sends to (0: any free one)
  std::string robot_address;   ///< accept datagrams only from this IPv4 (empty: any)
  int dof = 6;                 ///< axes the cell expects in AIPos
  double period = 0.004;       ///< s, the RSI cycle: 0.004 or 0.012
  double timeout = 0.1;        ///< s without a packet in read() before fault timeout
  double start_timeout = 5.0;  ///< s that start() waits for the first packet
  double late_factor = 1.5;    ///< a packet later than this many periods after the last is late
  double max_start_deviation = 0.05;  ///< rad, largest |q_first - q_expected| start() accepts
  /// IPOC cycles back beyond which a packet is a controller restart, not a repeated packet.
  int restart_jump_periods = 25;
  /// Checks the values (period 4 or 12 ms, dof 1..6, port range, ...); throws ConfigError.
  void validate() const;

  /// The keys a scenario sets in `cell.runtime.rsi` (the robot's address and our port come from
  /// `--robot HOST:PORT`, the axis count from the robot model). Ranges are the coarse ones;
  /// validate() the rest.
  template <class V>
  void visit(V& v) {
    v("bind_address", bind_address);
    v("period", period, Range::closed(0.004, 0.012), "s");
    v("timeout", timeout, Range::closed(0.004, 10.0), "s");
    v("start_timeout", start_timeout, Range::open_closed(0.0, 600.0), "s");
    v("late_factor", late_factor, Range::closed(1.0, 10.0), "periods");
    v("max_start_deviation", max_start_deviation, Range::open_closed(0.0, 3.2), "rad");
    v("restart_jump_periods", restart_jump_periods, Range::closed(1, 1'000'000), "periods");
  }
};

/// Counters since start(), readable at any time from the thread that calls read()/write().
struct RsiDriverCounters {
  std::uint64_t packets = 0;    ///< <Rob> datagrams received (any content)
  std::uint64_t answers = 0;    ///< <Sen> datagrams sent
  std::uint64_t malformed = 0;  ///< unparsable or truncated datagrams
  std::uint64_t wrong_joint_count = 0;
  std::uint64_t invalid_values = 0;  ///< non-finite numbers
  std::uint64_t repeated_ipoc = 0;   ///< IPOC equal to or just behind the last one
  std::uint64_t ipoc_restarts = 0;   ///< IPOC far behind the last one: re-baselined
  std::uint64_t skipped_ipoc = 0;    ///< cycles missing between consecutive IPOCs
  std::uint64_t late_packets =
      0;  ///< packets we answered late or not at all (queued behind newer ones)
  std::uint64_t timeouts = 0;
  std::uint64_t foreign = 0;  ///< datagrams from another address than robot_address
  std::uint64_t send_errors = 0;
};

class RsiDriver final : public RobotDriver {
 public:
  /// Validates the parameters (ConfigError) and opens and binds the socket (std::runtime_error
  /// if the port is taken).
  explicit RsiDriver(const RsiDriverParams& p);
  ~RsiDriver() override;
  RsiDriver(const RsiDriver&) = delete;
  RsiDriver& operator=(const RsiDriver&) = delete;

  DriverInfo info() const override;
  /// Waits up to start_timeout for the first valid <Rob> (std::runtime_error if none), checks
  /// its joint count (ConfigError naming expected and received) and its distance to q_expected
  /// (ConfigError; skipped when q_expected is empty), keeps it as q_start and answers it with
  /// a zero correction. The following read() returns the next packet.
  void start(const JointVec& q_expected) override;
  Status read(DriverMeasurement& m) noexcept override;
  /// Answers the last packet read: AK = q_set - q_start in degrees, Stop = c.stop. A non-finite
  /// or wrongly sized q_set repeats the last correction (fault invalid_value). Without a packet
  /// to answer (after a failed read) nothing is sent.
  Status write(const DriverCommand& c) noexcept override;
  DriverFault fault() const noexcept override { return fault_; }
  void stop() noexcept override;

  /// The local UDP port (the one bound, useful with port 0).
  int local_port() const noexcept { return local_port_; }
  const RsiDriverCounters& counters() const noexcept { return counters_; }
  /// rad, the set-point (else actual) pose of the first packet, to which AK is relative.
  const JointVec& q_start() const noexcept { return q_start_; }
  /// ns, from receiving the last answered <Rob> to sending its <Sen> (CLOCK_MONOTONIC).
  std::int64_t last_answer_latency_ns() const noexcept { return last_latency_ns_; }
  /// The last received packet, parsed (valid after an ok read()).
  const rsi::RobMessage& last_packet() const noexcept { return rob_; }

 private:
  enum class Receive { packet, timeout, error };
  Receive receive(int timeout_ms) noexcept;  // the newest datagram into buf_/len_
  Status fail(DriverFault f, Status s) noexcept;
  Status send_answer(const std::array<double, rsi::kMaxAxes>& ak_deg, bool stop) noexcept;

  RsiDriverParams p_;
  int fd_ = -1;
  int local_port_ = 0;
  std::uint32_t robot_ip_ = 0;  // network order; 0: any
  std::array<char, rsi::kMaxDatagram + 1> buf_{};
  std::size_t len_ = 0;
  std::uint64_t queued_ = 0;  // datagrams discarded behind the newest in the last receive
  sockaddr_in from_{};
  rsi::RobMessage rob_{};
  RsiDriverCounters counters_;
  DriverFault fault_ = DriverFault::none;
  JointVec q_start_, q_last_;
  std::array<double, rsi::kMaxAxes> last_ak_{};
  bool have_last_ = false;
  bool answer_pending_ = false;  // a packet read and not yet answered
  std::int64_t last_ipoc_ = -1;
  std::int64_t recv_ns_ = 0, last_recv_ns_ = 0, last_latency_ns_ = 0;
  bool started_ = false;
};

}  // namespace tandem::runtime
