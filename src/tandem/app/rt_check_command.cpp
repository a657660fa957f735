#include "tandem/app/rt_check_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/progress_bar.hpp"
#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/null_stage.hpp"
#include "tandem/runtime/realtime_executor.hpp"

namespace tandem::app {

int run_rt_check(const RtCheckOptions& o) {
  runtime::FakeDriverParams dp;
  dp.dof = 6;
  dp.period = o.period_ms * 1e-3;
  runtime::FakeDriver driver(dp);
  std::array<runtime::NullStage, 6> stages;  // the cell's length, no work: the executor's own cost
  runtime::Pipeline pipeline;
  for (auto& s : stages) pipeline.add(s);
  runtime::RealtimeExecutorParams ep;
  ep.fifo_priority = o.fifo_priority;
  ep.lock_memory = true;
  runtime::RealtimeExecutor exec(driver, pipeline, ep);

  exec.start(JointVec::Zero(dp.dof));
  const auto started = std::chrono::steady_clock::now();
  {
    ProgressBar bar("rt-check", !o.json && isatty(STDERR_FILENO));
    const auto t0 = std::chrono::steady_clock::now();
    const auto run_for = std::chrono::duration<double>(o.seconds);
    for (;;) {
      const auto elapsed = std::chrono::steady_clock::now() - t0;
      if (elapsed >= run_for) break;
      bar.update(std::chrono::duration<double>(elapsed) / run_for);
      // At most 0.1 s (the bar's refresh), never past the end: the run lasts what was asked.
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          std::chrono::milliseconds(100),
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(run_for - elapsed)));
    }
    bar.finish();
  }
  exec.stop();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const runtime::JitterHistogram& h = exec.jitter();
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  const runtime::RealtimeSetup& s = exec.setup();
  if (o.json) {
    nlohmann::json bins = nlohmann::json::array();  // [lower edge us, count] of non-empty bins
    for (std::size_t i = 0; i < h.bins().size(); ++i)
      if (h.bins()[i] > 0)
        bins.push_back({us(static_cast<std::int64_t>(i) * h.bin_width()), h.bins()[i]});
    const nlohmann::json j{{"period_ms", o.period_ms},
                           {"seconds", o.seconds},
                           {"wall_s", wall_s},
                           {"periods", exec.periods()},
                           {"mlockall", s.memory_locked},
                           {"sched_fifo", s.fifo},
                           {"fifo_priority", s.fifo ? s.fifo_priority : 0},
                           {"lateness_p50_us", us(h.quantile(0.5))},
                           {"lateness_p99_us", us(h.quantile(0.99))},
                           {"lateness_max_us", us(h.max())},
                           {"overruns", exec.overruns()},
                           {"missed_periods", exec.missed_periods()},
                           {"watchdog_stop", exec.watchdog_tripped()},
                           {"histogram_bin_us", us(h.bin_width())},
                           {"histogram", bins}};
    std::cout << j.dump() << std::endl;
    return 0;
  }
  std::cout << fmt::format(
      "rt-check: {} periods of {:g} ms in {:.2f} s, clock-paced (absolute deadlines), FakeDriver "
      "with 6 "
      "joints, 6 empty stages\n",
      exec.periods(), o.period_ms, wall_s);
  std::cout << exec.setup_message();
  std::cout << "wake-up lateness against the deadline:\n" << h.format();
  std::cout << fmt::format(
      "lateness: p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us (bins of {:g} us)\n",
      us(h.quantile(0.5)), us(h.quantile(0.99)), us(h.max()), us(h.bin_width()));
  std::cout << fmt::format("overruns: {} (periods missed: {})\n", exec.overruns(),
                           exec.missed_periods());
  std::cout << fmt::format(
      "watchdog: {}\n",
      exec.watchdog_tripped()
          ? "a period was late by more than one period: it would have stopped the robot"
          : "no stop (no period late by more than one period)");
  return 0;
}

namespace {
struct RtCheckCli {
  CLI::App* cmd = nullptr;
  RtCheckOptions o;
};
RtCheckCli& rt_check_cli_state() {
  static RtCheckCli c;
  return c;
}
}  // namespace

void add_rt_check_command(CLI::App& cli) {
  RtCheckCli& c = rt_check_cli_state();
  c.cmd = cli.add_subcommand(
      "rt-check",
      "measure how well this machine keeps a real-time loop: the real-time executor with a fake\n"
      "driver and empty stages; prints mlockall/SCHED_FIFO grants, the wake-up jitter histogram,\n"
      "p50/p99/max lateness, overruns and whether the watchdog would have stopped the robot");
  c.cmd->add_option("--period-ms", c.o.period_ms, "loop period, ms")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  c.cmd->add_option("--seconds", c.o.seconds, "how long to run, s")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  c.cmd
      ->add_option("--fifo-priority", c.o.fifo_priority,
                   "SCHED_FIFO priority to ask for (1-99; 0: do not ask)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  c.cmd->add_flag("--json", c.o.json, "print one JSON object on stdout");
}

std::optional<int> run_rt_check_command() {
  RtCheckCli& c = rt_check_cli_state();
  if (c.cmd == nullptr || !*c.cmd) return std::nullopt;
  return run_rt_check(c.o);
}

}  // namespace tandem::app
