#include "tandem/prediction/intention_predictor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::prediction {
namespace {

constexpr double kDt = 1.0 / 30.0;

/// A stream: rest at `home`, then a minimum-jerk reach starting at t0 that ends at `target(tf)`.
struct Stream {
  std::vector<TrackerFrame> frames;
};
template <class Target>
Stream reach(const Vec3& home, double t0, double T, Target target, double noise = 0.0,
             std::uint32_t seed = 1) {
  Stream s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise > 0 ? noise : 1.0);
  const Vec3 xf = target(t0 + T);
  for (double t = 0.0; t < t0 + T + 1.0; t += kDt) {
    Vec3 x = minimum_jerk_position(home, xf, t0, t0 + T, t);
    if (noise > 0) x += Vec3(n(rng), n(rng), n(rng));
    s.frames.push_back({t, x, true});
  }
  return s;
}

struct Decisions {
  std::vector<PredictionOutput> decisions;
  long movements = 0;
};
Decisions run(IntentionPredictor& pred, const Stream& s) {
  Decisions r;
  PredictionOutput out;
  for (const auto& f : s.frames) {
    pred.update(f, out);
    if (out.decided) r.decisions.push_back(out);
  }
  r.movements = out.movement;
  return r;
}

IntentionParams no_network() {
  IntentionParams p;
  p.predicted_points = 0;
  return p;
}

TEST(IntentionPredictor, ReachForTheMovingRobotIsRecognised) {
  EllipsePath robot(EllipsePathParams{});
  IntentionPredictor pred(no_network(), robot, nullptr);
  const Decisions r = run(pred, reach(
                                    Vec3(1.05, 0.25, 0.05), 2.0, 1.1,
                                    [&](double t) { return robot.position(t); }, 0.002));
  ASSERT_EQ(r.decisions.size(), 1u);
  const auto& d = r.decisions[0];
  EXPECT_EQ(d.intention, Intention::approaching_robot) << "rms " << d.rms;
  // The fit starts where the speed crossed the threshold, with the hand already moving while
  // eq. 5.5 assumes rest there: a few cm of error and an early t_f, still far below 0.10 m.
  EXPECT_LT(d.rms, 0.05);
  EXPECT_NEAR(d.final_time, 3.1, 0.2);
  EXPECT_EQ(d.observed, 20);
  // Decided 19 samples after the delay-compensated onset, which is where the true speed
  // crosses 0.2 m/s (30 τ²(1 − τ)² D/T = 0.2 at τ ≈ 0.1, some 0.1 s after the true onset).
  EXPECT_NEAR(d.decision_time - d.onset_time, 19 * kDt, 1e-9);
  EXPECT_GT(d.onset_time, 2.0);
  EXPECT_LT(d.onset_time, 2.0 + 0.2);
}

TEST(IntentionPredictor, ReachForAnotherObjectIsNotTakenForTheRobot) {
  EllipsePath robot(EllipsePathParams{});
  IntentionPredictor pred(no_network(), robot, nullptr);
  const Vec3 box(0.85, -0.45, 0.10);  // 0.4 m to the side of the robot's path
  const Decisions r =
      run(pred, reach(
                    Vec3(1.05, 0.25, 0.05), 2.0, 0.9, [&](double) { return box; }, 0.002));
  ASSERT_EQ(r.decisions.size(), 1u);
  EXPECT_EQ(r.decisions[0].intention, Intention::other_object)
      << "rms " << r.decisions[0].rms << " receding " << r.decisions[0].receding;
  // Retracting away from the robot: large error, ignored.
  IntentionPredictor pred2(no_network(), robot, nullptr);
  const Decisions away = run(pred2, reach(
                                        Vec3(0.9, 0.1, 0.1), 2.0, 0.8,
                                        [&](double) { return Vec3(1.5, 0.9, 0.3); }, 0.002));
  ASSERT_EQ(away.decisions.size(), 1u);
  EXPECT_EQ(away.decisions[0].intention, Intention::ignore) << "rms " << away.decisions[0].rms;
}

