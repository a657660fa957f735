#pragma once
/// Reads an MCAP file written by McapWriter (or any indexed, uncompressed MCAP): the summary
/// (schemas, channels, statistics, chunk and metadata indexes) when opened, then messages in
/// log-time order from a start time, reading only the chunks whose time range reaches it (the
/// chunk index is the seek; no full scan). Checks the magic at both ends, every record length
/// against its container, the summary CRC and each chunk's CRC; a truncated or corrupt file is
/// refused with std::runtime_error naming the path and what is wrong. Not real-time; one thread at
/// a time (the reads share one file handle).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "tandem/runtime/log_channel.hpp"

namespace tandem::runtime {

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;  ///< ns, log time
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct McapChunkInfo {
  std::uint64_t message_start_time = 0, message_end_time = 0;  ///< ns
  std::uint64_t offset = 0, length = 0;                        ///< the Chunk record in the file
  std::uint64_t uncompressed_size = 0;
  std::string compression;
};

class McapReader {
 public:
  /// Opens the file and reads its header, footer and summary; throws on anything invalid.
  explicit McapReader(const std::filesystem::path& path);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  /// The channels with their schemas, in the summary's order.
  const std::vector<LogChannel>& channels() const { return channels_; }
  const LogChannel* find_channel(const std::string& topic) const;  ///< nullptr if absent
  const McapStatistics& statistics() const { return statistics_; }
  const std::vector<McapChunkInfo>& chunks() const { return chunks_; }
  /// The Metadata record of this name (read through the MetadataIndex); throws if absent.
  std::map<std::string, std::string> metadata(const std::string& name) const;

  /// Calls visit for every message with start_ns <= log time <= end_ns, in log-time order
  /// (equal times: file order); visit returns false to stop. Only chunks overlapping the range
  /// are read, one at a time where chunks do not overlap in time.
  void read_messages(std::uint64_t start_ns, std::uint64_t end_ns,
                     const std::function<bool(const LogMessage&)>& visit) const;
  /// All messages in [start_ns, end_ns], in log-time order.
  std::vector<LogMessage> messages(std::uint64_t start_ns = 0,
                                   std::uint64_t end_ns = std::numeric_limits<std::uint64_t>::max()) const;

  std::uint64_t file_size() const { return size_; }
  /// Bytes read from the file so far (the summary when opened, then the chunks read).
  std::uint64_t bytes_read() const { return bytes_read_; }

 private:
  std::string read_at(std::uint64_t offset, std::uint64_t length, const char* what) const;
  std::vector<LogMessage> chunk_messages(const McapChunkInfo& chunk, std::uint64_t start_ns,
                                         std::uint64_t end_ns) const;
  [[noreturn]] void fail(const std::string& why) const;

  std::filesystem::path path_;
  mutable std::ifstream file_;
  mutable std::uint64_t bytes_read_ = 0;
  std::uint64_t size_ = 0;
  std::uint64_t data_end_ = 0;  // where the DataEnd record starts
  std::string profile_, library_;
  std::vector<LogChannel> channels_;
  McapStatistics statistics_;
  std::vector<McapChunkInfo> chunks_;
  struct MetadataIndex {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_;
};

}  // namespace tandem::runtime
