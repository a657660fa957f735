// BM_ExecutorTick: the real-time executor's own work per period, without the sleep:
// FakeDriver read, a pipeline of 6 empty stages (the cell's length), the watchdog check, write.
// Target (issue 17): <= 2 us.
// BM_LatestPublishRead: one write and one fresh read of a Latest<T> mailbox (a rate group's
// value crossing to the 1 kHz loop), on one thread: the copies and the two atomic exchanges;
// T is a joint vector (6 joints) and a 1 KiB struct (about a skeleton frame).
#include <array>
#include <cstdint>

#include <benchmark/benchmark.h>

#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/null_stage.hpp"
#include "tandem/runtime/realtime_executor.hpp"

namespace {

using namespace tandem;

void BM_ExecutorTick(benchmark::State& st) {
  runtime::FakeDriverParams dp;
  dp.dof = 6;
  dp.period = 0.001;
  runtime::FakeDriver driver(dp);
  std::array<runtime::NullStage, 6> stages;
  runtime::Pipeline pipeline;
  for (auto& s : stages) pipeline.add(s);
  runtime::RealtimeExecutorParams ep;
  ep.lock_memory = false;
  ep.fifo_priority = 0;
  runtime::RealtimeExecutor exec(driver, pipeline, ep);
  exec.reset(JointVec::Zero(6));
  for (auto _ : st) exec.run_one_period();
  benchmark::DoNotOptimize(driver.last_command());
}
BENCHMARK(BM_ExecutorTick);

template <class T>
void BM_LatestPublishRead(benchmark::State& st, T value) {
  runtime::Latest<T> box(value);
  T out = value;
  for (auto _ : st) {
    box.write(value);
    benchmark::DoNotOptimize(box.read(out));
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(out);
}
BENCHMARK_CAPTURE(BM_LatestPublishRead, joints6, JointVec(JointVec::Constant(6, 0.5)));
BENCHMARK_CAPTURE(BM_LatestPublishRead, frame_1kib, std::array<double, 128>{});

}  // namespace