TEST(IntentionPredictor, DecisionTimeAfterDetectedAndTrueOnsetDifferByTheDetectionDelay) {
  // Noise-free minimum-jerk reach over distance L in T from t0: speed
  // L/T · 30 τ²(1 − τ)². The detected onset is where this crosses start_speed (bisection here,
  // independent of the filter); the decision comes observed − 1 samples after it, so the two
  // decision times differ by exactly that detection delay (within one sample of filter bias).
  EllipsePath robot(EllipsePathParams{});
  const Vec3 home(1.05, 0.25, 0.05);
  const double t0 = 2.0, T = 1.1;
  const Stream s = reach(home, t0, T, [&](double t) { return robot.position(t); });
  const double L = (robot.position(t0 + T) - home).norm();
  const double v_start = IntentionParams{}.segmentation.start_speed;
  double lo = 0.0, hi = 0.5;
  for (int i = 0; i < 60; ++i) {
    const double tau = 0.5 * (lo + hi);
    (L / T * 30 * tau * tau * (1 - tau) * (1 - tau) > v_start ? hi : lo) = tau;
  }
  const double t_cross = t0 + lo * T;
  for (const int obs : {20, 12}) {
    IntentionParams p = no_network();
    p.observed_points = obs;
    IntentionPredictor pred(p, robot, nullptr);
    const Decisions r = run(pred, s);
    ASSERT_EQ(r.decisions.size(), 1u);
    const auto& d = r.decisions[0];
    const double after_true = d.decision_time - t0;
    const double after_detected = d.decision_time - d.detected_onset_time;
    EXPECT_NEAR(after_detected, (obs - 1) * kDt, 1e-9);
    // The first sample at or after the crossing, give or take one sample of SG bias.
    EXPECT_NEAR(after_true - after_detected, t_cross - t0, 1.01 * kDt) << obs;
    EXPECT_GT(after_true - after_detected, 0.05);           // a real delay, not zero
    EXPECT_DOUBLE_EQ(d.detected_onset_time, d.onset_time);  // no backtracking by default
  }
  // With backtracking the fit starts earlier, the detected onset stays where it was.
  IntentionParams p = no_network();
  p.segmentation.max_backtrack = 6;
  IntentionPredictor pred(p, robot, nullptr);
  const Decisions r = run(pred, s);
  ASSERT_EQ(r.decisions.size(), 1u);
  EXPECT_LT(r.decisions[0].onset_time, r.decisions[0].detected_onset_time - 0.5 * kDt);
  EXPECT_NEAR(r.decisions[0].detected_onset_time - t0, t_cross - t0, 1.01 * kDt);
}

