#pragma once
/// A controller's fault events (interaction::WalkthroughController, CoachingController: fixed
/// arrays of {time, event}) into the cell's runtime::EventLog, so a run's events.csv and its
/// failed-check lines come from one log.

#include <cstddef>

#include "tandem/runtime/event_log.hpp"

namespace tandem::app {

/// The kind of the events posted from the walk-through and guiding controllers.
inline constexpr const char* kControllerFaultEvent = "controller_fault";

/// Posts the controller's stored events from `posted` on (then `posted` is their count); each
/// once, with the event's static name as the detail. The time is the controller's own clock
/// (the sum of the periods it was given, counted before the event; one period after the cell's
/// time of the same cycle, and it does not count periods the driver skipped), as its event()
/// has it and as the runners' failed-check lines always printed it. Real-time safe; nothing
/// without a log.
template <class Controller>
void post_new_events(const Controller& controller, std::size_t& posted, runtime::EventLog* log,
                     const char* kind) noexcept {
  for (; log && posted < controller.stored_events(); ++posted) {
    const auto& e = controller.event(posted);
    log->add(e.time, kind, to_string(e.event).data());
  }
}

}  // namespace tandem::app
