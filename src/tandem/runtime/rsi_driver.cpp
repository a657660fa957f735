#include "tandem/runtime/rsi_driver.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/core/config.hpp"
#include "tandem/runtime/monotonic_clock.hpp"

namespace tandem::runtime {

namespace {

// Datagrams one receive() takes at most: a flood (or a stream from another host) cannot keep
// read() busy for longer than this many recvfrom() calls.
constexpr int kMaxDrainedDatagrams = 64;

std::uint32_t rsi_parse_ipv4(const std::string& text, const char* key) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1)
    throw ConfigError("rsi", key, text, "an IPv4 address such as 127.0.0.1");
  return a.s_addr;
}

}  // namespace

void RsiDriverParams::validate() const {
  rsi_parse_ipv4(bind_address, "bind_address");
  if (!robot_address.empty()) rsi_parse_ipv4(robot_address, "robot_address");
  if (port < 0 || port > 65535) throw ConfigError("rsi", "port", std::to_string(port), "0..65535");
  if (dof < 1 || dof > rsi::kMaxAxes)
    throw ConfigError("rsi", "dof", std::to_string(dof), "1..6 (RSI axes A1..A6)");
  if (std::abs(period - 0.004) > 1e-9 && std::abs(period - 0.012) > 1e-9)
    throw ConfigError("rsi", "period", fmt::format("{}", period),
                      "0.004 or 0.012 s (the RSI cycles)");
  if (!(timeout >= period && timeout <= 10.0))
    throw ConfigError("rsi", "timeout", fmt::format("{}", timeout), "[period, 10] s");
  if (!(start_timeout > 0.0 && start_timeout <= 600.0))
    throw ConfigError("rsi", "start_timeout", fmt::format("{}", start_timeout), "(0, 600] s");
  if (!(late_factor >= 1.0 && late_factor <= 10.0))
    throw ConfigError("rsi", "late_factor", fmt::format("{}", late_factor), "[1, 10] periods");
  if (restart_jump_periods < 1 || restart_jump_periods > 1'000'000)
    throw ConfigError("rsi", "restart_jump_periods", std::to_string(restart_jump_periods),
                      "1..1000000 periods");
  if (!(max_start_deviation > 0.0))
    throw ConfigError("rsi", "max_start_deviation", fmt::format("{}", max_start_deviation),
                      "> 0 rad");
}

RsiDriver::RsiDriver(const RsiDriverParams& p) : p_(p) {
  p_.validate();
  robot_ip_ = p_.robot_address.empty() ? 0u : rsi_parse_ipv4(p_.robot_address, "robot_address");
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw std::runtime_error(fmt::format("rsi: socket(): {}", std::strerror(errno)));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(static_cast<std::uint16_t>(p_.port));
  local.sin_addr.s_addr = rsi_parse_ipv4(p_.bind_address, "bind_address");
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(
        fmt::format("rsi: cannot bind UDP {}:{}: {}", p_.bind_address, p_.port, std::strerror(e)));
  }
  socklen_t len = sizeof local;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len);
  local_port_ = ntohs(local.sin_port);
  q_start_.setZero(p_.dof);
  q_last_.setZero(p_.dof);
}

RsiDriver::~RsiDriver() { stop(); }

DriverInfo RsiDriver::info() const {
  // Packets keep coming while IPOC skips forward: up to the timeout that is lost packets.
  return DriverInfo{"rsi", p_.dof, p_.period, Pacing::driver,
                    std::max(p_.timeout, p_.restart_jump_periods * p_.period)};
}

