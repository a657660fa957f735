#include "tandem/app/live_signals_tap.hpp"

namespace tandem::app {

LiveSignalsTap::LiveSignalsTap(runtime::LogSink& sink, const Scenario& s, const runtime::Recorder& signals,
                               const InteractionFields& fields)
    : rows_(log_, signals.channels(), fields),
      scene_(log_, s, signals.channels()),
      tap_(signals, [this](const runtime::Recorder& r, std::size_t i) {
        rows_.row(r, i);
        scene_.row(r, i);
      }) {
  log_.forward_to(&sink, /*keep=*/false);  // advertises the channels added above
  tap_.start();
}

LiveSignalsTap::~LiveSignalsTap() { tap_.stop(); }

}  // namespace tandem::app
