// The one CRC-32 (format/crc32.h): zlib's values at every length, alignment and split, and each
// checksum povcodec stores computed here from its bytes exactly as docs/format.md lists them
// (every multi-byte value little-endian), so the documented values hold on any host.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "povcodec/c_api.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/codecs/tuned16.h"
#include "povcodec/format/crc32.h"
#include "povcodec/format/scheme.h"
#include "povcodec/format/trailer.h"

namespace povcodec {
namespace {

uint32_t zlibCrc(uint32_t crc, const uint8_t* p, size_t n) {
  return static_cast<uint32_t>(::crc32(crc, p, static_cast<uInt>(n)));
}

void addLe16(std::vector<uint8_t>& b, uint32_t v) {
  b.push_back(static_cast<uint8_t>(v));
  b.push_back(static_cast<uint8_t>(v >> 8));
}
void addLe32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
uint32_t crcOf(const std::vector<uint8_t>& b) {
  return crc32Update(0, b.data(), b.size());
}

TEST(Crc32, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32Update(0, s, 9), 0xcbf43926u);
  EXPECT_EQ(crc32Update(crc32Update(0, s, 4), s + 4, 5), 0xcbf43926u);
  EXPECT_EQ(crc32Update(0, s, 0), 0u);
  EXPECT_EQ(povcodec_crc32(0, s, 9), 0xcbf43926u);
}

// ISA-L against zlib around the 16- and 64-byte block edges, at every alignment, and continued
// from every split.
TEST(Crc32, EqualsZlibAtEveryLengthAlignmentAndSplit) {
  std::mt19937 rng(7);
  std::vector<uint8_t> data(600);
  for (auto& b : data) b = static_cast<uint8_t>(rng());
  for (size_t offset = 0; offset < 16; ++offset)
    for (size_t n = 0; n + offset <= 300; ++n)
      ASSERT_EQ(crc32Update(0, data.data() + offset, n), zlibCrc(0, data.data() + offset, n))
          << offset << " " << n;
  const uint32_t whole = zlibCrc(0, data.data(), data.size());
  for (size_t split = 0; split <= data.size(); ++split) {
    const uint32_t first = crc32Update(0, data.data(), split);
    ASSERT_EQ(crc32Update(first, data.data() + split, data.size() - split), whole) << split;
    const uint32_t second = crc32Update(0, data.data() + split, data.size() - split);
    ASSERT_EQ(crc32Combine(first, second, data.size() - split), whole) << split;
  }
}

// docs/format.md, "The trailer": what each scheme's table checksum covers.
TEST(Crc32, LegacyTableChecksumIsItsThreeConstantsLittleEndian) {
  std::vector<uint8_t> b;
  for (uint32_t v : {127u, 63u, 127u}) addLe32(b, v);
  EXPECT_EQ(crcOf(b), 0x42ba29f1u);
  EXPECT_EQ(schemeTableChecksum(DirectionScheme::legacy), crcOf(b));
}

TEST(Crc32, Fs264TableChecksumIsItsRowCountsLittleEndian) {
  std::vector<uint8_t> b;
  ASSERT_EQ(fs264Table().lngCount.size(), 226u);
  for (uint16_t c : fs264Table().lngCount) addLe16(b, c);
  EXPECT_EQ(crcOf(b), 0x16209c73u);
  EXPECT_EQ(schemeTableChecksum(DirectionScheme::fs264), crcOf(b));
}

// tuned16 and tuned16-v1 (its first table, id 2): the same rule over each table, so the two
// checksums differ and a map says which table wrote it.
std::vector<uint8_t> tuned16ChecksumBytes(const Tuned16Table& t) {
  std::vector<uint8_t> b;
  for (uint16_t c : t.lngCount) addLe16(b, c);
  for (double o : t.lngOffset) {
    EXPECT_TRUE(o == 0 || o == 0.5) << o;
    b.push_back(o == 0 ? 0 : 1);
  }
  return b;
}

TEST(Crc32, Tuned16TableChecksumIsItsRowCountsThenHalfCellOffsets) {
  ASSERT_EQ(tuned16Table().lngCount.size(), 244u);
  const std::vector<uint8_t> b = tuned16ChecksumBytes(tuned16Table());
  EXPECT_EQ(crcOf(b), 0x4758e0f9u);
  EXPECT_EQ(schemeTableChecksum(DirectionScheme::tuned16), crcOf(b));
  ASSERT_EQ(tuned16V1Table().lngCount.size(), 243u);
  const std::vector<uint8_t> v1 = tuned16ChecksumBytes(tuned16V1Table());
  EXPECT_EQ(crcOf(v1), 0x63a7bb44u);
  EXPECT_EQ(schemeTableChecksum(DirectionScheme::tuned16v1), crcOf(v1));
}

TEST(Crc32, Oct24TableChecksumIsItsFiveConstantsLittleEndian) {
  // Bits per axis, M, levels per axis, rounding 0 (half up), the invalid-input code.
  ASSERT_EQ(kOct24BitsPerAxis, 12);
  ASSERT_EQ(kOct24InvalidInputCode, 16766977u);
  std::vector<uint8_t> b;
  for (uint32_t v : {12u, 2047u, 4095u, 0u, 16766977u}) addLe32(b, v);
  EXPECT_EQ(crcOf(b), 0x4770eb97u);
  EXPECT_EQ(schemeTableChecksum(DirectionScheme::oct24), crcOf(b));
}

// The trailer's own CRC covers its bytes 0-27; the body CRC is stored as given, both
// little-endian, whatever the map's byte order.
TEST(Crc32, TrailerFieldsAreLittleEndianAndItsCrcCoversBytes0To27) {
  for (const SchemeInfo& s : kSchemes)
    for (int big = 0; big < 2; ++big) {
      unsigned char t[POVCODEC_TRAILER_BYTES];
      ASSERT_EQ(povcodec_trailer(static_cast<int>(s.id), 0x01020304u, big, t), 0);
      EXPECT_EQ(std::memcmp(t, "PVCODEC\0", 8), 0);
      const std::vector<uint8_t> b(t, t + 32);
      std::vector<uint8_t> expect(b.begin(), b.begin() + 8);
      addLe32(expect, 1);
      addLe32(expect, static_cast<uint32_t>(s.id));
      addLe32(expect, s.tableChecksum);
      addLe32(expect, 0x01020304u);
      addLe32(expect, static_cast<uint32_t>(big));
      addLe32(expect, crc32Update(0, t, 28));
      EXPECT_EQ(b, expect) << s.name << " big " << big;
      EXPECT_EQ(crc32Update(0, t, 28), zlibCrc(0, t, 28));
    }
}

}  // namespace
}  // namespace povcodec
