#include "tandem/motion/joint_playback.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace tandem::motion {

namespace {
constexpr char kOrigin[] = "JointPlayback";
/// Largest ratio of the stretch factors of neighbouring segments.
constexpr double kMaxStretchStep = 1.02;
/// Stretch a little beyond the measured ratio: the neighbours react to each stretch.
constexpr double kStretchOvershoot = 1.01;
}  // namespace

JointPlayback::JointPlayback(const TaughtPath& path, const model::RobotDescription& robot,
                             const PlaybackParams& p) {
  validate_params(p, "PlaybackParams");
  if (path.empty()) throw ConfigError(kOrigin, "path", "(empty)", "at least one taught sample");
  dof_ = robot.dof();
  if (path.dof() != dof_)
    throw ConfigError(kOrigin, "path.dof", std::to_string(path.dof()),
                      fmt::format("the robot's {} joints ({})", dof_, robot.name));
  lower_ = robot.lower_limits();
  upper_ = robot.upper_limits();
  v_lim_ = robot.velocity_limits();
  a_lim_ = robot.acceleration_limits();
  for (int i = 0; i < dof_; ++i) {
    if (!(v_lim_[i] > 0.0) || !(a_lim_[i] > 0.0) || !std::isfinite(v_lim_[i]) ||
        !std::isfinite(a_lim_[i]))
      throw ConfigError(kOrigin, fmt::format("{}.joints[{}].limits", robot.name, i),
                        fmt::format("velocity {}, acceleration {}", v_lim_[i], a_lim_[i]),
                        "positive finite velocity and acceleration limits");
  }
  v_max_ = p.limit_margin * v_lim_;
  a_max_ = p.limit_margin * a_lim_;

  // --- Knots: thin to knot_spacing; interior knots average a centred window of samples.
  const auto& s = path.samples();
  const std::size_t n = s.size();
  std::vector<std::size_t> idx{0};
  for (std::size_t j = 1; j + 1 < n; ++j)
    if (s[j].t - s[idx.back()].t >= p.knot_spacing * (1.0 - 1e-9))
      idx.push_back(j);  // 1 kHz stamps are not exact
  if (n > 1) {
    // The last sample is always a knot; drop a previous knot that would make a sliver segment.
    if (idx.size() > 1 && s[n - 1].t - s[idx.back()].t < 0.5 * p.knot_spacing) idx.pop_back();
    idx.push_back(n - 1);
  }
  const double half = 0.5 * p.knot_spacing;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t j = idx[k];
    JointVec q = s[j].q;
    if (k > 0 && k + 1 < idx.size()) {
      std::size_t w = 0;  // half-width in samples, equal on both sides
      while (j > w && j + w + 1 < n && s[j].t - s[j - w - 1].t <= half &&
             s[j + w + 1].t - s[j].t <= half)
        ++w;
      if (w >= 2) {
        // Least-squares quadratic in (t - t_j) over the window, evaluated at t_j: averages the
        // noise without the curvature bias of a plain mean (q̈ w²/24, 1.7 mm at the 2 m reach
        // for a path taught with q̈ = 50 rad/s²). Weights e1' (A'A)^-1 A', shared by all joints.
        Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
        for (std::size_t m = j - w; m <= j + w; ++m) {
          const double dt = s[m].t - s[j].t;
          const Eigen::Vector3d a(1.0, dt, dt * dt);
          AtA += a * a.transpose();
        }
        const Eigen::Vector3d g = AtA.ldlt().solve(Eigen::Vector3d::UnitX());
        JointVec lo = s[j].q, hi = s[j].q;
        q.setZero();
        for (std::size_t m = j - w; m <= j + w; ++m) {
          const double dt = s[m].t - s[j].t;
          q += (g[0] + g[1] * dt + g[2] * dt * dt) * s[m].q;
          lo = lo.cwiseMin(s[m].q);
          hi = hi.cwiseMax(s[m].q);
        }
        // Stay within the window's samples, so that a knot leaves the position limits only
        // if a recorded sample did.
        q = q.cwiseMax(lo).cwiseMin(hi);
      }
    }
    for (int i = 0; i < dof_; ++i) {
      // The path is input (taught, or loaded from a file): a knot beyond a limit is bad input,
      // reported against the file and line it came from when there is one.
      if (q[i] < lower_[i] || q[i] > upper_[i])
        throw ConfigError(
            path.source().empty() ? std::string(kOrigin) : path.source(),
            fmt::format("q{} ({}) at t = {:.6g} s", i + 1,
                        robot.joints[static_cast<std::size_t>(i)].name, s[j].t),
            fmt::format("{:.6g} rad", q[i]),
            fmt::format("a position within the joint's limits [{:.6g}, {:.6g}] rad ({})",
                        lower_[i], upper_[i], robot.name),
            path.source_line(j));
    }
    knot_q_.push_back(q);
    knot_tau_.push_back(s[j].t);
  }

  // --- Tool flag: only its changes are kept.
  tool_start_ = s.front().tool_on;
  for (std::size_t j = 1; j < n; ++j) {
    if (s[j].tool_on != s[j - 1].tool_on) {
      switch_tau_.push_back(s[j].t);
      switch_on_.push_back(s[j].tool_on ? 1 : 0);
    }
  }

  // --- Retiming.
  const std::size_t nk = knot_q_.size();
  knot_t_.assign(nk, 0.0);
  if (nk == 1) {
    seg_.clear();
    return;
  }
  // Segment k lasts c_k times its taught duration. Stretch where the limits are exceeded, then
  // smooth c so that neighbours differ by at most kMaxStretchStep: the playback is then close
  // to a smooth re-parametrisation of the taught spline, which keeps the geometric path (a jump
  // in c would bend the spline between knots) and keeps the acceleration the changing speed
  // itself causes (q' * d²tau/dt²) small.
  std::vector<double> c(nk - 1, 1.0 / p.speed_scale), h(nk - 1), r;
  const auto durations = [&]() {
    for (std::size_t k = 0; k + 1 < nk; ++k) h[k] = c[k] * (knot_tau_[k + 1] - knot_tau_[k]);
  };
  double vr = 0.0, ar = 0.0;
  iterations_ = 0;
  for (;;) {
    durations();
    solve_spline(h);
    segment_ratios(h, r, vr, ar);
    const double worst = *std::max_element(r.begin(), r.end());
    if (worst <= 1.0) break;
    if (iterations_ == kMaxRetimeIterations) {
      // Uniform scaling: velocity / s, acceleration / s², shape unchanged. The tiny extra
      // factor keeps rounding from leaving a ratio a hair above 1.
      for (double& ck : c) ck *= worst * (1.0 + 1e-9);
      ++iterations_;
      durations();
      solve_spline(h);
      segment_ratios(h, r, vr, ar);
      break;
    }
    for (std::size_t k = 0; k < c.size(); ++k)
      if (r[k] > 1.0) c[k] *= r[k] * kStretchOvershoot;
    for (std::size_t k = 1; k < c.size(); ++k) c[k] = std::max(c[k], c[k - 1] / kMaxStretchStep);
    for (std::size_t k = c.size() - 1; k-- > 0;) c[k] = std::max(c[k], c[k + 1] / kMaxStretchStep);
    ++iterations_;
  }
  for (std::size_t k = 0; k + 1 < nk; ++k) knot_t_[k + 1] = knot_t_[k] + h[k];
  max_velocity_ratio_ = vr;
  max_acceleration_ratio_ = ar;
}

