// BM_ScheduleSchindler: layer 1 (MILP of thesis eq. 7.1 with timed disjunctive sequencing) on
// the elevator-panel task model, solved to proven optimality.
// BM_OeDtwUpdate: one open-end DTW column update against a 1000-sample 3-D reference.
#include <random>

#include <benchmark/benchmark.h>

#include "tandem/model/data_paths.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"
#include "tandem/scheduling/oe_dtw.hpp"

namespace {

using namespace tandem;

void BM_ScheduleSchindler(benchmark::State& st) {
  const auto m =
      scheduling::load_task_model(model::data_dir() / "scenarios/tasks/elevator-panel.yaml");
  scheduling::MilpStats stats;
  bool optimal = true;
  double objective = 0.0;
  long nodes = 0;
  for (auto _ : st) {
    const scheduling::Schedule s = scheduling::solve_schedule(m, {}, {}, &stats);
    optimal = optimal && s.proven_optimal;
    objective = s.objective;
    nodes = s.nodes;
    // (DoNotOptimize on the local double garbled it with GCC 12 + benchmark 1.7: pass the result)
    benchmark::DoNotOptimize(s);
  }
  if (!optimal) st.SkipWithError("not proven optimal");
  st.counters["tasks"] = m.task_count();
  st.counters["binaries"] = stats.binaries;
  st.counters["rows"] = stats.rows;
  st.counters["objective"] = benchmark::Counter(objective);
  st.counters["nodes"] = benchmark::Counter(static_cast<double>(nodes));
}
BENCHMARK(BM_ScheduleSchindler)->Unit(benchmark::kMillisecond);

void BM_OeDtwUpdate(benchmark::State& st) {
  // 1000-sample 3-D reference (a random walk of hand positions); queries from the same walk.
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 0.01);
  std::vector<Vec3> ref(1000);
  std::vector<double> t(1000);
  Vec3 p = Vec3::Zero();
  for (std::size_t j = 0; j < ref.size(); ++j) {
    p += Vec3(g(rng), g(rng), g(rng));
    ref[j] = p;
    t[j] = 0.01 * static_cast<double>(j);
  }
  scheduling::OeDtw dtw(ref, t);
  scheduling::OeDtwEstimate e;
  std::size_t k = 0;
  for (auto _ : st) {
    if (k == 1000) dtw.reset(), k = 0;  // one execution is at most as long as a reference
    dtw.update(ref[k], 0.01 * static_cast<double>(k), e);
    ++k;
    benchmark::DoNotOptimize(e.remaining);
  }
}
BENCHMARK(BM_OeDtwUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
