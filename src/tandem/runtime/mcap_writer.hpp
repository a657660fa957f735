#pragma once
/// Writes a run's channels as an MCAP file (https://mcap.dev/spec): magic, Header (profile ""),
/// Schema and Channel records, Message records in uncompressed Chunks of about
/// Options::chunk_size bytes (each with the CRC-32 of its records and followed by one
/// MessageIndex per channel), Metadata, DataEnd (CRC of the data section), then a Summary
/// section (Schema, Channel, Statistics, MetadataIndex, ChunkIndex groups), SummaryOffset
/// records, the Footer (with the summary CRC) and the magic again. Foxglove, Lichtblick and
/// @mcap/core open it and seek through it by the chunk index.
///
/// Not real-time: it allocates and writes a file. Messages may come in any order; chunks record
/// their own time range, so feeding them in log-time order (LogBuffer) keeps chunks disjoint in
/// time and a seek reads one chunk. Errors are std::runtime_error naming the path.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tandem/runtime/crc32.hpp"
#include "tandem/runtime/log_channel.hpp"

namespace tandem::runtime {

class McapWriter final : public LogSink {
 public:
  struct Options {
    std::size_t chunk_size = 256 * 1024;  ///< bytes of records after which a chunk is closed
    std::string library = "tandem";       ///< the Header's library field
  };

  /// Creates (truncates) the file and writes the magic and the Header.
  McapWriter(const std::filesystem::path& path, Options options);
  explicit McapWriter(const std::filesystem::path& path) : McapWriter(path, Options{}) {}
  /// Closes the file if close() was not called (errors then are lost: call close()).
  ~McapWriter() override;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A Channel record (and its Schema record the first time a schema is seen). Ids must be unique.
  void add_channel(const LogChannel& channel) override;
  /// A Message record into the open chunk; the channel must have been added.
  void write(const LogMessage& message) override;
  /// A Metadata record (e.g. name "tandem": scenario, method, seed, person).
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);
  /// Ends the data section, writes the summary and the footer, closes the file.
  void close();

  std::uint64_t bytes_written() const { return offset_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Channel {
    std::uint16_t schema_id = 0;
    std::uint32_t next_sequence = 0;
    std::uint64_t message_count = 0;
  };
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0, message_index_length = 0;
    std::uint64_t uncompressed_size = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  };
  struct MetadataIndex {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };

  void emit(const std::string& bytes);
  void flush_chunk();
  [[noreturn]] void fail(const std::string& why) const;

  std::filesystem::path path_;
  Options options_;
  std::ofstream file_;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  Crc32 data_crc_;     // the data section: from the first magic byte up to DataEnd
  Crc32 summary_crc_;  // from the summary start through the footer's summary_offset_start
  bool in_summary_ = false;

  std::string schema_records_;   // the Schema records, repeated in the summary
  std::string channel_records_;  // the Channel records, likewise
  std::vector<std::string> schema_keys_;  // name + encoding + text of schema id i + 1
  std::map<std::uint16_t, Channel> channels_;

  std::string chunk_;  // the open chunk's records
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // time, offset
  std::vector<ChunkIndex> chunks_;
  std::vector<MetadataIndex> metadata_;

  std::uint64_t message_count_ = 0;
  std::uint64_t message_start_ = 0, message_end_ = 0;
};

}  // namespace tandem::runtime
