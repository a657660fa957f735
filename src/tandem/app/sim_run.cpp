#include "tandem/app/sim_run.hpp"

#include "tandem/app/progress_bar.hpp"

namespace tandem::app {

runtime::SimRunStats run_with_progress(runtime::SimRig& rig, const JointVec& q0, const std::string& label,
                                       bool progress, double expected_time, long max_steps,
                                       std::function<bool()> done, long progress_every,
                                       double pace, runtime::JitterHistogram* lateness) {
  ProgressBar bar(label, progress);
  runtime::SimRunLimits limits;
  limits.max_steps = max_steps;
  limits.done = std::move(done);
  limits.expected_time = expected_time;
  limits.progress_every = progress_every;
  limits.progress = [&](double f) { bar.update(f); };
  limits.pace = pace;
  limits.lateness = lateness;
  const runtime::SimRunStats stats = rig.run(q0, limits);
  bar.finish();
  return stats;
}

}  // namespace tandem::app
