#include "tandem/runtime/rsi_fake_controller.hpp"

#include <arpa/inet.h>
#include <linux/sockios.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/core/config.hpp"
#include "tandem/runtime/monotonic_clock.hpp"
#include "tandem/runtime/rsi_protocol.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::runtime {

namespace {

timespec rsi_fake_timespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

/// When the kernel received the last datagram on fd, on CLOCK_MONOTONIC (ns); `fallback` if
/// the stamp is not available. The stamp is CLOCK_REALTIME: shifted by the clocks' offset now.
std::int64_t rsi_fake_arrival_ns(int fd, std::int64_t fallback) noexcept {
  timespec stamp{};
  if (::ioctl(fd, SIOCGSTAMPNS, &stamp) != 0) return fallback;
  timespec rt{}, mono{};
  clock_gettime(CLOCK_REALTIME, &rt);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  const std::int64_t offset = (static_cast<std::int64_t>(rt.tv_sec) - mono.tv_sec) * 1'000'000'000 +
                              (rt.tv_nsec - mono.tv_nsec);
  return static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec - offset;
}

}  // namespace

void RsiFakeControllerParams::validate() const {
  const std::string f = "fake-controller rsi";
  in_addr a{};
  // A test tool: it binds 127.0.0.1 and so talks only to loopback addresses.
  if (inet_pton(AF_INET, sensor_address.c_str(), &a) != 1 || (ntohl(a.s_addr) >> 24) != 127)
    throw ConfigError(f, "sensor_address", sensor_address,
                      "a loopback IPv4 address such as 127.0.0.1 (a test tool)");
  if (sensor_port < 1 || sensor_port > 65535)
    throw ConfigError(f, "port", std::to_string(sensor_port), "1..65535");
  if (std::abs(period - 0.004) > 1e-9 && std::abs(period - 0.012) > 1e-9)
    throw ConfigError(f, "period", fmt::format("{}", period), "0.004 or 0.012 s");
  if (!(latency >= 0.0 && latency <= 1.0))
    throw ConfigError(f, "latency", fmt::format("{}", latency), "[0, 1] s");
  if (!(jitter >= 0.0 && jitter <= 1.0))
    throw ConfigError(f, "jitter", fmt::format("{}", jitter), "[0, 1] s");
  if (!(loss >= 0.0 && loss <= 1.0))
    throw ConfigError(f, "loss", fmt::format("{}", loss), "[0, 1]");
  if (late_limit < 0 || late_limit > 100000)
    throw ConfigError(f, "late_limit", std::to_string(late_limit), "0..100000");
  if (holdon != 0 && holdon != 1) throw ConfigError(f, "holdon", std::to_string(holdon), "0 or 1");
}

RsiFakeController::RsiFakeController(const model::RobotDescription& robot, const JointVec& q_start,
                                     const RsiFakeControllerParams& p)
    : p_(p), robot_(robot), n_(robot.dof()), rng_(p.seed) {
  p_.validate();
  if (n_ < 1 || n_ > rsi::kMaxAxes)
    throw ConfigError(robot.source_file, "joints", std::to_string(n_),
                      "1..6 joints (RSI axes A1..A6)");
  if (q_start.size() != n_)
    throw ConfigError(robot.source_file, "q_start", fmt::format("{} joints", q_start.size()),
                      fmt::format("{} joints", n_));
  lower_ = robot.lower_limits();
  upper_ = robot.upper_limits();
  vmax_ = robot.velocity_limits();
  amax_ = robot.acceleration_limits();
  for (int k = 0; k < n_; ++k) {
    if (!(q_start[k] >= lower_[k] && q_start[k] <= upper_[k]))
      throw ConfigError(robot.source_file, fmt::format("joints[{}] start", k),
                        fmt::format("{} rad", q_start[k]),
                        fmt::format("[{}, {}] rad (its position limits)", lower_[k], upper_[k]));
    if (!(amax_[k] > 0.0))
      amax_[k] = 10.0 * vmax_[k];  // description without one: 0.1 s to full speed
  }
  q_start_ = q_start;
  q_set_ = q_start;
  q_meas_ = q_start;
  q_target_ = q_start;
  q_target_last_ = q_start;
  q_set_last_ = q_start;
  q_fine_ = q_start;
  qd_set_.setZero(n_);
  if (p_.use_mujoco) {
    sim::CellParams cp;
    cp.seed = static_cast<int>(p_.seed % 2147483647u);
    cell_ = std::make_unique<sim::Cell>(robot_, std::nullopt, cp);
    cell_->reset(q_start_);
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("fake-controller: socket(): {}", std::strerror(errno)));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // never reachable from the network
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    ::close(fd_);
    throw std::runtime_error(fmt::format("fake-controller: bind(): {}", std::strerror(errno)));
  }
  sockaddr_in dest{};
  dest.sin_family = AF_INET;
  dest.sin_port = htons(static_cast<std::uint16_t>(p_.sensor_port));
  inet_pton(AF_INET, p_.sensor_address.c_str(), &dest.sin_addr);
  // connect(): send() goes there and only its datagrams are received.
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&dest), sizeof dest) != 0) {
    ::close(fd_);
    throw std::runtime_error(fmt::format("fake-controller: connect(): {}", std::strerror(errno)));
  }
  ipoc_ = 1'000'000;  // the KRC's stamp starts anywhere; not at 0, so a reset is visible
}

