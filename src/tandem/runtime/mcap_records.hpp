#pragma once
/// The byte layout MCAP shares between our writer and reader (https://mcap.dev/spec, version 0):
/// the magic, the record opcodes, and little-endian primitives. A record is an opcode (uint8),
/// a content length (uint64) and the content; strings and byte arrays carry a uint32 length
/// prefix, maps and arrays a uint32 prefix of their length in bytes.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace tandem::runtime::mcap {

/// "\x89MCAP0\r\n": at the start and at the end of every file.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Opcode : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

inline constexpr std::size_t kRecordPrefix = 1 + 8;       ///< opcode + content length
inline constexpr std::size_t kFooterContent = 8 + 8 + 4;  ///< summary start, offset start, crc
inline constexpr std::size_t kDataEndContent = 4;         ///< data section crc

/// Appends little-endian fields to a byte string.
class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void string(std::string_view s);  ///< uint32 length + bytes
  void raw(std::string_view s) { out_.append(s); }
  /// Starts a record: opcode and a content length patched by end_record().
  std::size_t begin_record(Opcode op);
  void end_record(std::size_t token);
  /// Starts a uint32 byte-length prefix (a map or array) patched by end_prefix32().
  std::size_t begin_prefix32();
  void end_prefix32(std::size_t token);

 private:
  void le(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  std::string& out_;
};

/// Reads little-endian fields from a byte range; every read checks the bounds and throws
/// std::runtime_error "<what>: ..." when the data ends early (a truncated or corrupt record).
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string string();                        ///< uint32 length + bytes
  std::string_view raw(std::uint64_t size);   ///< the next `size` bytes
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  [[noreturn]] void fail(const std::string& why) const;

 private:
  std::uint64_t le(int bytes);
  std::string_view bytes_;
  std::string what_;
  std::size_t pos_ = 0;
};

/// A decoded record: its opcode, its content, and its offset in the range it was read from.
struct RecordView {
  Opcode opcode{};
  std::string_view content;
  std::size_t offset = 0;
  std::size_t size() const { return kRecordPrefix + content.size(); }  ///< prefix + content
};

/// The next record of `in`; the content length is checked against what is left.
RecordView next_record(ByteReader& in);

}  // namespace tandem::runtime::mcap
