// The walk-through scenario through KUKA RSI on loopback (issue 17): taught by the painter in
// the fake controller's cell and played back through RsiDriver <-> RsiFakeController at 4 ms,
// against the same scenario in-process at 1 kHz.
#include "tandem/app/walkthrough_rsi.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tandem/app/walkthrough_runner.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::app {
namespace walkthrough_rsi_test {

/// A UDP port free on 127.0.0.1 right now (the driver binds it a moment later).
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// The shipped painting scenario, whole: four 1.2 m strokes at up to 2 m/s, the rest and the
/// playback (22 s through RSI, in real time).
Scenario painting() {
  return load_scenario(model::data_dir() / "scenarios/walkthrough-painting.yaml");
}

RunOptions options(const char* folder, int port) {
  RunOptions o;
  o.runs_root = std::filesystem::temp_directory_path() / folder;
  o.progress = false;
  if (port > 0) o.driver = {DriverKind::rsi, {"127.0.0.1", port}};
  return o;
}

void print(const char* what, const RunResult& r) {
  std::printf("%s\n", what);
  for (const auto& m : r.metrics)
    std::printf("  %-36s %10.4g %s\n", m.key.c_str(), m.value, m.unit.c_str());
}

TEST(WalkthroughRsi, TaughtAndPlayedBackThroughRsiMatchesTheInProcessRun) {
  Scenario s = painting();
  const RunResult sim = run_walkthrough(s, options("tandem_walkthrough_rsi_sim", 0));
  ASSERT_TRUE(sim.passed()) << sim.failed_checks.front();

  const int port = free_udp_port();
  runtime::RsiFakeControllerParams p;
  p.sensor_port = port;
  // This shared 2-core machine stalls a process for up to ~0.1 s now and then (docs/rsi.md):
  // room for that on both sides, as this test measures the motion, not the deadline.
  p.late_limit = 100;
  WalkthroughFakeCell robot(s, p);
  std::thread controller([&] { robot.controller().run(40.0); });
  RunResult rsi;
  try {
    RunOptions o = options("tandem_walkthrough_rsi", port);
    s.runtime.rsi.timeout = 0.5;
    s.runtime.supervisor.late_reads_to_fault = 25;  // the same stalls: 0.1 s of late packets
    rsi = run_walkthrough_rsi(s, o);
  } catch (const std::exception& e) {
    robot.controller().request_stop();
    controller.join();
    FAIL() << e.what() << " (controller: " << robot.controller().stop_reason()
           << ", its latest start " << 1e3 * robot.controller().counters().max_wake_late
           << " ms late)";
  }
  controller.join();  // the run's <Stop> ends the controller's motion
  print("in-process (1 kHz, ground truth):", sim);
  print("through RSI (4 ms, measured):", rsi);
  EXPECT_STREQ(robot.controller().stop_reason(), "stop_requested");  // our <Stop>, no fault
  // Taught by hand and played back to the end: no interlock trip, and the scenario's checks
  // (the 1 mm painting check among them) pass through RSI too.
  EXPECT_TRUE(rsi.passed()) << rsi.failed_checks.front();
  EXPECT_EQ(rsi.metric("fault_events"), 0.0);

  // Taught by hand across the socket: the painter's strokes, sampled every 4 ms.
  EXPECT_GT(rsi.metric("taught_samples"), 0.9 * sim.metric("taught_samples") / 4.0);
  EXPECT_NEAR(rsi.metric("teach_peak_speed"), sim.metric("teach_peak_speed"),
              0.1 * sim.metric("teach_peak_speed"));
  EXPECT_NEAR(rsi.metric("playback_duration_s"), sim.metric("playback_duration_s"),
              0.05 * sim.metric("playback_duration_s"));
  // The delay RSI adds at T = 4 ms: the answer to the <Rob> of cycle k reaches the drive on the
  // fine interpolator's ramp over cycle k, whose 1 kHz samples each hold their end point, so the
  // drive has the set-point one sample (t_s = 1 ms) before the cycle ends; AIPos of cycle k + 1
  // is stamped with its own time. Both drives sample at 1 kHz, so their hold is common:
  // + (T - t_s) = 3 ms of lag, +- 0.5 ms (a 4 ms staircase instead gives about + T/2 and shakes).
  const double T = 0.004, t_s = 0.001, v = sim.metric("playback_speed_rms");
  EXPECT_NEAR(rsi.metric("playback_speed_rms"), v, 0.05 * v);
  EXPECT_NEAR(rsi.metric("playback_lag_ms") - sim.metric("playback_lag_ms"), 1e3 * (T - t_s), 0.5);
  // The timed error is that lag at the playback's speed (both runs: v x lag within 15 %); the
  // distance from the taught path does not grow with a delay along the path, only with the
  // 4 ms chords of the ramp: within the painting check and 0.1 mm of the in-process run.
  for (const RunResult* r : std::initializer_list<const RunResult*>{&sim, &rsi})
    EXPECT_NEAR(r->metric("playback_timed_error_rms_mm"), v * r->metric("playback_lag_ms"),
                0.15 * v * r->metric("playback_lag_ms"));
  EXPECT_NEAR(rsi.metric("playback_path_error_rms_mm"), sim.metric("playback_path_error_rms_mm"),
              0.1);
  // What is left once the fitted lag is taken out is not a delay: it stays small (in-process
  // 0.07 mm, RSI 0.09-0.10 mm measured), so a shaking or distorted playback fails here.
  EXPECT_LT(rsi.metric("playback_lag_corrected_error_rms_mm"), 0.2);
}

TEST(WalkthroughRsi, ControllerThatStopsSendingEndsTheRunNamingTheDriverFault) {
  const Scenario s = painting();
  const int port = free_udp_port();
  runtime::RsiFakeControllerParams p;
  p.sensor_port = port;
  WalkthroughFakeCell robot(s, p);
  std::thread controller([&] { robot.controller().run(1.0); });  // then it stops sending
  try {
    run_walkthrough_rsi(s, options("tandem_walkthrough_rsi_fault", port));
    controller.join();
    FAIL() << "the run ended normally";
  } catch (const std::runtime_error& e) {
    controller.join();
    const std::string what = e.what();
    EXPECT_NE(what.find("driver rsi: fault timeout"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    // Nothing lost: the run folder it names has the signals (written while the robot moved)
    // and the events up to the fault.
    const std::string key = "events up to it: ";
    const auto at = what.find(key);
    ASSERT_NE(at, std::string::npos) << what;
    const std::filesystem::path folder = what.substr(at + key.size(), what.rfind(')') - at - key.size());
    std::ifstream signals(folder / "signals.csv");
    std::string line, last;
    std::size_t rows = 0;
    for (std::getline(signals, line); std::getline(signals, line); ++rows) last = line;
    // A row per answered period (the controller sent for 1 s of its clock: about 250, fewer
    // when a loaded machine makes it overrun), up to the fault.
    const auto answers = robot.controller().counters().answers;
    EXPECT_GT(answers, 100u);
    EXPECT_GE(static_cast<double>(rows), 0.95 * static_cast<double>(answers)) << answers << " answers";
    EXPECT_LT(std::stod(last.substr(0, last.find(','))), 2.0);
    std::ifstream events(folder / "events.csv");
    const std::string text((std::istreambuf_iterator<char>(events)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("fault_start,timeout"), std::string::npos) << text;
  }
}

}  // namespace walkthrough_rsi_test
}  // namespace tandem::app
