#include "tandem/app/run_log.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tandem/runtime/mcap_reader.hpp"

namespace tandem::app {
namespace {

std::filesystem::path temp(const char* name) {
  return std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_run_log_" + name);
}

std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

TEST(RunLog, SignalsEqualTheirCsvRowsAndComeBackInTimeOrder) {
  runtime::Recorder rec({"t", "psi", "tank_energy"}, 16);
  for (int i = 0; i < 10; ++i) {
    const double row[] = {0.002 * i, std::sin(0.7 * i) * 1234.56789123, i == 3 ? NAN : 1.0 / 3.0 + i};
    rec.add_row(row, 3);
  }
  rec.commit();
  const auto csv = temp("signals.csv");
  rec.write_csv(csv);
  runtime::EventLog events(8);
  events.add(0.0105, "overrun", "", 0.0007);
  events.add(0.001, "fault", "joint_limit");

  RunLog log;
  log.set_metadata("scenario", "unit");
  log.add_events(events);  // channel by channel: events first, then signals
  log.add_signals(rec, {{{"psi", "psi"}, {"tank_j", "tank_energy"}}, {{"epsilon", 0.25}}}, 0.0);  // every row
  const auto file = temp("run.mcap");
  const std::uint64_t size = log.write_mcap(file);
  EXPECT_EQ(size, std::filesystem::file_size(file));

  const runtime::McapReader r(file);
  EXPECT_EQ(r.metadata("tandem").at("scenario"), "unit");
  ASSERT_NE(r.find_channel("/plot/signals"), nullptr);
  ASSERT_NE(r.find_channel("/plot/interaction"), nullptr);
  ASSERT_NE(r.find_channel("/events"), nullptr);
  const auto messages = r.messages();
  ASSERT_EQ(messages.size(), 10u + 10u + 2u);
  for (std::size_t i = 1; i < messages.size(); ++i) EXPECT_LE(messages[i - 1].log_time_ns, messages[i].log_time_ns);

  const auto rows = csv_rows(csv);
  ASSERT_EQ(rows.size(), 11u);
  std::size_t row = 1;
  const auto signals_id = r.find_channel("/plot/signals")->id;
  const auto interaction_id = r.find_channel("/plot/interaction")->id;
  std::vector<std::string> event_kinds;
  for (const auto& m : messages) {
    const auto j = nlohmann::json::parse(m.data);
    if (m.channel == signals_id) {
      ASSERT_LT(row, rows.size());
      for (std::size_t c = 0; c < 3; ++c) {
        const auto& v = j.at(rec.channels()[c]);
        // The same number as the CSV prints: its text, read back, printed again, is that text.
        EXPECT_EQ(v.is_null() ? "nan" : fmt::format("{:.9g}", v.get<double>()), rows[row][c]) << row << " " << c;
      }
      EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(std::llround(std::stod(rows[row][0]) * 1e9)));
      ++row;
    } else if (m.channel == interaction_id) {
      EXPECT_EQ(j.at("epsilon"), 0.25);
      EXPECT_TRUE(j.contains("psi") && j.contains("tank_j"));
      EXPECT_FALSE(j.contains("inertia"));  // absent: the run has no such column
    } else {
      event_kinds.push_back(j.at("kind"));
    }
  }
  EXPECT_EQ(row, rows.size());
  EXPECT_EQ(event_kinds, (std::vector<std::string>{"fault", "overrun"}));  // by time, not by order added
}

TEST(RunLog, PeriodPickerTakesTheFirstRowOfEachPeriod) {
  PeriodPicker every(0.02);
  std::vector<int> taken;
  double t = 0.0;
  for (int i = 0; i < 500; ++i, t += 0.002)  // 500 Hz rows as a simulation sums them
    if (every.take(t)) taken.push_back(i);
  ASSERT_EQ(taken.size(), 50u);
  for (std::size_t k = 0; k < taken.size(); ++k) EXPECT_EQ(taken[k], static_cast<int>(10 * k));
  PeriodPicker all(0.0);
  EXPECT_TRUE(all.take(0.0) && all.take(0.0) && all.take(1e-9));
}

/// What a live sink got.
struct SeenSink : runtime::LogSink {
  std::vector<std::uint16_t> channels;
  std::vector<runtime::LogMessage> messages;
  void add_channel(const runtime::LogChannel& c) override { channels.push_back(c.id); }
  void write(const runtime::LogMessage& m) override { messages.push_back(m); }
};

TEST(RunLog, ForwardsChannelsBeforeAndAfterAndEveryMessageAsItIsAdded) {
  RunLog log;
  log.add_channel(log_channel(Topic::safety_plot));  // before forward_to: sent by it
  SeenSink sink;
  log.forward_to(&sink, /*keep=*/false);
  log.add_channel(log_channel(Topic::events));
  log.add_channel(log_channel(Topic::events));  // once
  log.add(Topic::events, 0.5, event_message(0.5, "mode", "ok"));
  log.add(Topic::safety_plot, 0.25, {{"t", 0.25}});
  EXPECT_EQ(sink.channels, (std::vector<std::uint16_t>{4, 8}));
  ASSERT_EQ(sink.messages.size(), 2u);
  EXPECT_EQ(sink.messages[0].channel, 8);  // in the order added, not sorted: it is live
  EXPECT_EQ(sink.messages[0].log_time_ns, 500'000'000u);
  EXPECT_EQ(sink.messages[1].data, R"({"t":0.25})");
  EXPECT_EQ(log.size(), 0u);  // keep = false
  log.forward_to(nullptr);
  log.add(Topic::events, 1.0, event_message(1.0, "mode", "stop"));
  EXPECT_EQ(sink.messages.size(), 2u);
  EXPECT_EQ(log.size(), 1u);
}

TEST(RunLog, RefusesAMessageOnAChannelNotAdded) {
  RunLog log;
  EXPECT_THROW(log.add(Topic::scene, 0.0, nlohmann::json::object()), std::logic_error);
}

}  // namespace
}  // namespace tandem::app
