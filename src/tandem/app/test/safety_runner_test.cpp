#include "tandem/app/safety_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tandem/core/config.hpp"

namespace tandem::app {
namespace {

std::filesystem::path temp_runs(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("tandem-safety-test-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

Scenario scenario(const std::string& file) {
  return load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios" / file);
}

// Acceptance (issue 6), on one person seen perfectly: the CBF keeps every link at least
// D_s - 1 cm from the person when its QP stays feasible, deviates from the nominal path to do
// it, and gets further along the path than speed and separation monitoring, which slows and
// stops instead. Without a safety layer the same person comes closer than D_s - 2 cm.
TEST(SafetyRunner, CbfKeepsTheDistanceAndProgressesFasterThanSsm) {
  Scenario s = scenario("safety-pick-place-ideal-tracking.yaml");
  s.safety.people = 1;
  s.safety.methods = {"cbf", "ssm", "none"};
  s.duration = 12.5;  // up to the end of the reach
  RunOptions o;
  o.runs_root = temp_runs("pick-place");
  o.progress = false;
  const RunResult r = run_safety(s, o);
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  EXPECT_LT(r.metric("none_min_clearance_mm"), 1e3 * ds - 20.0);
  EXPECT_EQ(r.metric("cbf_infeasible_cycles"), 0);
  EXPECT_GE(r.metric("cbf_min_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_GT(r.metric("cbf_deviation_max_mm"), 20.0);
  EXPECT_GT(r.metric("cbf_vs_ssm_progress"), 1.5);
  EXPECT_TRUE(r.passed()) << (r.failed_checks.empty() ? "" : r.failed_checks.front());
  for (const char* f : {"report.html", "runs.csv", "clearance.svg", "paths.svg", "scene-cbf.svg", "trace-cbf.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(r.folder / f)) << f;
}

// With the cameras and the fusion in the loop, the run completes and reports the tracking error.
TEST(SafetyRunner, TrackedPersonReportsTheFusedError) {
  Scenario s = scenario("safety-pick-place.yaml");
  s.safety.people = 1;
  s.safety.methods = {"cbf"};
  s.duration = 6.0;  // walking in and standing
  RunOptions o;
  o.runs_root = temp_runs("tracked");
  o.progress = false;
  const RunResult r = run_safety(s, o);
  // Within the margin the barriers add to the body radii for it (tracking_margin, 50 mm):
  // measured 42.6 mm here (walking in), 31.5-31.8 mm over the whole scenario on seeds 1-3
  // (tests/golden/safety-pick-place-seed*.json).
  EXPECT_GT(r.metric("fused_error_rms_mm"), 1.0);
  EXPECT_LT(r.metric("fused_error_rms_mm"), 1e3 * s.safety.tracking_margin);
  EXPECT_TRUE(std::filesystem::exists(r.folder / "tracking.svg"));
}

// Acceptance (issue 6) with the cameras and the fusion in the loop, on the person whose hand came
// to 87.6 mm with one barrier row per link (seed 1): rows against the 3 nearest body parts and
// the recovery speed keep D_s - 1 cm through the reach.
TEST(SafetyRunner, TrackedPersonKeepsTheDistanceThroughTheReach) {
  Scenario s = scenario("safety-pick-place.yaml");
  s.safety.people = 1;
  s.safety.methods = {"cbf"};
  s.duration = 12.5;  // up to the end of the reach
  RunOptions o;
  o.runs_root = temp_runs("tracked-reach");
  o.progress = false;
  const RunResult r = run_safety(s, o);
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  EXPECT_GE(r.metric("cbf_min_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_GT(r.metric("cbf_deviation_max_mm"), 20.0);  // it gave way, it did not just stop
  EXPECT_TRUE(r.passed()) << (r.failed_checks.empty() ? "" : r.failed_checks.front());
}

// Acceptance (issue 6): one camera occluded for 2 s. The fused error while it is blind is
// reported, and the larger single-camera margin keeps D_s - 1 cm through it; so does the
// two-camera margin now that stale joints are guarded (issue 15).
TEST(SafetyRunner, OneCameraOccludedKeepsTheDistanceWithTheLargerMargin) {
  Scenario s = scenario("safety-occlusion.yaml");
  s.safety.methods = {"cbf"};
  s.duration = 12.5;  // the occlusion is 9.5-11.5 s
  RunOptions o;
  o.runs_root = temp_runs("occlusion");
  o.progress = false;
  const RunResult with = run_safety(s, o);
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  EXPECT_GT(with.metric("occluded_error_max_mm"), 1.0);
  // Measured 118.1 mm, the same on seeds 1-3 (tests/golden/safety-occlusion-seed*.json): the
  // ~12 cm the 10 cm single-camera margin is sized for (scenarios/safety-occlusion.yaml).
  EXPECT_LT(with.metric("occluded_error_max_mm"), 150.0);
  EXPECT_GE(with.metric("cbf_min_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_TRUE(with.passed()) << (with.failed_checks.empty() ? "" : with.failed_checks.front());
  // Before the lost-part guard (issue 15) the two-camera margin throughout let these people
  // come closer; now the joints the lone camera misses for more than stale_age are guarded by
  // their grown capsules, and the check holds with the two-camera margin too (133.5 mm vs
  // 90.6 mm with the larger one, measured: docs/safety-barriers.md).
  s.safety.single_camera_margin = s.safety.tracking_margin;
  const RunResult without = run_safety(s, o);
  EXPECT_GE(without.metric("cbf_min_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_GT(without.metric("cbf_guarded_cycles"), 0);
}

// Acceptance (issue 6): both cameras lost, the person is unknown and the robot stops.
TEST(SafetyRunner, BothCamerasLostStopsTheRobot) {
  Scenario s = scenario("safety-cameras-lost.yaml");
  s.safety.methods = {"cbf"};
  s.duration = 8.0;  // lost from 5 to 7 s
  RunOptions o;
  o.runs_root = temp_runs("lost");
  o.progress = false;
  const RunResult r = run_safety(s, o);
  EXPECT_GT(r.metric("cbf_stop_cycles"), 1000);  // about 2 s - the camera timeout
  EXPECT_GT(r.metric("cbf_speed_before_lost"), 0.05);  // it was moving when the cameras went blind
  // 1 cm/s is "at rest" throughout (the runner's check, docs/prediction-closed-loop.md); measured
  // 0.02-0.49 mm/s on seeds 1-3 (tests/golden/safety-cameras-lost-seed*.json).
  EXPECT_LT(r.metric("cbf_lost_speed_max"), 0.01);
  EXPECT_EQ(r.metric("cbf_unknown_missed"), 0);
  EXPECT_TRUE(r.passed());
}

// Issue 15: the reaching hand (wrist and hand joints) hidden from both cameras for 1.5 s during
// the reach, torso visible. On seed 1, where a stop at 0.8 m of growth let the hidden hand come
// to 74.9 mm of the stopped arm, the guarded hand keeps D_s - 1 cm to the TRUE hand, by the
// capsule model and by MuJoCo's distance (gripper shapes); the guard was active through the
// occlusion (1.5 s - stale_age = 1400 cycles at least). Without the guard (the old behaviour:
// the lost hand has no row) the same person's hand is hit.
TEST(SafetyRunner, LostHandStaysGuardedAndWithoutTheGuardIsHit) {
  Scenario s = scenario("safety-lost-hand.yaml");
  s.safety.people = 1;
  ASSERT_EQ(s.safety.occlusions.size(), 1U);
  s.safety.occlusions[0].end = 11.1;  // the scenario's 0.5 s made 1.5 s: 9.6-11.1 s
  s.duration = 12.0;  // the hand back at rest by about 12 s
  RunOptions o;
  o.runs_root = temp_runs("lost-hand");
  o.progress = false;
  const RunResult r = run_safety(s, o);
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  EXPECT_GE(r.metric("cbf_min_hand_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_GE(r.metric("cbf_min_clearance_mujoco_mm"), 1e3 * ds - 10.0);
  EXPECT_GE(r.metric("cbf_guarded_cycles"), 1400);
  EXPECT_TRUE(r.passed()) << (r.failed_checks.empty() ? "" : r.failed_checks.front());
  s.safety.lost_part.enabled = false;
  const RunResult old = run_safety(s, o);
  EXPECT_EQ(old.metric("cbf_guarded_cycles"), 0);
  EXPECT_LT(old.metric("cbf_min_hand_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_FALSE(old.passed());
}

// Issue 15, the hand seen again: with the scenario's 0.5 s occlusion the grown capsule pushes the
// robot off its path; coming back, its upper arm meets the hand, which stops there. The fused
// velocity and acceleration of the stopped hand overshoot (0.1-0.3 m/s and 1.3-2 m/s² away from
// the arm), and a barrier that credits that estimated retreat let the arm follow the still hand
// in at 0.14 m/s: seed 13 came to 50.2 mm (true clearance). Not crediting it keeps D_s - 1 cm.
TEST(SafetyRunner, AHandSeenAgainIsNotFollowedInOnItsEstimatedRetreat) {
  Scenario s = scenario("safety-lost-hand.yaml");
  s.safety.people = 1;
  s.cell.seed = 13;
  s.duration = 12.4;  // past the closest approach of the old barrier (12.25 s)
  // The speed-ball guard, which pushed the robot off its path (with the carried-on guard the
  // arm is not in the way of the reach, and both barriers keep 157 mm).
  s.safety.lost_part.extrapolate = false;
  RunOptions o;
  o.runs_root = temp_runs("hand-seen-again");
  o.progress = false;
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  const RunResult r = run_safety(s, o);
  EXPECT_GE(r.metric("cbf_min_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_GE(r.metric("cbf_min_clearance_mujoco_mm"), 1e3 * ds - 10.0);
  EXPECT_TRUE(r.passed()) << (r.failed_checks.empty() ? "" : r.failed_checks.front());
  s.safety.filter.barriers.credit_human_retreat = true;  // the barrier before the fix
  const RunResult old = run_safety(s, o);
  EXPECT_LT(old.metric("cbf_min_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_FALSE(old.passed());
}

// Issue 15, the hand lost in the middle of the reach (10.6-11.1 s, seed 4): guarded by its last
// capsule grown where it was last seen, the robot is soon inside that capsule and pushed along
// the hand's path; the true hand came to 78.3 mm. Carried on along its last fused velocity (the
// default guard) the guarded capsule rides with the hand: 156.4 mm.
TEST(SafetyRunner, AHandLostMidReachIsGuardedWhereItWouldBeNow) {
  Scenario s = scenario("safety-lost-hand.yaml");
  s.safety.people = 1;
  s.cell.seed = 4;
  ASSERT_EQ(s.safety.occlusions.size(), 1U);
  s.safety.occlusions[0].begin = 10.6;
  s.safety.occlusions[0].end = 11.1;
  s.duration = 11.6;  // past both closest approaches (about 11.1 s)
  s.safety.lost_part.extrapolate = true;  // the carried-on guard (off by default)
  RunOptions o;
  o.runs_root = temp_runs("lost-mid-reach");
  o.progress = false;
  const double ds = s.safety.filter.barriers.barrier.safety_distance;
  const RunResult r = run_safety(s, o);
  EXPECT_GE(r.metric("cbf_min_hand_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_GE(r.metric("cbf_min_clearance_mujoco_mm"), 1e3 * ds - 10.0);
  EXPECT_GE(r.metric("cbf_guarded_cycles"), 300);
  EXPECT_TRUE(r.passed()) << (r.failed_checks.empty() ? "" : r.failed_checks.front());
  s.safety.lost_part.extrapolate = false;  // the guard before: grown where it was last seen
  const RunResult old = run_safety(s, o);
  EXPECT_LT(old.metric("cbf_min_hand_clearance_mm"), 1e3 * ds - 10.0);
  EXPECT_FALSE(old.passed());
}

// A joint list that names no joint is bad input naming the file, the key and the joints allowed.
TEST(SafetyRunner, OcclusionJointsAreCheckedByName) {
  const auto dir = temp_runs("bad-joints");
  std::filesystem::create_directories(dir);
  const auto file = dir / "bad.yaml";
  std::ifstream in(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios" / "safety-lost-hand.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string good = "joints: [wrist_right, hand_right]";
  ASSERT_NE(text.find(good), std::string::npos);
  text.replace(text.find(good), good.size(), "joints: [wrist_right, hand_rihgt]");
  std::ofstream(file) << text;
  try {
    load_scenario(file);
    FAIL() << "accepted an unknown joint";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("hand_rihgt"), std::string::npos) << what;
    EXPECT_NE(what.find("elbow_left"), std::string::npos) << what;  // the allowed names
  }
}

}  // namespace
}  // namespace tandem::app
