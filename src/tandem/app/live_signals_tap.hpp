#pragma once
/// `--live` for the runners whose log is a signals recorder (demo, walk-through, coaching): a
/// RecorderTap thread turns each row the loop commits into the messages run.mcap gets for it
/// (SignalsRows: /plot/signals, /plot/interaction; SignalsScene: /scene, /tf, /capsules) and
/// writes them to the live sink; the loop is untouched. /events are not streamed (the event
/// log is read after the run; run.mcap has them). Stops and sends the rows left when destroyed:
/// destroy it after the loop committed its last row.

#include "tandem/app/run_log.hpp"
#include "tandem/app/run_mcap.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/runtime/log_channel.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/recorder_tap.hpp"

namespace tandem::app {

class LiveSignalsTap {
 public:
  /// `signals` must hold every row of the run (no RecorderWriter) and outlive the tap.
  LiveSignalsTap(runtime::LogSink& sink, const Scenario& s, const runtime::Recorder& signals,
                 const InteractionFields& fields);
  ~LiveSignalsTap();
  LiveSignalsTap(const LiveSignalsTap&) = delete;
  LiveSignalsTap& operator=(const LiveSignalsTap&) = delete;

 private:
  RunLog log_;
  SignalsRows rows_;
  SignalsScene scene_;
  runtime::RecorderTap tap_;
};

}  // namespace tandem::app
