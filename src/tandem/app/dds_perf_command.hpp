#pragma once
/// `tandem dds-perf`: the streaming measurement of issue 20, run by hand (a 60 s run is too long
/// for `make test`). Two processes on the loopback configuration: this one runs the real-time
/// executor at 1 kHz (FakeDriver, 6 joints) whose last stage pushes the state to the
/// CellStatePublisher (the cell's publishing path: SPSC queue, publisher thread, dds_write on
/// rt/joint_states), and a thread writing a tandem_msgs/SkeletonFused at 30 Hz on
/// rt/tandem/skeleton_fused; a child process (`dds-perf --role sub`) takes both topics and
/// measures, per sample, the latency from the push (CLOCK_MONOTONIC at the stage, carried in
/// the header stamp) to its take, and the losses (the sequence number rides in position[0]
/// and in the skeleton's age field). Prints sent, received, lost, latency p50/p90/p99/max,
/// and the executor's overruns and wake-up lateness. --reliable makes both streams reliable
/// (keep last 1000) to check that nothing is lost; the default is the cell's state QoS (best
/// effort; the reader keeps the last 100 so that a late take does not count as a loss).

#include <optional>

#include <CLI/CLI.hpp>

namespace tandem::app {

void add_dds_perf_command(CLI::App& cli);
std::optional<int> run_dds_perf_command();

}  // namespace tandem::app