TEST(IntentionPredictor, RecedingRuleIgnoresMovementsAwayFromTheRobotOnly) {
  // A fixed end-effector (so the distances are plain geometry) and reaches whose RMS falls in
  // the "other object" band: one leaving the tool, one passing by, one coming closer without
  // reaching it, and one receding from the robot that did not start at the tool (an object
  // farther away than the start: must stay "other object").
  const Vec3 ee(0.55, 0.0, 0.30);
  SampledTrajectory robot({0.0, 100.0}, {ee, ee});
  struct Case {
    Vec3 from, to;
    bool away;
  };
  const Case cases[] = {{Vec3(0.60, 0.05, 0.25), Vec3(0.95, 0.30, 0.10), true},
                        {Vec3(0.85, -0.30, 0.30), Vec3(0.85, 0.30, 0.30), false},
                        {Vec3(1.05, 0.25, 0.05), Vec3(0.80, -0.20, 0.20), false},
                        {Vec3(0.80, -0.15, 0.25), Vec3(1.15, 0.20, 0.10), false}};
  for (const auto& c : cases) {
    const Stream s = reach(c.from, 2.0, 0.9, [&](double) { return c.to; });
    IntentionParams off = no_network();
    off.receding_rule = false;
    IntentionPredictor p_off(off, robot, nullptr), p_on(no_network(), robot, nullptr);
    const Decisions a = run(p_off, s), b = run(p_on, s);
    ASSERT_EQ(a.decisions.size(), 1u);
    ASSERT_EQ(b.decisions.size(), 1u);
    const auto& d = b.decisions[0];
    // Independent truth for the receding distance: the observed positions are the
    // minimum-jerk path, so recompute it at the first and last fitted samples.
    const double t_last = d.decision_time;
    const double truth = (minimum_jerk_position(c.from, c.to, 2.0, 2.9, t_last) - ee).norm() -
                         (minimum_jerk_position(c.from, c.to, 2.0, 2.9, d.onset_time) - ee).norm();
    EXPECT_NEAR(d.receding, truth, 1e-9);
    EXPECT_EQ(a.decisions[0].intention, Intention::other_object) << "rms " << d.rms;
    EXPECT_EQ(d.intention, c.away ? Intention::ignore : Intention::other_object)
        << "receding " << d.receding;
    EXPECT_EQ(d.receded, c.away);
    const IntentionParams def;
    const double start = (minimum_jerk_position(c.from, c.to, 2.0, 2.9, d.onset_time) - ee).norm();
    EXPECT_NEAR(d.start_distance, start, 1e-9);
    EXPECT_EQ(c.away, start < def.receding_start_radius && truth > def.receding_margin);
    if (&c == &cases[3]) {
      EXPECT_GT(truth, def.receding_margin);  // receding, but from afar
    }
  }
}

/// Rest at `home`, then minimum-jerk moves through `stops` (each `T` s, then `rest` s still).
Stream tour(const Vec3& home, const std::vector<Vec3>& stops, double T, double rest) {
  Stream s;
  Vec3 from = home;
  double t = 0.0, t0 = rest;
  for (const Vec3& to : stops) {
    for (; t < t0 + T + rest; t += kDt)
      s.frames.push_back({t, minimum_jerk_position(from, to, t0, t0 + T, t), true});
    from = to;
    t0 += T + rest;
  }
  return s;
}

/// A small untrained network (9 → 16 → 30): the adaptation tests need its shape, not its skill.
SannModel small_network() {
  SannModel m;
  m.mlp = Mlp({9, 16, 30}, 5);
  return m;
}

/// One noisy reach from the rest position for the moving tool (2 s rest, 1.1 s reach, 1 s rest).
Stream reach_for_the_tool(const EllipsePath& robot) {
  return reach(
      Vec3(1.05, 0.25, 0.05), 2.0, 1.1, [&](double t) { return robot.position(t); }, 0.003);
}

// The home rule (ours): a move back to the place the hand rests most, learnt from the stream,
// lets the robot go on; the thesis's rule pauses it ("another object"). Moves from home to an
// object, and from an object to another, still pause it.
TEST(IntentionPredictor, HomeRuleLetsTheRobotGoOnForAMoveBackHome) {
  EllipsePath robot(EllipsePathParams{});
  const Vec3 home(1.05, 0.25, 0.05), a(0.95, -0.35, 0.08), b(0.30, 0.50, 0.15);
  const Stream s = tour(home, {a, home, b, home, a, b, home, a, home}, 1.0, 1.0);
  std::vector<Intention> with, without;
  std::vector<bool> homed;
  for (const bool rule : {true, false}) {
    IntentionParams p = no_network();
    p.home_rule = rule;
    IntentionPredictor pred(p, robot, nullptr);
    const Decisions d = run(pred, s);
    ASSERT_EQ(d.decisions.size(), 9u);
    for (const auto& o : d.decisions) {
      (rule ? with : without).push_back(o.intention);
      if (rule) homed.push_back(o.homed);
    }
    if (rule) {
      Vec3 h = Vec3::Zero();
      ASSERT_TRUE(pred.home(h));
      EXPECT_LT((h - home).norm(), 0.001);  // the rest's mean, without the next move's start
    }
  }
  // Rests are counted when the next move starts. Home has 3 of them (the first rest, after
  // moves 1 and 3) from move 4 on, strictly more than a or b: moves 6 and 8 are the first
  // moves back home it can act on; moves 1 and 3 go home before it is known.
  const std::vector<bool> back_home{false, true, false, true, false, false, true, false, true};
  for (std::size_t i = 0; i < 9; ++i) {
    SCOPED_TRACE(i);
    if (!back_home[i] || i < 6) {
      EXPECT_EQ(with[i], without[i]);
      EXPECT_FALSE(homed[i]);
    }
    if (!back_home[i]) continue;
    EXPECT_EQ(without[i], Intention::other_object);  // the thesis's rule: a false alarm
    if (i >= 6) {
      EXPECT_TRUE(homed[i]);
      EXPECT_EQ(with[i], Intention::ignore);
    }
  }
  EXPECT_EQ(with[0], Intention::other_object);  // home → a: still pauses
  EXPECT_EQ(with[5], Intention::other_object);  // a → b: still pauses
}

