#pragma once
/// A run's log channels, collected after the run (or off the real-time loop) and written as
/// run.mcap: the shared helper every runner uses. Messages may be added channel by channel;
/// write_mcap() hands them to the MCAP writer in log-time order (stable: equal times keep the
/// order they were added), so each chunk covers one stretch of time and a viewer seeks by it.
/// Not real-time.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/app/log_channels.hpp"
#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/log_channel.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

/// signals.csv columns that feed /plot/interaction: field name ("psi", "tank_j", "inertia",
/// "stiffness", ...) -> column name; `constants` are fields with one value (e.g. "epsilon").
struct InteractionFields {
  std::vector<std::pair<std::string, std::string>> columns;
  std::vector<std::pair<std::string, double>> constants;
};

/// Picks, from rows stamped with increasing times, the first row at or after each multiple of
/// a period (e.g. 50 Hz frames from 500 Hz rows).
class PeriodPicker {
 public:
  explicit PeriodPicker(double period_s) : period_(period_s) {}
  bool take(double t_s);

 private:
  double period_;
  double next_ = -1e300;
};

class RunLog;

/// What RunLog::add_signals() writes, one row at a time (a live tap calls row() as rows are
/// committed; add_signals() for every row after the run).
class SignalsRows {
 public:
  /// Adds the channels to `log`; `columns` are the recorder's (one named "t", s).
  SignalsRows(RunLog& log, const std::vector<std::string>& columns, const InteractionFields& fields = {},
              double signals_period_s = 0.02);
  void row(const runtime::Recorder& signals, std::size_t i);

 private:
  RunLog& log_;
  std::vector<std::string> columns_;
  std::size_t t_ = 0;
  std::vector<std::pair<std::string, std::size_t>> mapped_;
  std::vector<std::pair<std::string, double>> constants_;
  bool interaction_ = false;
  PeriodPicker every_;
};

class RunLog {
 public:
  /// Adds the channel once (a second call with the same id is ignored).
  void add_channel(const runtime::LogChannel& channel);
  bool has_channel(Topic topic) const;
  /// A message on a channel added before; t in s of cell time.
  void add(Topic topic, double t_s, const nlohmann::json& message);
  /// /events: one message per stored event ("kind", text "detail" and the value if not 0).
  void add_events(const runtime::EventLog& events);
  /// /plot/interaction: one message per row of a signals.csv recorder (column "t" is the time)
  /// when `fields` name columns of it; /plot/signals: the whole row (every column) every
  /// `signals_period_s` (0: every row; the default 50 Hz keeps a 500 Hz run's log small).
  void add_signals(const runtime::Recorder& signals, const InteractionFields& fields = {},
                   double signals_period_s = 0.02);
  /// The MCAP metadata record "tandem" (scenario, method, seed, person, ...).
  void set_metadata(const std::string& key, const std::string& value) { metadata_[key] = value; }

  /// Every channel and message to a sink, messages in log-time order.
  void replay(runtime::LogSink& sink) const;
  /// Writes the log as an MCAP file; returns its size in bytes. std::runtime_error naming the
  /// path on failure.
  std::uint64_t write_mcap(const std::filesystem::path& path) const;

  std::size_t size() const { return messages_.size(); }
  const std::vector<runtime::LogChannel>& channels() const { return channels_; }

  /// A live stream (`tandem run --live`): the channels added so far go to `sink` now, and
  /// every channel and message added from now on as it is added (not owned; null: none);
  /// `keep` false: messages go only there, not kept.
  void forward_to(runtime::LogSink* sink, bool keep = true);

 private:
  runtime::LogSink* forward_ = nullptr;
  bool keep_ = true;
  std::vector<runtime::LogChannel> channels_;
  std::vector<runtime::LogMessage> messages_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace tandem::app
