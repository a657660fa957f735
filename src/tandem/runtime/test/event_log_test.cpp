#include "tandem/runtime/event_log.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tandem::runtime {
namespace {

// Full: later events are counted, not stored, and the CSV says how many were dropped.
TEST(EventLog, KeepsTheFirstEventsAndTheCsvCountsTheDropped) {
  EventLog log(2);
  log.add(0.5, "fault_start", "nan_q");
  log.add(0.75, "fault_clear", "nan_q", 1.0);
  log.add(1.0, "overrun", "", 0.002);
  EXPECT_EQ(log.size(), 2u);
  EXPECT_EQ(log.total(), 3u);
  const auto path = std::filesystem::temp_directory_path() / "tandem_event_log_test.csv";
  log.write_csv(path);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "time,kind,detail,value");
  EXPECT_EQ(lines[1], "0.500000,fault_start,nan_q,0");
  EXPECT_EQ(lines[2], "0.750000,fault_clear,nan_q,1");
  EXPECT_EQ(lines[3], ",dropped,,1");
  EXPECT_THROW(log.write_csv("/nonexistent-dir/events.csv"), std::runtime_error);
}

}  // namespace
}  // namespace tandem::runtime
