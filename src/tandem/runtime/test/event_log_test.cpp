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

TEST(EventLog, FirstListsOnlyTheAskedKindInOrderUpToTheCount) {
  EventLog log(8);
  log.add(0.5, "overrun", "", 0.002);
  log.add(1.25, "controller_fault", "interlock");
  log.add(1.5, "driver_fault", "timeout");
  log.add(2.0, "controller_fault", "ik_failed");
  log.add(2.0004, "controller_fault", "bad_wrench");
  EXPECT_EQ(log.first("controller_fault", 2), "interlock at 1.250 s, ik_failed at 2.000 s");
  EXPECT_EQ(log.first("controller_fault", 5),
            "interlock at 1.250 s, ik_failed at 2.000 s, bad_wrench at 2.000 s");
  EXPECT_EQ(log.first("watchdog_stop", 5), "");
  EXPECT_EQ(log.first("controller_fault", 0), "");
}

}  // namespace
}  // namespace tandem::runtime