namespace {
/// The fine interpolator needs whole drive samples in a cycle and whole physics steps in a
/// sample: otherwise the drive would again see uneven steps, and the cell's clock would drift.
void check_drive_samples(double period, const sim::Cell& cell) {
  const double sample = cell.servo_command_period(), step = cell.physics_dt();
  const auto whole = [](double x) { return std::abs(x - std::round(x)) < 1e-9 * std::max(1.0, x); };
  if (!whole(period / sample) || !whole(sample / step))
    throw ConfigError("RsiFakeController", "cell.servo.command_period", fmt::format("{:g}", sample),
                      fmt::format("a whole fraction of the RSI cycle ({:g} s) and a whole multiple "
                                  "of the physics step ({:g} s)",
                                  period, step));
}

RsiFakeControllerParams without_own_cell(RsiFakeControllerParams p) {
  p.use_mujoco = false;  // the caller's cell replaces it
  return p;
}
}  // namespace

RsiFakeController::RsiFakeController(const model::RobotDescription& robot, const JointVec& q_start,
                                     const RsiFakeControllerParams& p, std::unique_ptr<sim::Cell> cell,
                                     RsiCellHook* hook)
    : RsiFakeController(robot, q_start, without_own_cell(p)) {
  if (!cell) throw std::invalid_argument("fake-controller: no cell");
  check_drive_samples(p_.period, *cell);
  p_.use_mujoco = true;
  cell_ = std::move(cell);
  cell_->reset(q_start_);
  hook_ = hook;
}

RsiFakeController::~RsiFakeController() {
  if (fd_ >= 0) ::close(fd_);
}

void RsiFakeController::stop_motion(const char* reason) noexcept {
  qd_set_.setZero();
  stop_reason_.store(reason);
  stopped_.store(true);
}

bool RsiFakeController::wait_answer(std::int64_t deadline_ns) noexcept {
  char buf[rsi::kMaxDatagram + 1];
  while (true) {
    // Everything already here first (also when the window has passed: stale answers still
    // tell that the sensor side is up), then wait for more until the deadline.
    while (true) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        continue;  // EINTR, or ECONNREFUSED: nobody listened on the sensor port at a send
      }
      rsi::SenMessage s;
      if (rsi::parse_sen(buf, static_cast<std::size_t>(n), s) != rsi::ParseError::ok ||
          s.axis_count != n_) {
        ++counters_.malformed_answers;
        continue;
      }
      if (s.ipoc != ipoc_) {
        connected_ = true;  // the sensor side is up, only late
        ++counters_.stale_answers;
        continue;
      }
      // The right one; late only if it *arrived* after the cycle ended (this process, unlike a
      // real controller, may be descheduled before it reads it).
      if (rsi_fake_arrival_ns(fd_, monotonic_now_ns()) > deadline_ns) {
        connected_ = true;
        ++counters_.stale_answers;
        return false;
      }
      for (int k = 0; k < n_; ++k)
        ak_[static_cast<std::size_t>(k)] = s.ak[static_cast<std::size_t>(k)];
      if (s.stop) stop_motion("stop_requested");
      return true;
    }
    const std::int64_t remaining = deadline_ns - monotonic_now_ns();
    if (remaining <= 0) return false;
    pollfd pfd{fd_, POLLIN, 0};
    const timespec ts = rsi_fake_timespec(remaining);
    ::ppoll(&pfd, 1, &ts, nullptr);  // timeout, data or EINTR: all handled above
  }
}

void RsiFakeController::step_robot() noexcept {
  const double dt = p_.period;
  bool limited = false;
  q_set_last_ = q_set_;
  for (int k = 0; k < n_; ++k) {
    q_target_[k] = q_start_[k] + ak_[static_cast<std::size_t>(k)] / rsi::kDegPerRad;
    // The target's own velocity (a correction that moves every cycle, as a hand-guided or
    // played-back path does): braking is toward it, so a moving target is tracked without lag.
    const double vt = std::clamp((q_target_[k] - q_target_last_[k]) / dt, -vmax_[k], vmax_[k]);
    q_target_last_[k] = q_target_[k];
    const double e = q_target_[k] - q_set_[k];
    // Fastest approach that can still brake at amax to the target's velocity, no faster than
    // vmax, no overshoot.
    const double reach = std::abs(e) / dt;
    const double brake = (e >= 0.0 ? vt : -vt) + std::sqrt(2.0 * amax_[k] * std::abs(e));  // toward e
    const double speed = std::max(0.0, std::min({vmax_[k], brake, reach}));
    const double v_des = std::copysign(speed, e);
    double v = std::clamp(v_des, qd_set_[k] - amax_[k] * dt, qd_set_[k] + amax_[k] * dt);
    double q = q_set_[k] + v * dt;
    if (q < lower_[k] || q > upper_[k]) {
      q = std::clamp(q, lower_[k], upper_[k]);
      v = (q - q_set_[k]) / dt;
    }
    if (speed < reach || v != v_des) limited = true;
    q_set_[k] = q;
    qd_set_[k] = v;
  }
  if (limited) ++counters_.limited;
  if (cell_ && hook_ && !connected_) return;  // the operator's script starts with the program
  if (cell_) {
    // The drive's samples within the cycle, on the ramp to this cycle's set-point.
    const double sample = cell_->servo_command_period();
    const long samples = std::max(1L, std::lround(dt / sample));
    for (long j = 1; j <= samples; ++j) {
      if (hook_) hook_->before_step(*cell_);
      const double f = static_cast<double>(j) / static_cast<double>(samples);
      q_fine_ = q_set_last_ + f * (q_set_ - q_set_last_);
      cell_->command_joint_positions(q_fine_);
      cell_->run_for(dt / static_cast<double>(samples));
    }
    q_meas_ = cell_->read_joint_state().q;
  } else {
    q_meas_ = q_set_;
  }
}

