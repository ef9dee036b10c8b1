#include "common/checksum.h"

#include <gtest/gtest.h>

namespace plcbc {
namespace {

TEST(Crc32, MatchesTheStandardCheckValues) {
  // The CRC-32 (IEEE 802.3, zlib) catalogue's check value and two values of zlib.crc32.
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0x00000000u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  EXPECT_EQ(crc32_hex("123456789"), "cbf43926");
}

TEST(Crc32, EverySingleBitFlipChangesIt) {
  std::string s(64, '\0');
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<char>(i * 37);
  const std::uint32_t base = crc32(s);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int b = 0; b < 8; ++b) {
      std::string t = s;
      t[i] = static_cast<char>(t[i] ^ (1 << b));
      EXPECT_NE(crc32(t), base) << "byte " << i << " bit " << b;
    }
}

}  // namespace
}  // namespace plcbc
