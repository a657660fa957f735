#include "tandem/runtime/crc32.hpp"

#include <gtest/gtest.h>

namespace tandem::runtime {
namespace {

TEST(Crc32, KnownAnswerOfTheCheckString) {
  // The check value of CRC-32/ISO-HDLC (the zlib/PNG/MCAP CRC) in the CRC catalogue.
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(Crc32, PiecewiseEqualsWhole) {
  Crc32 c;
  c.update("1234");
  c.update("");
  c.update("56789");
  EXPECT_EQ(c.value(), 0xCBF43926u);
}

}  // namespace
}  // namespace tandem::runtime