// rules_on_approach: the home rule acts on "approaching the robot" decisions too. A loose
// approach threshold makes every move of the tour an approach; with the option the moves back
// home that the rule knows (6 and 8, as above) become ignore, the others stay approaches.
TEST(IntentionPredictor, RulesOnApproachLetAMoveBackHomeGoOn) {
  EllipsePath robot(EllipsePathParams{});
  const Vec3 home(1.05, 0.25, 0.05), a(0.95, -0.35, 0.08), b(0.30, 0.50, 0.15);
  const Stream s = tour(home, {a, home, b, home, a, b, home, a, home}, 1.0, 1.0);
  std::vector<Intention> got[2];
  for (const bool on : {false, true}) {
    IntentionParams p = no_network();
    p.approach_threshold = 5.0;
    p.ignore_threshold = 6.0;
    p.rules_on_approach = on;
    IntentionPredictor pred(p, robot, nullptr);
    for (const auto& o : run(pred, s).decisions) got[on ? 1 : 0].push_back(o.intention);
  }
  ASSERT_EQ(got[0].size(), 9u);
  ASSERT_EQ(got[1].size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[0][i], Intention::approaching_robot);
    EXPECT_EQ(got[1][i], i == 6 || i == 8 ? Intention::ignore : Intention::approaching_robot);
  }
}

// A home by the robot's path is no way out of it: with a clearance larger than home's distance
// from the tool (0.4–0.8 m here) a move there is left to the thesis's rule.
TEST(IntentionPredictor, HomeRuleNeedsAHomeClearOfTheTool) {
  EllipsePath robot(EllipsePathParams{});
  const Vec3 home(1.05, 0.25, 0.05), a(0.95, -0.35, 0.08), b(0.30, 0.50, 0.15);
  const Stream s = tour(home, {a, home, b, home, a, b, home, a, home}, 1.0, 1.0);
  long homed[2] = {0, 0};
  for (const double clearance : {0.20, 1.0}) {
    IntentionParams p = no_network();
    p.home_clearance = clearance;
    IntentionPredictor pred(p, robot, nullptr);
    for (const auto& o : run(pred, s).decisions) homed[clearance < 0.5 ? 0 : 1] += o.homed;
  }
  EXPECT_EQ(homed[0], 2);  // moves 6 and 8, as above
  EXPECT_EQ(homed[1], 0);
}

