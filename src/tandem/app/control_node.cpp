#include "tandem/app/control_node.hpp"

#include <fstream>
#include <optional>
#include <stdexcept>

#include "tandem/app/dds_run.hpp"
#include "tandem/app/scheduler_link.hpp"
#include "tandem/app/tracking_link.hpp"
#include "tandem/core/config.hpp"

namespace tandem::app {

namespace {

/// The assembly cell: everything but layers 1 and 2, which the scheduler node answers for.
ControlNodeResult run_cell_control_node(const Scenario& s, RunOptions o, const NodeOptions& n) {
  const runtime::DdsParticipant participant(node_dds_params(n));
  SchedulerNodeLink link(participant, n, s.cell.seed);
  auto events = make_cell_event_publisher(participant, s, n.lease, true, false);
  link.wait_for_scheduler();
  o.cell_scheduler = &link;
  o.cell_events = events.get();
  if (!n.lockstep) o.pace = n.pace;  // the wall clock (times --pace): the scheduler answers in its own time
  ControlNodeResult r;
  r.run = run_scenario(s, o);
  events->stop();
  link.end();
  r.node = link.summary();
  r.node["events_published"] = events->events_published();
  std::ofstream(r.run.folder / "node.json") << r.node.dump(2) << "\n";
  if (link.failed()) throw std::runtime_error(link.failure());
  return r;
}

}  // namespace

ControlNodeResult run_control_node(const Scenario& s, RunOptions o, const NodeOptions& n) {
  check(n);
  if (s.type == "cell_assembly") return run_cell_control_node(s, std::move(o), n);
  if (s.type != "safety")
    throw ConfigError(s.source_file.string(), "type", s.type,
                      "a safety or cell_assembly scenario (tandem node runs the safety cell or the assembly cell)");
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
