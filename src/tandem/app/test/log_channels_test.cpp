#include "tandem/app/log_channels.hpp"

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace tandem::app {
namespace {

TEST(LogChannels, EveryTopicHasItsSchemaTitledByItsSchemaName) {
  for (Topic t : {Topic::scene, Topic::tf, Topic::capsules, Topic::safety_plot, Topic::interaction, Topic::intention,
                  Topic::schedule, Topic::events}) {
    const runtime::LogChannel c = log_channel(t);
    EXPECT_EQ(c.id, static_cast<std::uint16_t>(t));
    EXPECT_EQ(c.topic.front(), '/');
    EXPECT_EQ(c.schema_encoding, "jsonschema");
    EXPECT_EQ(c.message_encoding, "json");
    const auto schema = nlohmann::json::parse(c.schema);
    EXPECT_EQ(schema.at("title"), c.schema_name) << c.topic;
    EXPECT_EQ(schema.at("type"), "object");
    EXPECT_TRUE(schema.at("required").is_array()) << c.topic;
  }
  EXPECT_THROW(log_channel(Topic::signals), std::invalid_argument);
  const auto signals = nlohmann::json::parse(signals_channel({"t", "psi"}).schema);
  EXPECT_EQ(signals.at("required"), nlohmann::json::array({"t", "psi"}));
}

TEST(LogChannels, NumbersAreTheCsvsNumbers) {
  for (double v : {0.0, 1.0 / 3.0, -1234.567890123, 6.02214076e23, 3.011011043210987}) {
    const double got = csv_number(v).get<double>();
    EXPECT_EQ(fmt::format("{:.9g}", got), fmt::format("{:.9g}", v));
    EXPECT_LE(std::abs(got - v), 5e-9 * std::abs(v));
  }
  EXPECT_TRUE(csv_number(NAN).is_null());
  EXPECT_TRUE(csv_number(INFINITY).is_null());
  EXPECT_EQ(log_time_ns(0.02), 20'000'000u);
  EXPECT_EQ(log_time_ns(16.0), 16'000'000'000u);
  EXPECT_EQ(log_time_ns(-1.0), 0u);
  EXPECT_EQ(log_time_ns(NAN), 0u);
  EXPECT_EQ(event_message(1.23456789, "fault", "x").at("t"), 1.234568);  // events.csv: 6 decimals
}

}  // namespace
}  // namespace tandem::app