TEST(IntentionPredictor, BadFramesAreSkippedAndCounted) {
  EllipsePath robot(EllipsePathParams{});
  IntentionPredictor clean(no_network(), robot, nullptr), dirty(no_network(), robot, nullptr);
  const Stream s =
      reach(Vec3(1.05, 0.25, 0.05), 2.0, 1.1, [&](double t) { return robot.position(t); });
  Stream bad;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int nans = 0, olds = 0, drops = 0;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const auto& f = s.frames[i];
    if (i % 17 == 5) {  // a dropout: the frame is missing, then filled by interpolation
      bad.frames.push_back({f.stamp, f.position, false});
      ++drops;
      continue;
    }
    bad.frames.push_back(f);
    if (i % 23 == 7) {
      bad.frames.push_back({f.stamp, Vec3(nan, 0, 0), true});
      ++nans;
    }
    if (i % 29 == 3) {
      bad.frames.push_back({nan, f.position, true});
      ++nans;
    }
    if (i % 31 == 9 && i > 2) {
      bad.frames.push_back(s.frames[i - 2]);
      ++olds;
    }
    if (i % 37 == 11) {
      bad.frames.push_back(f);
      ++olds;
    }  // duplicate stamp
  }
  const Decisions a = run(clean, s), b = run(dirty, bad);
  EXPECT_EQ(dirty.invalid_frames(), nans);
  EXPECT_EQ(dirty.out_of_order_frames(), olds);
  EXPECT_EQ(dirty.dropped_frames(), drops);
  EXPECT_EQ(dirty.filled_samples(), drops);
  ASSERT_EQ(a.decisions.size(), 1u);
  ASSERT_EQ(b.decisions.size(), 1u);
  EXPECT_EQ(b.decisions[0].intention, a.decisions[0].intention);
  // Measured 0.057 mm apart: only the interpolated dropouts differ from the clean stream.
  EXPECT_NEAR(b.decisions[0].rms, a.decisions[0].rms, 5e-4);
}

TEST(IntentionPredictor, ALongGapAbandonsTheMovementWithoutADecision) {
  EllipsePath robot(EllipsePathParams{});
  IntentionPredictor pred(no_network(), robot, nullptr);
  const Stream s =
      reach(Vec3(1.05, 0.25, 0.05), 2.0, 1.2, [&](double t) { return robot.position(t); });
  Stream gap;
  for (const auto& f : s.frames)  // the hand is lost from 2.25 s to 2.6 s, mid-movement
    if (f.stamp < 2.25 || f.stamp > 2.6) gap.frames.push_back(f);
  const Decisions r = run(pred, gap);
  EXPECT_EQ(pred.gap_resets(), 1);
  for (const auto& d : r.decisions) EXPECT_GT(d.onset_time, 2.6);  // nothing across the gap
}

TEST(IntentionPredictor, AHugeStampJumpResetsInsteadOfBeingTakenAsContiguous) {
  // A clock jump far beyond the range of `long` samples (e.g. a tracker clock reset) must be
  // a gap like any other, never an integer overflow that bridges it.
  EllipsePath robot(EllipsePathParams{});
  IntentionPredictor pred(no_network(), robot, nullptr);
  const Stream s =
      reach(Vec3(1.05, 0.25, 0.05), 2.0, 1.2, [&](double t) { return robot.position(t); });
  PredictionOutput out;
  std::size_t i = 0;
  for (; i < s.frames.size() && s.frames[i].stamp < 2.4; ++i) pred.update(s.frames[i], out);
  ASSERT_TRUE(out.moving);
  ASSERT_EQ(pred.update({1e30, s.frames[i].position, true}, out), Status::ok);
  EXPECT_EQ(pred.gap_resets(), 1);
  EXPECT_FALSE(out.decided);
  EXPECT_FALSE(out.moving);
}