std::uint64_t RsiFakeController::run(double seconds) {
  const std::int64_t period_ns = std::llround(p_.period * 1e9);
  const std::int64_t step_ms = std::llround(p_.period * 1e3);
  const std::int64_t t0 = monotonic_now_ns();
  const std::int64_t end = t0 + static_cast<std::int64_t>(seconds * 1e9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::int64_t next = t0;
  std::uint64_t ran = 0;
  char out[rsi::kMaxDatagram];
  while (!quit_.load() && !stopped_.load() && next < end) {
    // This process is not a real-time controller: when the machine's load made it wake a whole
    // period late, it starts the cycle now (as if that cycle had been skipped) rather than
    // sending a burst, so the answer window stays one full cycle.
    const std::int64_t woke = monotonic_now_ns();
    if (woke > next + period_ns / 2) ++counters_.overruns;
    counters_.max_wake_late =
        std::max(counters_.max_wake_late, 1e-9 * static_cast<double>(woke - next));
    if (woke > next + period_ns) next = woke;
    ++counters_.cycles;
    ++ran;
    ipoc_ += step_ms;
    rsi::RobMessage m;
    m.ipoc = ipoc_;
    m.axis_count = n_;
    m.has_aspos = true;
    m.has_delay = true;
    m.delay = static_cast<int>(std::min<std::uint64_t>(counters_.late_answers, 1u << 30));
    for (int k = 0; k < n_; ++k) {
      m.aipos[static_cast<std::size_t>(k)] = q_meas_[k] * rsi::kDegPerRad;
      m.aspos[static_cast<std::size_t>(k)] = q_set_[k] * rsi::kDegPerRad;
    }
    if (p_.send_extensions) {
      m.has_enable = true;
      m.enable = hook_ && cell_->has_hand() ? cell_->hand()->behaviour().grasping(cell_->time())
                                             : p_.enabling;
      if (cell_) {
        const Wrench& w = cell_->read_ft();
        m.has_ft = true;
        for (std::size_t k = 0; k < 3; ++k) {
          m.ft[k] = w.force[static_cast<int>(k)];
          m.ft[k + 3] = w.torque[static_cast<int>(k)];
        }
      }
    }
    const double delay = p_.latency + (p_.jitter > 0.0 ? p_.jitter * unit(rng_) : 0.0);
    if (delay > 0.0) sleep_until_ns(next + static_cast<std::int64_t>(delay * 1e9));
    if (p_.loss > 0.0 && unit(rng_) < p_.loss) {
      ++counters_.dropped;
    } else {
      const std::size_t len = rsi::format_rob(m, out, sizeof out);
      if (len > 0 && ::send(fd_, out, len, 0) == static_cast<ssize_t>(len)) ++counters_.sent;
    }
    // The answer must be here by the end of this cycle; if this process itself started the
    // cycle late (load), the sensor side still gets half a period from then, so the count
    // measures the sensor side and the link, not us.
    if (wait_answer(std::max(next + period_ns, woke + period_ns / 2))) {
      late_in_row_ = 0;
      ++counters_.answers;
      connected_ = true;
    } else if (!connected_) {
      ++counters_.waiting;  // the sensor side is not up yet: as if RSI had not been started
    } else {
      ++counters_.late_answers;
      ++late_in_row_;
      counters_.max_late_in_row = std::max(counters_.max_late_in_row, late_in_row_);
      if (p_.holdon == 0) {
        ak_.fill(0.0);  // the correction falls back to 0: the target jumps to the start pose
        for (int k = 0; k < n_; ++k)
          if (std::abs(q_start_[k] - q_set_[k]) > vmax_[k] * p_.period) {
            stop_motion("holdon0_jump");
            break;
          }
      }
      if (late_in_row_ > static_cast<std::uint64_t>(p_.late_limit)) stop_motion("late_limit");
    }
    if (stopped_.load()) break;
    step_robot();
    next += period_ns;
    sleep_until_ns(next);
  }
  return ran;
}

}  // namespace tandem::runtime
