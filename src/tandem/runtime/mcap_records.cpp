#include "tandem/runtime/mcap_records.hpp"

#include <limits>
#include <stdexcept>

namespace tandem::runtime::mcap {

void ByteWriter::string(std::string_view s) {
  if (s.size() > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("MCAP string longer than 4 GiB");
  u32(static_cast<std::uint32_t>(s.size()));
  out_.append(s);
}

std::size_t ByteWriter::begin_record(Opcode op) {
  u8(static_cast<std::uint8_t>(op));
  const std::size_t token = out_.size();
  u64(0);
  return token;
}

void ByteWriter::end_record(std::size_t token) {
  const std::uint64_t length = out_.size() - token - 8;
  for (int i = 0; i < 8; ++i) out_[token + static_cast<std::size_t>(i)] = static_cast<char>((length >> (8 * i)) & 0xFFu);
}

std::size_t ByteWriter::begin_prefix32() {
  const std::size_t token = out_.size();
  u32(0);
  return token;
}

void ByteWriter::end_prefix32(std::size_t token) {
  const std::uint64_t length = out_.size() - token - 4;
  if (length > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("MCAP map longer than 4 GiB");
  for (int i = 0; i < 4; ++i) out_[token + static_cast<std::size_t>(i)] = static_cast<char>((length >> (8 * i)) & 0xFFu);
}

void ByteReader::fail(const std::string& why) const {
  throw std::runtime_error(what_ + ": " + why + " (at byte " + std::to_string(pos_) + " of " +
                           std::to_string(bytes_.size()) + ")");
}

std::uint64_t ByteReader::le(int bytes) {
  if (remaining() < static_cast<std::size_t>(bytes)) fail("ends inside a field");
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + static_cast<std::size_t>(i)])) << (8 * i);
  pos_ += static_cast<std::size_t>(bytes);
  return v;
}

std::string ByteReader::string() {
  const std::uint32_t n = u32();
  return std::string(raw(n));
}

std::string_view ByteReader::raw(std::uint64_t size) {
  if (size > remaining()) fail("a length of " + std::to_string(size) + " bytes runs past the end");
  const std::string_view v = bytes_.substr(pos_, static_cast<std::size_t>(size));
  pos_ += static_cast<std::size_t>(size);
  return v;
}

RecordView next_record(ByteReader& in) {
  RecordView r;
  r.offset = in.position();
  r.opcode = static_cast<Opcode>(in.u8());
  const std::uint64_t length = in.u64();
  if (length > in.remaining())
    in.fail("record (opcode " + std::to_string(static_cast<int>(r.opcode)) + ") of " + std::to_string(length) +
            " bytes runs past the end");
  r.content = in.raw(length);
  return r;
}

}  // namespace tandem::runtime::mcap
