// BM_OscillationIndex: the detection index psi of thesis eq. (3.8) for one 6-DOF sample,
// with debouncing (the bounds come precomputed, as from Kinematics::cartesian_bounds).
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "tandem/interaction/fft_instability_index.hpp"
#include "tandem/interaction/inertia_adaptation.hpp"
#include "tandem/interaction/oscillation_index.hpp"
#include "tandem/interaction/vibration_index.hpp"

namespace {

using namespace tandem;

void BM_OscillationIndex(benchmark::State& st) {
  interaction::OscillationIndex index{interaction::OscillationIndexParams{}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<interaction::OscillationIndexInput> inputs(256);
  for (auto& in : inputs) {
    for (int j = 0; j < 6; ++j) {
      in.setpoint_velocity[j] = u(rng);
      in.setpoint_acceleration[j] = 10 * u(rng);
      in.measured_velocity[j] = u(rng);
      in.measured_acceleration[j] = 10 * u(rng);
      in.velocity_bound[j] = 2 + u(rng);
      in.acceleration_bound[j] = 20 + u(rng);
    }
    in.inertia << 1, 1, 1, 0.1, 0.1, 0.1;
    in.damping << 4, 4, 4, 0.4, 0.4, 0.4;
  }
  std::size_t k = 0;
  double psi = 0;
  bool detected = false;
  for (auto _ : st) {
    index.update(inputs[k++ & 255], psi, detected);
    benchmark::DoNotOptimize(psi);
  }
}
BENCHMARK(BM_OscillationIndex);

}  // namespace

namespace {

// BM_AdaptationStep: one control period of Algorithm 1 (tank storage, forgetting, and an
// adaptation decision every 4.5 ms), detections on one period in three.
void BM_AdaptationStep(benchmark::State& st) {
  tandem::interaction::InertiaAdaptation a{tandem::interaction::InertiaAdaptationParams{}};
  tandem::interaction::InertiaAdaptationOutput out;
  tandem::Vec6 v;
  v << 0.3, -0.2, 0.1, 0.5, 0.0, -0.1;
  long k = 0;
  for (auto _ : st) {
    a.update((k++ % 3 == 0) ? 0.5 : 0.05, v, 0.001, out);
    benchmark::DoNotOptimize(out.inertia.data());
  }
}
BENCHMARK(BM_AdaptationStep);

}  // namespace

namespace {

// The baselines of thesis sec. 3.5.3 for one sample, as table 3.6 times them: one DOF (the
// thesis ran them on one DOF only) and six DOFs (like-for-like with BM_OscillationIndex).
// BM_VibrationIndexBaseline: ref. [18], extrema over a 0.5 s window (500 samples).
// BM_FftIndexBaseline: ref. [26], a 256-point FFT of the force window.
template <class Index, class Params>
void run_baseline(benchmark::State& st) {
  Params p;
  p.channels = static_cast<int>(st.range(0));
  Index index(p);
  tandem::Vec6 a, b;
  // A noisy 11 Hz oscillation so the extremum search and the FFT do their real work.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<tandem::Vec6> inputs(1024);
  for (std::size_t k = 0; k < inputs.size(); ++k)
    for (int j = 0; j < 6; ++j) inputs[k][j] = 0.05 * std::sin(0.069 * static_cast<double>(k) + j) + noise(rng);
  for (std::size_t k = 0; k < 600; ++k) index.update(inputs[k], a, b);  // full windows
  std::size_t k = 0;
  for (auto _ : st) {
    index.update(inputs[k++ & 1023], a, b);
    benchmark::DoNotOptimize(a.data());
  }
}
void BM_VibrationIndexBaseline(benchmark::State& st) {
  run_baseline<tandem::interaction::VibrationIndex, tandem::interaction::VibrationIndexParams>(st);
}
void BM_FftIndexBaseline(benchmark::State& st) {
  run_baseline<tandem::interaction::FftInstabilityIndex, tandem::interaction::FftIndexParams>(st);
}
BENCHMARK(BM_VibrationIndexBaseline)->Arg(1)->Arg(6);
BENCHMARK(BM_FftIndexBaseline)->Arg(1)->Arg(6);

}  // namespace
