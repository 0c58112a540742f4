// c_api_exact.h, what the patched POV-Ray's load_exact calls: povcodec_read_exact reads an exact
// file and ties it to its map (the same check as stats/convert/render --exact), and
// POVCODEC_EXACT_INDEX decodes a record's index to the table's direction.
#include "povcodec/c_api_exact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "povcodec/format/exact_file.h"
#include "povcodec/format/photon_map.h"
#include "test_util.h"

namespace povcodec {
namespace {

struct Pair {
  std::string map, exact;
  std::vector<double> xyz;
};

// A synthetic map of `surface` + `media` records at distinct locations and an exact file of
// unit directions tied to it by the location CRC.
Pair makePair(const test::TempDir& dir, const std::string& name, size_t surface, size_t media,
              uint32_t seed) {
  Pair p;
  std::vector<PhotonRecord> s = test::syntheticRecords(surface, seed);
  std::vector<PhotonRecord> m = test::syntheticRecords(media, seed + 1);
  for (auto* section : {&s, &m})
    for (size_t i = 0; i < section->size(); ++i)
      for (int k = 0; k < 3; ++k) (*section)[i].loc[k] = static_cast<float>(seed + i * 3 + k);
  p.map = dir.file(name + ".ph");
  test::writeBytes(p.map, test::syntheticMapBytes(s, m));
  for (size_t i = 0; i < surface + media; ++i) {
    const double a = 0.001 * static_cast<double>(i + seed);  // unit vectors, all different
    p.xyz.insert(p.xyz.end(), {std::cos(a), std::sin(a), 0.0});
  }
  p.exact = dir.file(name + ".exact");
  const uint32_t crc = locationCrcUpdate(locationCrcUpdate(0, s), m);
  EXPECT_TRUE(writeExactFile(p.exact, static_cast<uint32_t>(surface), static_cast<uint32_t>(media),
                             crc, p.xyz)
                  .has_value());
  return p;
}

TEST(CApiExact, ReadExactGivesTheDirectionsOfItsMap) {
  test::TempDir dir;
  const Pair p = makePair(dir, "a", 300, 40, 1);
  double* xyz = nullptr;
  uint64_t surface = 0, media = 0;
  char message[512] = "";
  ASSERT_EQ(povcodec_read_exact(p.exact.c_str(), p.map.c_str(), &xyz, &surface, &media, message,
                                sizeof message),
            0)
      << message;
  EXPECT_EQ(surface, 300u);
  EXPECT_EQ(media, 40u);
  ASSERT_NE(xyz, nullptr);
  for (size_t i = 0; i < p.xyz.size(); ++i) ASSERT_EQ(xyz[i], p.xyz[i]) << i;
  povcodec_free(xyz);
}

TEST(CApiExact, ReadExactRefusesAnotherMapsFileWithOneLine) {
  test::TempDir dir;
  const Pair a = makePair(dir, "a", 300, 40, 1);
  const Pair sameCounts = makePair(dir, "b", 300, 40, 7);  // other locations: CRC differs
  const Pair otherCounts = makePair(dir, "c", 299, 40, 1);
  for (const auto& [exact, says] : {std::pair{sameCounts.exact, "location CRC-32"},
                                    std::pair{otherCounts.exact, "not this map's"}}) {
    double* xyz = reinterpret_cast<double*>(&dir);  // must become NULL
    uint64_t surface = 0, media = 0;
    char message[512] = "";
    EXPECT_EQ(povcodec_read_exact(exact.c_str(), a.map.c_str(), &xyz, &surface, &media, message,
                                  sizeof message),
              -1);
    EXPECT_EQ(xyz, nullptr);
    const std::string text = message;
    EXPECT_NE(text.find(exact), std::string::npos) << text;
    EXPECT_NE(text.find(says), std::string::npos) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << text;
  }
}

TEST(CApiExact, ExactIndexDecodesTheTablesDirection) {
  const std::vector<double> table = {1, 0, 0, 0, 1, 0, 0.6, 0, 0.8};
  ASSERT_EQ(povcodec_use_exact_directions(table.data(), 3), 0);
  unsigned char bytes[3];
  double d[3];
  for (uint32_t i = 0; i < 3; ++i) {
    ASSERT_EQ(povcodec_put_direction(POVCODEC_EXACT_INDEX, i, bytes), 0);
    EXPECT_EQ(povcodec_get_direction(POVCODEC_EXACT_INDEX, bytes), i);
    ASSERT_EQ(povcodec_decode_direction(POVCODEC_EXACT_INDEX, bytes, d), 0);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d[k], table[3 * i + k]);
  }
  // 24 bits little-endian, as oct24's code
  povcodec_put_direction(POVCODEC_EXACT_INDEX, 0x123456, bytes);
  EXPECT_EQ(bytes[0], 0x56);
  EXPECT_EQ(bytes[1], 0x34);
  EXPECT_EQ(bytes[2], 0x12);
  // outside the table: +X and -1; not a scheme to encode with
  EXPECT_EQ(povcodec_decode_direction(POVCODEC_EXACT_INDEX, bytes, d), -1);
  EXPECT_EQ(d[0], 1.0);
  EXPECT_EQ(povcodec_encode_direction(POVCODEC_EXACT_INDEX, 0, 1, 0, bytes), -1);
  EXPECT_EQ(povcodec_scheme_name(POVCODEC_EXACT_INDEX), nullptr);
  EXPECT_EQ(povcodec_use_exact_directions(table.data(), POVCODEC_EXACT_INDEX_LIMIT + 1ull), -1);
  ASSERT_EQ(povcodec_use_exact_directions(nullptr, 0), 0);
  EXPECT_EQ(povcodec_decode_direction(POVCODEC_EXACT_INDEX, bytes, d), -1);
}

}  // namespace
}  // namespace povcodec
