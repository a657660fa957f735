#include "tandem/runtime/mcap_reader.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "tandem/runtime/test/mcap_test_log.hpp"
#include "tandem/runtime/test/test_files.hpp"

namespace tandem::runtime {
namespace {

TEST(McapReader, RoundTripOfChannelsSchemasMessagesAndMetadata) {
  const auto path = test_files::temp("round.mcap");
  mcap_test::write_log(path, 1000, 4096);
  const McapReader r(path);
  EXPECT_EQ(r.profile(), "");
  EXPECT_EQ(r.library(), "tandem-test");
  ASSERT_EQ(r.channels().size(), 3u);
  const LogChannel* a2 = r.find_channel("/plot/a2");
  ASSERT_NE(a2, nullptr);
  EXPECT_EQ(a2->id, 3);
  EXPECT_EQ(a2->schema_name, "tandem.A");
  EXPECT_EQ(a2->schema, mcap_test::channel(3, "", "tandem.A").schema);
  EXPECT_EQ(a2->schema_encoding, "jsonschema");
  EXPECT_EQ(a2->message_encoding, "json");
  EXPECT_EQ(r.statistics().message_count, 1000u);
  EXPECT_EQ(r.statistics().schema_count, 2u);  // tandem.A is shared by two channels
  EXPECT_EQ(r.statistics().channel_count, 3u);
  EXPECT_EQ(r.statistics().message_start_time, 0u);
  EXPECT_EQ(r.statistics().message_end_time, 999ull * 10'000'000ull);
  EXPECT_EQ(r.statistics().channel_message_counts.at(1), 334u);
  EXPECT_EQ(r.statistics().channel_message_counts.at(3), 333u);
  EXPECT_GT(r.chunks().size(), 5u);  // ~40 bytes a message: 4 KiB chunks hold ~100
  EXPECT_EQ(r.statistics().chunk_count, r.chunks().size());
  EXPECT_EQ(r.metadata("tandem").at("seed"), "7");
  EXPECT_THROW(r.metadata("other"), std::runtime_error);
  const auto all = r.messages();
  ASSERT_EQ(all.size(), 1000u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].log_time_ns, i * 10'000'000u);
    EXPECT_EQ(all[i].channel, 1 + i % 3);
    EXPECT_EQ(all[i].data, mcap_test::body(i));
  }
}

TEST(McapReader, SeeksByTheChunkIndexInsteadOfScanning) {
  const auto path = test_files::temp("seek.mcap");
  mcap_test::write_log(path, 20000, 16384);
  const McapReader r(path);
  const std::uint64_t after_open = r.bytes_read();
  EXPECT_LT(after_open, r.file_size() / 10);  // the summary only
  std::vector<LogMessage> got;
  r.read_messages(150'000'000'000ull, 150'100'000'000ull, [&](const LogMessage& m) {
    got.push_back(m);
    return true;
  });
  ASSERT_EQ(got.size(), 11u);  // t = 150.00 ... 150.10 s
  EXPECT_EQ(got.front().data, mcap_test::body(15000));
  EXPECT_EQ(got.back().data, mcap_test::body(15010));
  EXPECT_LT(r.bytes_read() - after_open, 2u * 16384u + 1024u);  // at most two chunks
  // Stopping early reads no further chunk.
  const std::uint64_t before = r.bytes_read();
  std::size_t seen = 0;
  r.read_messages(100'000'000'000ull, ~0ull, [&](const LogMessage&) { return ++seen < 3; });
  EXPECT_EQ(seen, 3u);
  EXPECT_LT(r.bytes_read() - before, 2u * 16384u + 1024u);
}

TEST(McapReader, MessagesWrittenOutOfOrderComeBackInTimeOrder) {
  const auto path = test_files::temp("order.mcap");
  {
    McapWriter w(path, McapWriter::Options{256, "t"});
    w.add_channel(mcap_test::channel(1, "/a", "tandem.A"));
    for (std::uint64_t i = 0; i < 100; ++i) w.write(LogMessage{1, (i * 37) % 100, mcap_test::body(i)});
    w.close();
  }
  const McapReader r(path);
  const auto all = r.messages();
  ASSERT_EQ(all.size(), 100u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].log_time_ns, i);
}

TEST(McapReader, RefusesTruncatedFiles) {
  const auto path = test_files::temp("full.mcap");
  mcap_test::write_log(path, 500, 2048);
  const std::string f = mcap_test::bytes_of(path);
  const auto cut = test_files::temp("cut.mcap");
  for (std::size_t keep : {std::size_t{0}, std::size_t{7}, std::size_t{40}, f.size() / 2, f.size() - 1}) {
    mcap_test::put(cut, f.substr(0, keep));
    try {
      McapReader r(cut);
      ADD_FAILURE() << "a file cut to " << keep << " bytes was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
    }
  }
}

TEST(McapReader, RefusesCorruptSummaryAndChunks) {
  const auto path = test_files::temp("good.mcap");
  mcap_test::write_log(path, 500, 2048);
  const std::string f = mcap_test::bytes_of(path);
  const auto bad = test_files::temp("bad.mcap");
  // A flipped byte in the summary: the summary CRC fails at open.
  std::string s = f;
  s[s.size() - 8 - 29 - 40] ^= 0x01;
  mcap_test::put(bad, s);
  EXPECT_THROW(McapReader{bad}, std::runtime_error);
  // A flipped byte inside a message: open succeeds, reading that chunk fails its CRC.
  const std::size_t in_message = f.find(mcap_test::body(250));
  ASSERT_NE(in_message, std::string::npos);
  std::string c = f;
  c[in_message + 2] ^= 0x01;
  mcap_test::put(bad, c);
  const McapReader r(bad);
  try {
    r.messages();
    ADD_FAILURE() << "a corrupt chunk was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
  // Not an MCAP file at all.
  mcap_test::put(bad, std::string(200, 'x'));
  EXPECT_THROW(McapReader{bad}, std::runtime_error);
}

}  // namespace
}  // namespace tandem::runtime