TEST(IntentionPredictor, UpdateAllocatesNothingWithTheNetwork) {
  EllipsePath robot(EllipsePathParams{});
  SannModel m;
  m.mlp = Mlp({9, 32, 30}, 3);
  IntentionParams p;
  const Stream s = reach_for_the_tool(robot);
  PredictionOutput out;
  for (const bool between : {true, false}) {  // ours, and the thesis's timing
    p.adaptation.between_movements = between;
    IntentionPredictor pred(p, robot, &m);
    int decided = 0;
    {
      MallocGuard g;
      for (const auto& f : s.frames) {
        pred.update(f, out);
        decided += out.decided;
      }
      pred.update({s.frames.back().stamp + 1.0, Vec3::Zero(), true}, out);  // a long gap
      EXPECT_EQ(g.count(), 0);
    }
    EXPECT_EQ(decided, 1);
    EXPECT_EQ(pred.last_fit_size(), 30);
    EXPECT_GT(pred.adaptations(), 0);
  }
  p.adaptation.between_movements = true;
  // Moves back and forth to a learnt home: rest places, the home fit, deferred adaptation.
  const Stream t = tour(Vec3(1.05, 0.25, 0.05),
                        {Vec3(0.95, -0.35, 0.08), Vec3(1.05, 0.25, 0.05), Vec3(0.95, -0.35, 0.08),
                         Vec3(1.05, 0.25, 0.05), Vec3(0.95, -0.35, 0.08), Vec3(1.05, 0.25, 0.05)},
                        1.0, 1.0);
  IntentionPredictor again(p, robot, &m);
  int homed = 0;
  {
    MallocGuard g;
    for (const auto& f : t.frames) {
      again.update(f, out);
      homed += out.decided && out.homed;
    }
    EXPECT_EQ(g.count(), 0);
  }
  EXPECT_GT(homed, 0);
}

// Default timing (ours): a movement's adaptation steps wait until it has ended, then are applied
// a few per frame; with between_movements false (the thesis, table 5.1) they are applied as the
// points arrive, inside the movement. Both apply the same number of steps.
TEST(IntentionPredictor, AdaptsAfterTheMovementByDefaultAndDuringItOnRequest) {
  EllipsePath robot(EllipsePathParams{});
  const SannModel m = small_network();
  const Stream s = reach_for_the_tool(robot);
  long total[2] = {0, 0};
  for (const bool between : {true, false}) {
    IntentionParams p;
    p.adaptation.between_movements = between;
    IntentionPredictor pred(p, robot, &m);
    PredictionOutput out;
    long during = 0, waiting = 0, after_stop = -1;
    for (const auto& f : s.frames) {
      const long before = pred.adaptations();
      pred.update(f, out);
      if (between) {  // at most steps_per_frame a frame, and none in a moving or deciding one
        EXPECT_LE(pred.adaptations() - before, p.adaptation.steps_per_frame);
        if (out.moving || out.decided) {
          EXPECT_EQ(pred.adaptations(), before);
        }
      }
      if (out.moving) during = pred.adaptations(), waiting = pred.pending_adaptations();
      if (out.stopped) after_stop = 0;
      if (after_stop >= 0 && pred.pending_adaptations() > 0) ++after_stop;
    }
    total[between ? 0 : 1] = pred.adaptations();
    if (between) {
      EXPECT_EQ(during, 0);
      EXPECT_GT(waiting, 10);
      EXPECT_EQ(pred.pending_adaptations(), 0);
      EXPECT_GE(pred.adaptations(), waiting);
      // Applied 4 per frame (steps_per_frame) once the movement had ended.
      EXPECT_LE(after_stop, (pred.adaptations() + 3) / 4 + 1);
    } else {
      EXPECT_GT(during, 10);
      EXPECT_EQ(pred.pending_adaptations(), 0);
    }
    EXPECT_EQ(pred.dropped_adaptations(), 0);
  }
  EXPECT_EQ(total[0], total[1]);
}

