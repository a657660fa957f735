// The walk-through builds its playback on the worker lane. In simulation the lane models a
// latency: a job posted at the start of the pause is ready before its end unless the latency is
// longer than the pause, so only then does the run change (the playback starts later).
#include <gtest/gtest.h>

#include "tandem/app/coaching_runner.hpp"
#include "tandem/app/walkthrough_runner.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::app {
namespace {

RunResult run_with_latency(const Scenario& s, int periods) {
  RunOptions o;
  o.runs_root = std::filesystem::temp_directory_path() / "tandem_worker_latency_test";
  o.progress = false;
  o.worker_latency_periods = periods;
  return run_walkthrough(s, o);
}

TEST(WorkerLatency, APlaybackBuiltWithinThePauseLeavesTheRunUnchanged) {
  const Scenario s = load_scenario(model::data_dir() / "scenarios/walkthrough-painting.yaml");
  const double pause_periods = s.walkthrough.pause_time * s.controller_rate;
  const RunResult now = run_with_latency(s, 0);
  const RunResult within = run_with_latency(s, static_cast<int>(0.5 * pause_periods));
  const RunResult beyond = run_with_latency(s, static_cast<int>(pause_periods) + 500);
  for (const auto& m : now.metrics) {
    if (m.key == "wall_time_s" || m.key == "real_time_factor") continue;
    EXPECT_EQ(within.metric(m.key), m.value) << m.key;
  }
  // Beyond the pause the robot waits for the playback, same path. The job is posted in the
  // first period of the pause and is ready 1 + latency periods later: the run is longer by
  // (2 + latency - pause) periods = 502 ms.
  EXPECT_TRUE(beyond.passed()) << (beyond.failed_checks.empty() ? "" : beyond.failed_checks.front());
  EXPECT_NEAR(beyond.metric("sim_time_s") - now.metric("sim_time_s"), 0.502, 1e-6);
  EXPECT_EQ(beyond.metric("taught_samples"), now.metric("taught_samples"));
  EXPECT_EQ(beyond.metric("playback_duration_s"), now.metric("playback_duration_s"));
  // Measured 5.5e-14 mm apart: the same playback 0.502 s later (rounding of the shifted times).
  EXPECT_NEAR(beyond.metric("playback_path_error_rms_mm"), now.metric("playback_path_error_rms_mm"), 1e-9);
}

// The coaching stage builds the joined path of a release on the worker lane. With latency 0 it
// is ready in the next period, the one in which the runner that built it in the tick first
// tracked it (so the golden summaries are those from before the port); with a longer latency
// the robot holds the release point until the join is ready and then rejoins along it
// (100 periods: every check passes; the TCP after the rejoin was 0.030 mm off the path with 0,
// 1.082 mm with 100, measured on this machine).
TEST(WorkerLatency, AJoinBuiltLaterIsTheSameJoinAndTheRobotStillRejoins) {
  const Scenario s = load_scenario(model::data_dir() / "scenarios/coaching-single.yaml");
  const CoachingRun now = simulate_coaching(s, false, {}, {}, 0);
  const CoachingRun later = simulate_coaching(s, false, {}, {}, 100);
  for (const auto& f : later.failed_checks) ADD_FAILURE() << f;
  ASSERT_EQ(now.joins.size(), 1u);
  ASSERT_EQ(later.joins.size(), 1u);
  // Built from the same release (up to then the runs are the same), so the same path.
  EXPECT_EQ(later.joins[0].t_release, now.joins[0].t_release);
  EXPECT_EQ(later.joins[0].joined.size(), now.joins[0].joined.size());
  EXPECT_EQ((later.joins[0].joined.back().position - now.joins[0].joined.back().position).norm(), 0.0);
  EXPECT_EQ(later.metric("rejoins"), 1);
  // The latency is modelled: the reference waits at the release point and then takes up the
  // join where it is by then, so the robot tracks less closely (still within the checks above).
  EXPECT_GT(later.metric("after_rejoin_tcp_error_max_mm"), now.metric("after_rejoin_tcp_error_max_mm"));
}

}  // namespace
}  // namespace tandem::app
