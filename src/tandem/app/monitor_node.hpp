#pragma once
/// `tandem node monitor`: watches a running cell on DDS and prints one status line per second
/// (wall clock): the cell time (rt/clock), the rate of each stream the nodes publish
/// (rt/joint_states, rt/tandem/body_capsules, rt/tandem/skeleton_fused; samples per wall
/// second), whether the person is known (on this second's capsules), how many writers of each are alive (liveliness: a
/// killed node drops out once its lease runs out) and the malformed samples dropped. It only
/// reads (best-effort readers match the nodes' best-effort and reliable writers alike).

#include <iosfwd>

#include "tandem/app/node_topics.hpp"

namespace tandem::app {

struct MonitorOptions {
  double seconds = 10.0;  ///< how long to watch, s of wall time (> 0)
  bool json = false;      ///< one JSON object per line instead of text
};

/// Returns 0. ConfigError for a bad --seconds.
int run_monitor_node(const NodeOptions& n, const MonitorOptions& m, std::ostream& out);

}  // namespace tandem::app
