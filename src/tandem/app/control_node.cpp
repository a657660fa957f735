#include "tandem/app/control_node.hpp"

#include <fstream>
#include <optional>
#include <stdexcept>

#include "tandem/app/dds_run.hpp"
#include "tandem/app/tracking_link.hpp"
#include "tandem/core/config.hpp"

namespace tandem::app {

ControlNodeResult run_control_node(const Scenario& s, RunOptions o, const NodeOptions& n) {
  check(n);
  if (s.type != "safety")
    throw ConfigError(s.source_file.string(), "type", s.type,
                      "a safety scenario (tandem node runs the safety cell)");
  const runtime::DdsParticipant participant(node_dds_params(n));
  TrackingLink link(participant, s.safety, n);
  std::optional<DdsRunPublisher> state;
  if (!n.lockstep) {
    DdsRunOptions d;
    d.enabled = true;
    d.domain = participant.domain_id();
    d.config = n.config;
    d.rate = n.state_rate;
    d.lease = n.lease;
    state.emplace(s, d);
    o.stages_after.push_back(&state->tap());
    o.pace = 1.0;  // the wall clock: the tracking node follows rt/clock
  }
  link.wait_for_tracking();
  o.safety_tracking = &link;
  ControlNodeResult r;
  r.run = run_scenario(s, o);
  if (state) state->stop();
  link.end();
  r.node = link.summary();
  if (state) r.node["state"] = state->summary();
  std::ofstream(r.run.folder / "node.json") << r.node.dump(2) << "\n";
  if (link.failed()) throw std::runtime_error(link.failure());
  return r;
}

}  // namespace tandem::app
