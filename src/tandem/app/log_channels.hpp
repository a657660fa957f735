#pragma once
/// The channels of a run's log (docs/live-view.md, "Channels"): their ids, topics, schema names
/// and JSON Schema texts, and the encoders of the tandem.* messages. The foxglove.* messages
/// are built by foxglove_scene.hpp. Ids are fixed so a log and a live stream agree.
/// Not real-time: builds strings and JSON.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/runtime/log_channel.hpp"

namespace tandem::app {

enum class Topic : std::uint16_t {
  scene = 1,         ///< /scene, foxglove.SceneUpdate
  tf = 2,            ///< /tf, foxglove.FrameTransforms
  capsules = 3,      ///< /capsules, tandem.Capsules
  safety_plot = 4,   ///< /plot/safety, tandem.SafetyPlot
  interaction = 5,   ///< /plot/interaction, tandem.InteractionPlot
  intention = 6,     ///< /plot/intention, tandem.Intention
  schedule = 7,      ///< /schedule, tandem.Schedule
  events = 8,        ///< /events, tandem.Event
  signals = 9,       ///< /plot/signals, tandem.Signals: every column of signals.csv
};

/// The channel of a topic with its schema. For Topic::signals use signals_channel().
runtime::LogChannel log_channel(Topic topic);
/// /plot/signals with a schema naming these columns (each a number, or null for NaN).
runtime::LogChannel signals_channel(const std::vector<std::string>& columns);

/// Cell time (s since the run's start) as log time (ns, rounded; negative or NaN give 0).
std::uint64_t log_time_ns(double t_s);

/// A value as the run's CSV files print it ("{:.9g}", read back), so a plot message and its
/// CSV row hold the same number; NaN and infinities (CSV "nan") become null.
nlohmann::json csv_number(double v);

/// /plot/safety: {"t", "clearance_m", "clearance_mujoco_m", "d_s_m", "rate", "mode"} (s, m, m, m,
/// [0, 1], SafetyMode as a number); NaN (a run without the column) becomes null.
nlohmann::json safety_plot_message(double t_s, double clearance_m, double clearance_mujoco_m, double d_s_m,
                                   double rate, double mode);

/// /events: {"t", "kind", "text"}.
nlohmann::json event_message(double t_s, const std::string& kind, const std::string& text);

}  // namespace tandem::app
