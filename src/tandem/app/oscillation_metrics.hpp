#pragma once
/// Offline measures of a guided motion for the ch. 3 experiments: high-frequency oscillation
/// episodes of a velocity signal (onset, end, frequency, growth) and velocity zero crossings
/// (the smoothness measure of thesis sec. 3.5.1).

#include <vector>

namespace tandem::app {

struct OscillationEpisode {
  double onset = 0;           ///< s: the high-frequency envelope first exceeds the level
  double end = 0;             ///< s: it has stayed below half the level for `quiet_time`
  double frequency_hz = 0;    ///< at onset: zero crossings of the high-passed signal, first 0.3 s
  double peak_envelope = 0;   ///< m/s: largest RMS envelope in the episode
  double growth = 0;          ///< envelope 0.3 s after onset / envelope at onset (> 1: growing)
  bool ended = true;          ///< false: still oscillating when the signal ends
};

struct OscillationMetricsParams {
  double cutoff_hz = 5.0;      ///< content above it is oscillation (the baseline's 5 Hz crossover)
  double level = 0.02;         ///< m/s: RMS of the high-passed velocity that counts as oscillating
  double envelope_window = 0.1;  ///< s
  double quiet_time = 0.2;     ///< s below level/2 that ends an episode
};

/// v minus its centred moving average over 1/cutoff_hz s: a linear-phase FIR high-pass (the
/// average removes everything slow and has its first zero at cutoff_hz, so content at and
/// above the cutoff passes).
std::vector<double> high_pass(const std::vector<double>& v, double dt, double cutoff_hz);
/// Centred moving RMS over `window` s.
std::vector<double> moving_rms(const std::vector<double>& v, double dt, double window);
/// Episodes of a uniformly sampled velocity (period dt).
std::vector<OscillationEpisode> oscillation_episodes(const std::vector<double>& v, double dt,
                                                     const OscillationMetricsParams& p = {});
/// Sign changes of v with hysteresis: a crossing counts when v goes from below −band to above
/// +band or back (band in the unit of v; rejects noise around zero).
int zero_crossings(const std::vector<double>& v, double band);

}  // namespace tandem::app