// A frame that brings filled samples (a dropout bridged) still applies at most steps_per_frame
// deferred steps: the bound is per frame, which is what the real-time budget is about.
TEST(IntentionPredictor, AFrameAppliesAtMostStepsPerFrameDeferredSteps) {
  EllipsePath robot(EllipsePathParams{});
  const SannModel m = small_network();
  IntentionPredictor pred(IntentionParams{}, robot, &m);
  const Stream s = reach_for_the_tool(robot);
  PredictionOutput out;
  std::size_t i = 0;
  for (; i < s.frames.size() && !out.stopped; ++i) pred.update(s.frames[i], out);
  ASSERT_TRUE(out.stopped);
  ASSERT_GT(pred.pending_adaptations(), 12);
  long most = 0;
  for (i += 3; i < s.frames.size(); i += 4) {  // 3 missing samples before each frame
    const long before = pred.adaptations();
    pred.update(s.frames[i], out);
    most = std::max(most, pred.adaptations() - before);
  }
  EXPECT_GT(pred.filled_samples(), 0);
  EXPECT_EQ(most, 4);
}

// Deferred and immediate adaptation apply the same steps in the same order: decided with 12
// points, before any window of its own is complete, a second movement is predicted by exactly
// the same network in both modes once the first has been applied in full.
TEST(IntentionPredictor, DeferredAdaptationAppliesTheSameWindowsAsTheThesisTiming) {
  EllipsePath robot(EllipsePathParams{});
  const SannModel m = small_network();
  const Vec3 home(1.05, 0.25, 0.05), a(0.95, -0.35, 0.08);
  const Stream s = tour(home, {a, home}, 1.0, 1.0);
  std::vector<Vec3> fit[2];
  for (const bool between : {true, false}) {
    IntentionParams p;
    p.observed_points = 12;
    p.adaptation.between_movements = between;
    p.adaptation.initial_gain = 0.1;  // large enough to change the predictions visibly
    IntentionPredictor pred(p, robot, &m);
    const Decisions d = run(pred, s);
    ASSERT_EQ(d.decisions.size(), 2u);
    EXPECT_GT(pred.adaptations(), 20);
    fit[between ? 0 : 1] = pred.last_fit_points();
  }
  IntentionParams offline;
  offline.observed_points = 12;
  offline.adaptation.enabled = false;
  IntentionPredictor none(offline, robot, &m);
  run(none, s);
  ASSERT_EQ(fit[0].size(), 22u);
  for (std::size_t i = 0; i < 22; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(fit[0][i], fit[1][i]);
  }
  EXPECT_GT((fit[0][21] - none.last_fit_points()[21]).norm(), 1e-6);  // the steps did change it
}

// More waiting steps than pending_windows: the oldest are dropped and counted, never overrun.
TEST(IntentionPredictor, DeferredAdaptationKeepsAtMostPendingWindows) {
  EllipsePath robot(EllipsePathParams{});
  const SannModel m = small_network();
  IntentionParams p;
  p.adaptation.pending_windows = 5;
  IntentionPredictor pred(p, robot, &m);
  const Stream s = reach_for_the_tool(robot);
  PredictionOutput out;
  long most = 0;
  for (const auto& f : s.frames) {
    pred.update(f, out);
    most = std::max(most, pred.pending_adaptations());
  }
  EXPECT_EQ(most, 5);
  EXPECT_GT(pred.dropped_adaptations(), 0);
  EXPECT_EQ(pred.adaptations(), 5);
}

TEST(IntentionPredictor, RejectsParametersThatDoNotFitTheNetwork) {
  EllipsePath robot(EllipsePathParams{});
  SannModel m;
  m.mlp = Mlp({9, 8, 30}, 3);
  IntentionParams p;
  EXPECT_THROW(IntentionPredictor(p, robot, nullptr), ConfigError);  // needs a network
  p.predicted_points = 11;
  EXPECT_THROW(IntentionPredictor(p, robot, &m), ConfigError);  // network predicts 10
  IntentionParams q;
  q.ignore_threshold = 0.05;  // below approach_threshold
  EXPECT_THROW(IntentionPredictor(q, robot, &m), ConfigError);
  SannModel slow = m;
  slow.sample_period = 0.1;
  EXPECT_THROW(IntentionPredictor(IntentionParams{}, robot, &slow), ConfigError);
}

}  // namespace
}  // namespace tandem::prediction
