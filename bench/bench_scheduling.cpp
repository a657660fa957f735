// BM_ScheduleSchindler: layer 1 (MILP of thesis eq. 7.1 with timed disjunctive sequencing) on
// the elevator-panel task model, solved to proven optimality.
// BM_Replan/<model>: budgeted layer-1 re-plan (0.1 s, replan_schedule) of each shipped task
// model at 10 % of its optimal plan, the running human tasks 50 % late and the robot's next task
// failed; BM_ReplanFullSolve/<model>: today's re-plan, solve_schedule() to proven optimality,
// on the same context; BM_FullSolveCycle/<model>: solve_schedule() of the whole cycle from t = 0.
// One solve per repetition: median = p50, and the max.
// BM_OeDtwUpdate: one open-end DTW column update against a 1000-sample 3-D reference.
#include <algorithm>
#include <random>

#include <benchmark/benchmark.h>

#include "tandem/model/data_paths.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"
#include "tandem/scheduling/oe_dtw.hpp"
#include "tandem/scheduling/replan.hpp"
#include "tandem/scheduling/test/random_model.hpp"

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

constexpr const char* kShippedTaskModels[] = {"elevator-panel", "counterweight-line",
                                              "material-loading"};

struct ReplanSetup {
  scheduling::TaskModel model;
  scheduling::Schedule plan;  // proven optimal plan of the whole cycle (the plan in force)
  scheduling::PlanContext ctx;
};

const ReplanSetup& replan_setup(int which) {
  static ReplanSetup setups[3];
  static bool ready[3] = {false, false, false};
  const auto k = static_cast<std::size_t>(which);
  if (!ready[k]) {
    setups[k].model = scheduling::load_task_model(model::data_dir() / "scenarios/tasks" /
                                                  (std::string(kShippedTaskModels[k]) + ".yaml"));
    setups[k].plan = scheduling::solve_schedule(setups[k].model);
    setups[k].ctx =
        scheduling::testing::overrun_and_robot_failure(setups[k].model, setups[k].plan, 0.1);
    ready[k] = true;
  }
  return setups[k];
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

void BM_Replan(benchmark::State& st) {
  const ReplanSetup& c = replan_setup(static_cast<int>(st.range(0)));
  scheduling::ReplanResult r;
  for (auto _ : st) {
    r = scheduling::replan_schedule(c.model, c.ctx, c.plan);
    benchmark::DoNotOptimize(r);
  }
  if (!r.schedule.feasible() ||
      !scheduling::schedule_violations(c.model, r.schedule, c.ctx).empty())
    st.SkipWithError("invalid re-plan");
  st.SetLabel(kShippedTaskModels[st.range(0)]);
  st.counters["objective"] = r.objective;
  st.counters["incumbent"] = r.incumbent_objective;
  st.counters["bound"] = r.best_bound;
  st.counters["gap_pct"] = 100.0 * r.relative_gap;
  st.counters["proven"] = r.proven_optimal ? 1.0 : 0.0;
  st.counters["nodes"] = static_cast<double>(r.nodes);
}
BENCHMARK(BM_Replan)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(20)
    ->ComputeStatistics("max", max_of)
    ->ReportAggregatesOnly(true);

void BM_ReplanFullSolve(benchmark::State& st) {
  const ReplanSetup& c = replan_setup(static_cast<int>(st.range(0)));
  scheduling::Schedule s;
  for (auto _ : st) {
    s = scheduling::solve_schedule(c.model, c.ctx);
    benchmark::DoNotOptimize(s);
  }
  if (!s.proven_optimal) st.SkipWithError("not proven optimal");
  st.SetLabel(kShippedTaskModels[st.range(0)]);
  st.counters["objective"] = s.objective;
  st.counters["nodes"] = static_cast<double>(s.nodes);
}
BENCHMARK(BM_ReplanFullSolve)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(10)
    ->ComputeStatistics("max", max_of)
    ->ReportAggregatesOnly(true);

void BM_FullSolveCycle(benchmark::State& st) {
  const ReplanSetup& c = replan_setup(static_cast<int>(st.range(0)));
  scheduling::Schedule s;
  for (auto _ : st) {
    s = scheduling::solve_schedule(c.model);
    benchmark::DoNotOptimize(s);
  }
  if (!s.proven_optimal) st.SkipWithError("not proven optimal");
  st.SetLabel(kShippedTaskModels[st.range(0)]);
  st.counters["objective"] = s.objective;
  st.counters["nodes"] = static_cast<double>(s.nodes);
}
BENCHMARK(BM_FullSolveCycle)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(5)
    ->ComputeStatistics("max", max_of)
    ->ReportAggregatesOnly(true);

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
