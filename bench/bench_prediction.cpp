// BM_PredictionFrame: one 30 Hz tracker frame through the intention predictor (thesis Alg. 2):
// Savitzky–Golay segmentation, S-ANN features and RLS-PAA adaptation, and — on the frame that
// decides — the S-ANN prediction and the minimum-jerk t_f fit. The timed frame is the deciding
// one (the most expensive); BM_PredictionFrameAverage is the mean over a whole movement.
// BM_PredictionFrameGoingHome is a deciding frame that also fits the way to the learnt home (the
// home rule: a move back home, which the thesis's rule would take for another object).
// BM_PredictionFrameAtRest is the first frame after a movement has stopped, which applies
// steps_per_frame (4) of the movement's deferred RLS-PAA steps (adaptation.between_movements).
#include <vector>

#include <benchmark/benchmark.h>

#include "tandem/prediction/intention_predictor.hpp"

namespace {

using namespace tandem;
using namespace tandem::prediction;

std::vector<TrackerFrame> movement(const RobotTrajectory& robot) {
  std::vector<TrackerFrame> f;
  const Vec3 home(1.05, 0.25, 0.05);
  const double t0 = 1.0, T = 1.1;
  const Vec3 xf = robot.position(t0 + T);
  for (double t = 0.0; t < t0 + T + 0.5; t += 1.0 / 30.0)
    f.push_back({t, minimum_jerk_position(home, xf, t0, t0 + T, t), true});
  return f;
}

SannModel model() {
  SannModel m;
  m.mlp = Mlp({9, 64, 30}, 5);  // the default size; weights do not change the cost
  return m;
}

/// The first frame index at which `when(out)` holds, replaying `frames` once.
template <class When>
std::size_t first_frame(IntentionPredictor& pred, const std::vector<TrackerFrame>& frames,
                        When when) {
  PredictionOutput out;
  std::size_t at = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    pred.update(frames[i], out);
    if (when(out) && at == 0) at = i;
  }
  return at;
}

/// Times frame `at` of `frames`: every iteration forgets everything (stream and adaptation),
/// replays the frames before it untimed, then times that one. Returns the timed frame's output
/// and the adaptation steps it applied.
PredictionOutput time_frame(benchmark::State& st, IntentionPredictor& pred,
                            const std::vector<TrackerFrame>& frames, std::size_t at, long& steps) {
  PredictionOutput out;
  double shift = 0.0;  // stamps keep increasing across iterations
  for (auto _ : st) {
    st.PauseTiming();
    pred.reset();
    pred.reset_adaptation();
    shift += 100.0;
    for (std::size_t i = 0; i < at; ++i) {
      TrackerFrame f = frames[i];
      f.stamp += shift;
      pred.update(f, out);
    }
    TrackerFrame f = frames[at];
    f.stamp += shift;
    const long before = pred.adaptations();
    st.ResumeTiming();
    pred.update(f, out);
    benchmark::DoNotOptimize(out.rms);
    st.PauseTiming();
    steps = pred.adaptations() - before;
    st.ResumeTiming();
  }
  return out;
}

void BM_PredictionFrame(benchmark::State& st) {
  const EllipsePath robot(EllipsePathParams{});
  const SannModel m = model();
  IntentionPredictor pred(IntentionParams{}, robot, &m);
  const auto frames = movement(robot);
  const std::size_t at = first_frame(pred, frames, [](const auto& o) { return o.decided; });
  long steps = 0;
  if (!time_frame(st, pred, frames, at, steps).decided)
    st.SkipWithError("the timed frame did not decide");
}
BENCHMARK(BM_PredictionFrame);

void BM_PredictionFrameGoingHome(benchmark::State& st) {
  const EllipsePath robot(EllipsePathParams{});
  const SannModel m = model();
  IntentionPredictor pred(IntentionParams{}, robot, &m);
  // Home, an object 0.6 m away and back, three times: home is known by the last move back.
  const Vec3 home(1.05, 0.25, 0.05), object(0.95, -0.35, 0.08);
  std::vector<TrackerFrame> frames;
  Vec3 from = home;
  double t = 0.0, t0 = 1.0;
  for (const Vec3& to : {object, home, object, home, object, home}) {
    for (; t < t0 + 2.0; t += 1.0 / 30.0)
      frames.push_back({t, minimum_jerk_position(from, to, t0, t0 + 1.0, t), true});
    from = to;
    t0 += 2.0;
  }
  const std::size_t at =
      first_frame(pred, frames, [](const auto& o) { return o.decided && o.home_rms > 0.0; });
  long steps = 0;
  const PredictionOutput out = time_frame(st, pred, frames, at, steps);
  if (!out.decided || out.home_rms <= 0.0) st.SkipWithError("the timed frame did not fit home");
}
BENCHMARK(BM_PredictionFrameGoingHome)->Iterations(3000);

void BM_PredictionFrameAtRest(benchmark::State& st) {
  const EllipsePath robot(EllipsePathParams{});
  const SannModel m = model();
  IntentionPredictor pred(IntentionParams{}, robot, &m);
  const auto frames = movement(robot);
  const std::size_t at = first_frame(pred, frames, [](const auto& o) { return o.stopped; }) + 1;
  if (at >= frames.size()) {
    st.SkipWithError("the movement did not stop before the last frame");
    return;
  }
  long steps = 0;
  time_frame(st, pred, frames, at, steps);
  if (steps != IntentionParams{}.adaptation.steps_per_frame)
    st.SkipWithError("the timed frame did not apply steps_per_frame deferred steps");
}
BENCHMARK(BM_PredictionFrameAtRest);

void BM_PredictionFrameAverage(benchmark::State& st) {
  const EllipsePath robot(EllipsePathParams{});
  const SannModel m = model();
  IntentionPredictor pred(IntentionParams{}, robot, &m);
  const auto frames = movement(robot);
  PredictionOutput out;
  std::size_t i = 0;
  double shift = 0.0;
  for (auto _ : st) {
    TrackerFrame f = frames[i];
    f.stamp += shift;
    pred.update(f, out);
    benchmark::DoNotOptimize(out.rms);
    if (++i == frames.size()) {
      i = 0;
      shift += 100.0;  // a long gap: the predictor restarts, as after losing the hand
    }
  }
}
BENCHMARK(BM_PredictionFrameAverage);

}  // namespace
