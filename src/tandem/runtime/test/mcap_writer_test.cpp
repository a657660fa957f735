#include "tandem/runtime/mcap_writer.hpp"

#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "tandem/runtime/crc32.hpp"
#include "tandem/runtime/test/mcap_test_log.hpp"
#include "tandem/runtime/test/test_files.hpp"

namespace tandem::runtime {
namespace {

std::uint64_t u64_at(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

std::uint32_t u32_at(const std::string& s, std::size_t at) {
  return static_cast<std::uint32_t>(u64_at(s.substr(at, 4) + std::string(4, '\0'), 0));
}

TEST(McapWriter, MagicHeaderAndFooterBytes) {
  const auto path = test_files::temp("known.mcap");
  mcap_test::write_log(path, 10, 1 << 20);
  const std::string f = mcap_test::bytes_of(path);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 100u);
  EXPECT_EQ(f.substr(0, 8), magic);
  EXPECT_EQ(f.substr(f.size() - 8), magic);
  // Header: opcode 1, length 4 + 0 (profile "") + 4 + 11 ("tandem-test").
  EXPECT_EQ(f[8], '\x01');
  EXPECT_EQ(u64_at(f, 9), 19u);
  EXPECT_EQ(u32_at(f, 17), 0u);
  EXPECT_EQ(u32_at(f, 21), 11u);
  EXPECT_EQ(f.substr(25, 11), "tandem-test");
  // Footer: opcode 2, length 20, then summary start, summary offset start, summary CRC.
  const std::size_t footer = f.size() - 8 - 29;
  EXPECT_EQ(f[footer], '\x02');
  EXPECT_EQ(u64_at(f, footer + 1), 20u);
  const std::uint64_t summary_start = u64_at(f, footer + 9);
  const std::uint64_t summary_offset_start = u64_at(f, footer + 17);
  ASSERT_LT(summary_start, summary_offset_start);
  ASSERT_LT(summary_offset_start, footer);
  // DataEnd just before the summary, with the CRC of everything before it.
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(f[data_end], '\x0F');
  EXPECT_EQ(u64_at(f, data_end + 1), 4u);
  EXPECT_EQ(u32_at(f, data_end + 9), crc32(std::string_view(f).substr(0, data_end)));
  // Summary CRC: from the summary start through the footer's summary_offset_start.
  EXPECT_EQ(u32_at(f, footer + 25), crc32(std::string_view(f).substr(summary_start, footer + 25 - summary_start)));
  // The summary offset section is SummaryOffset records (opcode 0x0E, 17 bytes each).
  for (std::size_t at = summary_offset_start; at < footer; at += 26) {
    EXPECT_EQ(f[at], '\x0E');
    EXPECT_EQ(u64_at(f, at + 1), 17u);
  }
  EXPECT_EQ((footer - summary_offset_start) % 26, 0u);
}

TEST(McapWriter, ChunkCarriesTheCrcOfItsRecords) {
  const auto path = test_files::temp("chunk.mcap");
  mcap_test::write_log(path, 3, 1 << 20);
  const std::string f = mcap_test::bytes_of(path);
  // The first chunk follows the Schema/Channel/Metadata records: find opcode 6 by walking records.
  std::size_t at = 8;
  while (at < f.size() && f[at] != '\x06') at += 9 + u64_at(f, at + 1);
  ASSERT_LT(at, f.size());
  const std::uint64_t uncompressed = u64_at(f, at + 9 + 16);
  const std::uint32_t crc = u32_at(f, at + 9 + 24);
  const std::size_t compression_len = u32_at(f, at + 9 + 28);
  EXPECT_EQ(compression_len, 0u);
  const std::size_t records_at = at + 9 + 32 + 8;
  EXPECT_EQ(u64_at(f, at + 9 + 32), uncompressed);
  EXPECT_EQ(crc, crc32(std::string_view(f).substr(records_at, uncompressed)));
  // Three Message records (opcode 5) in the chunk, then a MessageIndex (opcode 7) per channel.
  std::size_t r = records_at, messages = 0;
  while (r < records_at + uncompressed) {
    EXPECT_EQ(f[r], '\x05');
    ++messages;
    r += 9 + u64_at(f, r + 1);
  }
  EXPECT_EQ(messages, 3u);
  EXPECT_EQ(r, records_at + uncompressed);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(f[r], '\x07');
    r += 9 + u64_at(f, r + 1);
  }
}

TEST(McapWriter, RefusesUnknownChannelsDuplicateIdsAndBadPaths) {
  const auto path = test_files::temp("bad.mcap");
  McapWriter w(path);
  EXPECT_THROW(w.write(LogMessage{5, 0, "{}"}), std::runtime_error);
  w.add_channel(mcap_test::channel(1, "/a", "tandem.A"));
  EXPECT_THROW(w.add_channel(mcap_test::channel(1, "/b", "tandem.B")), std::runtime_error);
  w.close();
  try {
    McapWriter bad("/nonexistent-dir/run.mcap");
    FAIL() << "no error for an unwritable path";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/run.mcap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::runtime
