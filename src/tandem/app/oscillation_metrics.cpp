#include "tandem/app/oscillation_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::app {

namespace {
int half_width(double window, double dt) { return std::max(1, static_cast<int>(std::lround(0.5 * window / dt))); }
}  // namespace

std::vector<double> high_pass(const std::vector<double>& v, double dt, double cutoff_hz) {
  const int n = static_cast<int>(v.size()), h = half_width(1.0 / cutoff_hz, dt);
  std::vector<double> prefix(v.size() + 1, 0.0), out(v.size(), 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + v[i];
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - h), b = std::min(n, i + h + 1);
    out[i] = v[i] - (prefix[b] - prefix[a]) / (b - a);
  }
  return out;
}

std::vector<double> moving_rms(const std::vector<double>& v, double dt, double window) {
  const int n = static_cast<int>(v.size()), h = half_width(window, dt);
  std::vector<double> prefix(v.size() + 1, 0.0), out(v.size(), 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + v[i] * v[i];
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - h), b = std::min(n, i + h + 1);
    out[i] = std::sqrt(std::max(0.0, prefix[b] - prefix[a]) / (b - a));
  }
  return out;
}

std::vector<OscillationEpisode> oscillation_episodes(const std::vector<double>& v, double dt,
                                                     const OscillationMetricsParams& p) {
  const std::vector<double> hp = high_pass(v, dt, p.cutoff_hz);
  const std::vector<double> env = moving_rms(hp, dt, p.envelope_window);
  const int n = static_cast<int>(v.size());
  const int quiet = std::max(1, static_cast<int>(std::lround(p.quiet_time / dt)));
  const int after = std::max(1, static_cast<int>(std::lround(0.3 / dt)));
  std::vector<OscillationEpisode> out;
  int i = 0;
  while (i < n) {
    if (env[i] <= p.level) {
      ++i;
      continue;
    }
    OscillationEpisode e;
    const int start = i;
    e.onset = start * dt;
    int below = 0, last_loud = i;
    for (; i < n; ++i) {
      e.peak_envelope = std::max(e.peak_envelope, env[i]);
      if (env[i] < 0.5 * p.level) {
        if (++below >= quiet) break;
      } else {
        below = 0;
        last_loud = i;
      }
    }
    e.ended = i < n;
    e.end = (last_loud + 1) * dt;
    e.growth = env[std::min(n - 1, start + after)] / std::max(env[start], 1e-12);
    // Frequency at onset (the first 0.3 s): later, saturation can change it.
    const int stop = std::min({last_loud, start + static_cast<int>(std::lround(0.3 / dt)), n - 1});
    int crossings = 0;
    for (int k = start + 1; k <= stop; ++k)
      if ((hp[k - 1] < 0.0) != (hp[k] < 0.0)) ++crossings;
    const double span = (stop - start + 1) * dt;
    e.frequency_hz = span > 0 ? 0.5 * crossings / span : 0.0;
    out.push_back(e);
    ++i;
  }
  return out;
}

int zero_crossings(const std::vector<double>& v, double band) {
  int count = 0, side = 0;  // -1 below -band, +1 above +band
  for (double x : v) {
    const int s = x > band ? 1 : (x < -band ? -1 : 0);
    if (s != 0) {
      if (side != 0 && s != side) ++count;
      side = s;
    }
  }
  return count;
}

}  // namespace tandem::app
