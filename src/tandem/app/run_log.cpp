#include "tandem/app/run_log.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/runtime/mcap_writer.hpp"

namespace tandem::app {

bool PeriodPicker::take(double t_s) {
  if (t_s < next_ - 1e-9) return false;  // 1 ns of slack: row times are sums of periods
  next_ = period_ > 0.0 ? (std::floor(t_s / period_ + 1e-6) + 1.0) * period_ : t_s;
  return true;
}

void RunLog::add_channel(const runtime::LogChannel& channel) {
  for (const auto& c : channels_)
    if (c.id == channel.id) return;
  channels_.push_back(channel);
  if (forward_) forward_->add_channel(channel);
}

void RunLog::forward_to(runtime::LogSink* sink, bool keep) {
  forward_ = sink;
  keep_ = keep;
  if (forward_)
    for (const auto& c : channels_) forward_->add_channel(c);
}

bool RunLog::has_channel(Topic topic) const {
  const auto id = static_cast<std::uint16_t>(topic);
  return std::any_of(channels_.begin(), channels_.end(), [&](const auto& c) { return c.id == id; });
}

void RunLog::add(Topic topic, double t_s, const nlohmann::json& message) {
  if (!has_channel(topic))
    throw std::logic_error(fmt::format("RunLog: a message on channel {} before the channel", static_cast<int>(topic)));
  runtime::LogMessage m{static_cast<std::uint16_t>(topic), log_time_ns(t_s), message.dump()};
  if (forward_) forward_->write(m);
  if (keep_) messages_.push_back(std::move(m));
}

void RunLog::add_events(const runtime::EventLog& events) {
  add_channel(log_channel(Topic::events));
  for (std::size_t i = 0; i < events.size(); ++i) {
    const runtime::Event& e = events[i];
    std::string text = e.detail;
    if (e.value != 0.0) text += fmt::format("{}{}", text.empty() ? "" : " ", e.value);
    add(Topic::events, e.time, event_message(e.time, e.kind, text));
  }
}

namespace {
std::size_t column_index(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range("signals: no column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}
}  // namespace

SignalsRows::SignalsRows(RunLog& log, const std::vector<std::string>& columns, const InteractionFields& fields,
                         double signals_period_s)
    : log_(log), columns_(columns), t_(column_index(columns, "t")), constants_(fields.constants), every_(signals_period_s) {
  log_.add_channel(signals_channel(columns_));
  for (const auto& [field, column] : fields.columns) mapped_.emplace_back(field, column_index(columns_, column));
  interaction_ = !mapped_.empty() || !constants_.empty();
  if (interaction_) log_.add_channel(log_channel(Topic::interaction));
}

void SignalsRows::row(const runtime::Recorder& signals, std::size_t i) {
  const double time = signals.at(i, t_);
  if (every_.take(time)) {
    nlohmann::json row = nlohmann::json::object();
    for (std::size_t c = 0; c < columns_.size(); ++c) row[columns_[c]] = csv_number(signals.at(i, c));
    log_.add(Topic::signals, time, row);
  }
  if (!interaction_) return;
  nlohmann::json m = {{"t", csv_number(time)}};
  for (const auto& [field, c] : mapped_) m[field] = csv_number(signals.at(i, c));
  for (const auto& [field, v] : constants_) m[field] = csv_number(v);
  log_.add(Topic::interaction, time, m);
}

void RunLog::add_signals(const runtime::Recorder& signals, const InteractionFields& fields,
                         double signals_period_s) {
  SignalsRows rows(*this, signals.channels(), fields, signals_period_s);
  for (std::size_t i = 0; i < signals.rows(); ++i) rows.row(signals, i);
}

void RunLog::replay(runtime::LogSink& sink) const {
  for (const auto& c : channels_) sink.add_channel(c);
  std::vector<std::size_t> order(messages_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return messages_[a].log_time_ns < messages_[b].log_time_ns;
  });
  for (std::size_t i : order) sink.write(messages_[i]);
}

std::uint64_t RunLog::write_mcap(const std::filesystem::path& path) const {
  runtime::McapWriter writer(path);
  if (!metadata_.empty()) writer.add_metadata("tandem", metadata_);
  replay(writer);
  writer.close();
  return writer.bytes_written();
}

}  // namespace tandem::app