void JointPlayback::solve_spline(const std::vector<double>& h) {
  // Clamped cubic spline in the knot moments M (second derivatives), Thomas algorithm; the
  // matrix is shared by all joints, so each row's right-hand side is a JointVec.
  const std::size_t nk = knot_q_.size();
  std::vector<double> cp(nk);
  std::vector<JointVec> rp(nk);
  const auto slope = [&](std::size_t k) -> JointVec {
    return (knot_q_[k + 1] - knot_q_[k]) / h[k];
  };
  for (std::size_t i = 0; i < nk; ++i) {
    double lo = 0.0, di = 0.0, up = 0.0;
    JointVec rhs(dof_);
    if (i == 0) {
      di = 2.0 * h[0];
      up = h[0];
      rhs = 6.0 * slope(0);  // end slope 0
    } else if (i + 1 == nk) {
      lo = h[i - 1];
      di = 2.0 * h[i - 1];
      rhs = -6.0 * slope(i - 1);
    } else {
      lo = h[i - 1];
      di = 2.0 * (h[i - 1] + h[i]);
      up = h[i];
      rhs = 6.0 * (slope(i) - slope(i - 1));
    }
    if (i == 0) {
      cp[i] = up / di;
      rp[i] = rhs / di;
    } else {
      const double m = di - lo * cp[i - 1];
      cp[i] = up / m;
      rp[i] = (rhs - lo * rp[i - 1]) / m;
    }
  }
  std::vector<JointVec> M(nk);
  M[nk - 1] = rp[nk - 1];
  for (std::size_t i = nk - 1; i-- > 0;) M[i] = rp[i] - cp[i] * M[i + 1];

  seg_.resize(nk - 1);
  for (std::size_t k = 0; k + 1 < nk; ++k) {
    Segment& g = seg_[k];
    g.a = knot_q_[k];
    g.b = slope(k) - h[k] * (2.0 * M[k] + M[k + 1]) / 6.0;
    g.c = 0.5 * M[k];
    g.d = (M[k + 1] - M[k]) / (6.0 * h[k]);
  }
}

