#pragma once
/// A small log for the MCAP writer and reader tests: two channels on two schemas and one on a
/// shared schema, messages every 10 ms with their index in the text.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tandem/runtime/mcap_writer.hpp"

namespace tandem::runtime::mcap_test {

inline LogChannel channel(std::uint16_t id, const std::string& topic, const std::string& schema_name) {
  LogChannel c;
  c.id = id;
  c.topic = topic;
  c.schema_name = schema_name;
  c.schema = R"({"type":"object","title":")" + schema_name + R"("})";
  return c;
}

inline std::string body(std::size_t i) { return R"({"i":)" + std::to_string(i) + "}"; }

/// n messages, 10 ms apart, cycling over channels 1, 2, 3; chunks of `chunk_size` bytes.
inline void write_log(const std::filesystem::path& path, std::size_t n, std::size_t chunk_size) {
  McapWriter w(path, McapWriter::Options{chunk_size, "tandem-test"});
  w.add_channel(channel(1, "/plot/a", "tandem.A"));
  w.add_channel(channel(2, "/plot/b", "tandem.B"));
  w.add_channel(channel(3, "/plot/a2", "tandem.A"));
  w.add_metadata("tandem", {{"scenario", "test"}, {"seed", "7"}});
  for (std::size_t i = 0; i < n; ++i)
    w.write(LogMessage{static_cast<std::uint16_t>(1 + i % 3), i * 10'000'000ull, body(i)});
  w.close();
}

inline std::string bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void put(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

}  // namespace tandem::runtime::mcap_test