RsiDriver::Receive RsiDriver::receive(int timeout_ms) noexcept {
  const std::int64_t deadline =
      monotonic_now_ns() + static_cast<std::int64_t>(timeout_ms) * 1'000'000;
  queued_ = 0;
  bool got = false;
  int drained = 0;
  while (true) {
    // Take everything queued; keep the newest: answering an older IPOC would be late anyway.
    while (true) {
      if (drained++ == kMaxDrainedDatagrams) return got ? Receive::packet : Receive::error;
      sockaddr_in src{};
      socklen_t sl = sizeof src;
      const ssize_t n = ::recvfrom(fd_, buf_.data(), buf_.size(), MSG_DONTWAIT,
                                   reinterpret_cast<sockaddr*>(&src), &sl);
      if (n < 0) {
        if (errno == EINTR || errno == ECONNREFUSED) continue;  // ICMP of an earlier send
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        return Receive::error;
      }
      if (robot_ip_ != 0 && src.sin_addr.s_addr != robot_ip_) {
        ++counters_.foreign;
        continue;
      }
      if (got) ++queued_;
      got = true;
      len_ = static_cast<std::size_t>(n);
      from_ = src;
      recv_ns_ = monotonic_now_ns();
    }
    if (got) return Receive::packet;
    const std::int64_t remaining = deadline - monotonic_now_ns();
    if (remaining <= 0) return Receive::timeout;
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>((remaining + 999'999) / 1'000'000));
    if (r < 0 && errno != EINTR) return Receive::error;
  }
}

Status RsiDriver::fail(DriverFault f, Status s) noexcept {
  fault_ = f;
  return s;
}

Status RsiDriver::read(DriverMeasurement& m) noexcept {
  answer_pending_ = false;
  if (fd_ < 0) return fail(DriverFault::timeout, Status::fault);
  const Receive r = receive(static_cast<int>(std::ceil(p_.timeout * 1000.0)));
  if (r == Receive::timeout) {
    ++counters_.timeouts;
    return fail(DriverFault::timeout, Status::fault);
  }
  if (r == Receive::error) return fail(DriverFault::protocol_error, Status::fault);
  ++counters_.packets;
  counters_.late_packets += queued_;
  const rsi::ParseError e = rsi::parse_rob(buf_.data(), len_, rob_);
  if (e == rsi::ParseError::bad_number) {
    ++counters_.invalid_values;
    return fail(DriverFault::invalid_value, Status::fault);
  }
  if (e == rsi::ParseError::wrong_axes || e == rsi::ParseError::missing_axes ||
      (e == rsi::ParseError::ok && rob_.axis_count != p_.dof)) {
    ++counters_.wrong_joint_count;
    return fail(DriverFault::protocol_error, Status::fault);
  }
  if (e != rsi::ParseError::ok) {
    ++counters_.malformed;
    return fail(DriverFault::protocol_error, Status::fault);
  }
  const std::int64_t step = std::llround(p_.period * 1000.0);
  bool restarted = false;
  if (rob_.ipoc <= last_ipoc_) {
    if (last_ipoc_ - rob_.ipoc <= p_.restart_jump_periods * step) {
      ++counters_.repeated_ipoc;  // a duplicate or a packet from the past: not answered
      return fail(DriverFault::protocol_error, Status::fault);
    }
    // Far back: the controller restarted its IPOC. Count from this packet on (else every
    // packet would be "repeated" and never answered); the caller sees a stale_stamp episode.
    ++counters_.ipoc_restarts;
    last_ipoc_ = -1;
    last_recv_ns_ = 0;
    restarted = true;
  }
  const std::int64_t advance = rob_.ipoc - last_ipoc_;
  DriverFault f = DriverFault::none;
  // Cycles between the two IPOCs that we did not discard ourselves (queued_) were lost.
  const std::int64_t missing =
      last_ipoc_ >= 0 && advance > step
          ? std::max<std::int64_t>(1, advance / step - 1) - static_cast<std::int64_t>(queued_)
          : 0;
  if (restarted) {
    f = DriverFault::stale_stamp;
  } else if (missing > 0) {
    counters_.skipped_ipoc += static_cast<std::uint64_t>(missing);
    f = DriverFault::lost_packet;
  } else if (queued_ > 0) {
    f = DriverFault::late_packet;
  } else if (last_recv_ns_ != 0 &&
             static_cast<double>(recv_ns_ - last_recv_ns_) > p_.late_factor * p_.period * 1e9) {
    ++counters_.late_packets;
    f = DriverFault::late_packet;
  }
  const double dt = static_cast<double>(last_ipoc_ >= 0 ? advance : step) * 1e-3;
  m.stamp_ns = rob_.ipoc * 1'000'000;
  m.q.resize(p_.dof);
  m.qd.resize(p_.dof);
  for (int k = 0; k < p_.dof; ++k) {
    m.q[k] = rob_.aipos[static_cast<std::size_t>(k)] / rsi::kDegPerRad;
    m.qd[k] = (m.q[k] - q_last_[k]) / dt;
  }
  m.ft_valid = rob_.has_ft;
  if (rob_.has_ft)
    for (int k = 0; k < 3; ++k) {
      m.ft.force[k] = rob_.ft[static_cast<std::size_t>(k)];
      m.ft.torque[k] = rob_.ft[static_cast<std::size_t>(k) + 3];
    }
  m.enabling = rob_.has_enable && rob_.enable;
  m.estop_ok = true;  // the KRC's safety stops the robot itself; RSI does not report the chain
  q_last_ = m.q;
  last_ipoc_ = rob_.ipoc;
  last_recv_ns_ = recv_ns_;
  answer_pending_ = true;
  return f == DriverFault::none ? fail(f, Status::ok) : fail(f, Status::invalid_input);
}

Status RsiDriver::send_answer(const std::array<double, rsi::kMaxAxes>& ak_deg, bool stop) noexcept {
  rsi::SenMessage s;
  s.ipoc = rob_.ipoc;
  s.axis_count = p_.dof;
  s.ak = ak_deg;
  s.stop = stop;
  char out[512];
  const std::size_t n = rsi::format_sen(s, out, sizeof out);
  answer_pending_ = false;
  if (n == 0 || ::sendto(fd_, out, n, 0, reinterpret_cast<const sockaddr*>(&from_), sizeof from_) !=
                    static_cast<ssize_t>(n)) {
    ++counters_.send_errors;
    return fail(DriverFault::lost_packet, Status::fault);
  }
  ++counters_.answers;
  last_latency_ns_ = monotonic_now_ns() - recv_ns_;
  return Status::ok;
}

Status RsiDriver::write(const DriverCommand& c) noexcept {
  fault_ = DriverFault::none;
  if (!answer_pending_ || fd_ < 0) return Status::ok;  // nothing to answer
  std::array<double, rsi::kMaxAxes> ak = last_ak_;
  bool valid = c.q_set.size() == p_.dof;
  for (int k = 0; valid && k < p_.dof; ++k) {
    const double d = (c.q_set[k] - q_start_[k]) * rsi::kDegPerRad;
    if (!std::isfinite(d))
      valid = false;
    else
      ak[static_cast<std::size_t>(k)] = d;
  }
  if (!valid)
    ak = last_ak_;  // hold the last correction rather than send garbage
  else
    last_ak_ = ak;
  const Status s = send_answer(ak, c.stop);
  if (s != Status::ok) return s;
  return valid ? Status::ok : fail(DriverFault::invalid_value, Status::invalid_input);
}

void RsiDriver::start(const JointVec& q_expected) {
  if (fd_ < 0) throw std::runtime_error("rsi: start() after stop()");
  const std::int64_t deadline =
      monotonic_now_ns() + static_cast<std::int64_t>(p_.start_timeout * 1e9);
  while (true) {
    const std::int64_t remaining = deadline - monotonic_now_ns();
    if (remaining <= 0 ||
        receive(static_cast<int>((remaining + 999'999) / 1'000'000)) != Receive::packet)
      throw std::runtime_error(fmt::format(
          "rsi: no <Rob> packet on UDP {}:{} within {} s: is the robot's RSI context running and "
          "its ETHERNET object sending to this address and port?",
          p_.bind_address, local_port_, p_.start_timeout));
    ++counters_.packets;
    const rsi::ParseError e = rsi::parse_rob(buf_.data(), len_, rob_);
    if (e == rsi::ParseError::wrong_axes || e == rsi::ParseError::missing_axes ||
        (e == rsi::ParseError::ok && rob_.axis_count != p_.dof)) {
      ++counters_.wrong_joint_count;
      throw ConfigError(
          "rsi", "AIPos",
          e == rsi::ParseError::ok ? fmt::format("{} axes", rob_.axis_count)
                                   : std::string(rsi::to_string(e)),
          fmt::format("{} axes A1..A{} (the joints of the robot description)", p_.dof, p_.dof));
    }
    if (e == rsi::ParseError::ok) break;
    ++counters_.malformed;  // keep waiting for a good one
  }
  // AK is relative to the set-point where RSI started (ASPos, as AXISCORR corrects it); a
  // controller that does not send ASPos for every axis: the actual pose (AIPos).
  const bool use_aspos = rob_.has_aspos && rob_.aspos_count == p_.dof;
  q_start_.resize(p_.dof);
  for (int k = 0; k < p_.dof; ++k)
    q_start_[k] = (use_aspos ? rob_.aspos : rob_.aipos)[static_cast<std::size_t>(k)] /
                  rsi::kDegPerRad;
  if (!rob_.has_enable)
    fmt::print(stderr,
               "rsi: the first <Rob> has no <Enable> element: hand guiding stays off (the "
               "enabling switch reads released); configure <Enable> in the RSI ETHERNET object "
               "(README \"Running on a real robot\")\n");
  if (q_expected.size() > 0) {
    if (q_expected.size() != p_.dof)
      throw ConfigError("rsi", "q_expected", fmt::format("{} joints", q_expected.size()),
                        fmt::format("{} joints", p_.dof));
    int worst = 0;
    const double dev = (q_start_ - q_expected).cwiseAbs().maxCoeff(&worst);
    if (dev > p_.max_start_deviation)
      throw ConfigError("rsi", "start pose",
                        fmt::format("A{} is {:.4f} rad ({:.2f} deg) from the expected start",
                                    worst + 1, dev, dev * rsi::kDegPerRad),
                        fmt::format("at most {} rad (max_start_deviation): move the robot to the "
                                    "scenario's start pose before starting RSI",
                                    p_.max_start_deviation));
  }
  q_last_ = q_start_;
  last_ipoc_ = rob_.ipoc;
  last_recv_ns_ = recv_ns_;
  last_ak_.fill(0.0);
  answer_pending_ = true;
  send_answer(last_ak_, false);
  started_ = true;
}

void RsiDriver::stop() noexcept {
  if (fd_ < 0) return;
  if (answer_pending_) send_answer(last_ak_, true);  // hold where we are and ask for a stop
  ::close(fd_);
  fd_ = -1;
  started_ = false;
}

}  // namespace tandem::runtime
