#pragma once
/// Where a safety run's tracked person comes from when it is not the in-process tracking stage:
/// `tandem node control` takes it from the tracking node over DDS (tracking_link.hpp). The
/// safety runner asks for one stage per run (method x person) and puts it where the tracking
/// stage would be; the stage writes the person into the safety stage's mailbox each period.

#include <memory>

#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::app {

/// One run of a safety scenario, as the runner numbers them (methods in order, each over its
/// people).
struct SafetyRunInfo {
  int run = 0;              ///< 0, 1, ... in the runner's order
  int seed = 0;             ///< the person
  bool true_radii = false;  ///< the method needs the capsules with the true radii too (SSM)
};

class SafetyTrackingSource {
 public:
  virtual ~SafetyTrackingSource() = default;
  /// Not real-time (called before the run). The stage must outlive nothing but the run.
  virtual std::unique_ptr<runtime::Stage> make_stage(const SafetyRunInfo& run,
                                                     runtime::Latest<TrackedPerson>& out) = 0;
};

}  // namespace tandem::app
