#pragma once
/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the
/// checksum MCAP uses for chunks, the data section and the summary. CRC32("123456789") = 0xCBF43926.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tandem::runtime {

/// An incremental CRC-32: update() with consecutive pieces, then value().
class Crc32 {
 public:
  void update(const void* data, std::size_t size) noexcept;
  void update(std::string_view bytes) noexcept { update(bytes.data(), bytes.size()); }
  std::uint32_t value() const noexcept { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

/// CRC-32 of one buffer.
std::uint32_t crc32(std::string_view bytes) noexcept;

}  // namespace tandem::runtime