void JointPlayback::segment_ratios(const std::vector<double>& h, std::vector<double>& r,
                                   double& vel_ratio, double& acc_ratio) const {
  r.assign(seg_.size(), 0.0);
  vel_ratio = acc_ratio = 0.0;
  for (std::size_t k = 0; k < seg_.size(); ++k) {
    const Segment& g = seg_[k];
    const double hk = h[k];
    for (int i = 0; i < dof_; ++i) {
      const double b = g.b[i], c = g.c[i], d = g.d[i];
      double v = std::max(std::abs(b), std::abs(b + 2.0 * c * hk + 3.0 * d * hk * hk));
      if (d != 0.0) {
        const double s = -c / (3.0 * d);  // where q̈ = 0: the vertex of q̇
        if (s > 0.0 && s < hk) v = std::max(v, std::abs(b + 2.0 * c * s + 3.0 * d * s * s));
      }
      const double a = std::max(std::abs(2.0 * c), std::abs(2.0 * c + 6.0 * d * hk));
      r[k] = std::max({r[k], v / v_max_[i], std::sqrt(a / a_max_[i])});
      vel_ratio = std::max(vel_ratio, v / v_lim_[i]);
      acc_ratio = std::max(acc_ratio, a / a_lim_[i]);
    }
  }
}

std::size_t JointPlayback::segment_at(double t) const noexcept {
  // Last knot at or before t, as a segment index in [0, segments − 1].
  const auto it = std::upper_bound(knot_t_.begin(), knot_t_.end(), t);
  const std::size_t k =
      it == knot_t_.begin() ? 0 : static_cast<std::size_t>(it - knot_t_.begin()) - 1;
  return std::min(k, seg_.size() - 1);
}

double JointPlayback::taught_time(double t) const noexcept {
  if (!(t > 0.0) || seg_.empty()) return knot_tau_.front();  // also NaN
  if (t >= knot_t_.back()) return knot_tau_.back();
  const std::size_t k = segment_at(t);
  const double u = (t - knot_t_[k]) / (knot_t_[k + 1] - knot_t_[k]);
  return knot_tau_[k] + u * (knot_tau_[k + 1] - knot_tau_[k]);
}

Status JointPlayback::sample(double t, JointVec& q, JointVec& qd, JointVec& qdd,
                             bool& tool_on) const noexcept {
  q.resize(dof_);
  qd.setZero(dof_);
  qdd.setZero(dof_);
  if (!std::isfinite(t)) {
    q = knot_q_.front();
    tool_on = false;
    return Status::invalid_input;
  }
  Status st = Status::ok;
  const double T = duration();
  if (t < 0.0 || t > T) {
    st = Status::limited;
    t = std::clamp(t, 0.0, T);
  }
  if (seg_.empty()) {
    q = knot_q_.front();
  } else {
    const std::size_t k = segment_at(t);
    const Segment& g = seg_[k];
    const double s = t - knot_t_[k];
    q = g.a + s * (g.b + s * (g.c + s * g.d));
    qd = g.b + s * (2.0 * g.c + 3.0 * s * g.d);
    qdd = 2.0 * g.c + 6.0 * s * g.d;
    for (int i = 0; i < dof_; ++i) {
      if (q[i] < lower_[i] || q[i] > upper_[i]) {
        q[i] = std::clamp(q[i], lower_[i], upper_[i]);
        st = Status::limited;
      }
    }
  }
  const double tau = taught_time(t);
  const auto it = std::upper_bound(switch_tau_.begin(), switch_tau_.end(), tau);
  tool_on = it == switch_tau_.begin()
                ? tool_start_
                : switch_on_[static_cast<std::size_t>(it - switch_tau_.begin()) - 1] != 0;
  return st;
}

}  // namespace tandem::motion
