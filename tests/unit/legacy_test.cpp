// Legacy codec: the table decoder is the trigonometric reference, bit for bit.
#include "povcodec/codecs/legacy.h"

#include <gtest/gtest.h>

#include <bit>
#include <vector>

namespace povcodec {
namespace {

// Every one of the 65536 codes (including the ones POV-Ray never writes), both decoders, one by
// one and through the batch form convert's translation uses.
TEST(LegacyCodec, TableDecodeIsTheTrigonometricDecodeBitForBit) {
  for (const LegacyDecode how : {LegacyDecode::edge, LegacyDecode::centre}) {
    const LegacyCodec codec(how);
    std::vector<uint32_t> codes(1 << 16);
    for (uint32_t c = 0; c < codes.size(); ++c) codes[c] = c;
    std::vector<Vec3> batch(codes.size());
    codec.decodeMany(codes, batch);
    for (uint32_t c = 0; c < codes.size(); ++c) {
      const Vec3 ref = legacyDecodeAngles(legacyAngles(c), how);
      const Vec3 one = codec.decode(c);
      for (const Vec3& v : {one, batch[c]}) {
        ASSERT_EQ(std::bit_cast<uint64_t>(v.x), std::bit_cast<uint64_t>(ref.x)) << c;
        ASSERT_EQ(std::bit_cast<uint64_t>(v.y), std::bit_cast<uint64_t>(ref.y)) << c;
        ASSERT_EQ(std::bit_cast<uint64_t>(v.z), std::bit_cast<uint64_t>(ref.z)) << c;
      }
    }
  }
}

// The decode the table stands for, at codes whose values are known in closed form.
TEST(LegacyCodec, DecodesKnownCodes) {
  const LegacyCodec edge(LegacyDecode::edge), centre(LegacyDecode::centre);
  for (const LegacyCodec* c : {&edge, &centre}) {  // code 0: the double-width cell, centred
    const Vec3 x = c->decode(legacyCode({0, 0}));
    EXPECT_EQ(x.x, 1);
    EXPECT_EQ(x.y, 0);
    EXPECT_EQ(x.z, 0);
  }
  const Vec3 seam = edge.decode(legacyCode({0, 127}));  // phi = pi: -X
  EXPECT_NEAR(seam.x, -1, 1e-15);
  EXPECT_NEAR(seam.z, 0, 1e-15);
  EXPECT_EQ(edge.decode(legacyCode({0, -128})).z, edge.decode(legacyCode({0, -127})).z);
  // theta 63, centre: the middle of [63, 63.5] steps, 63.25 * pi / 127.
  EXPECT_DOUBLE_EQ(centre.decode(legacyCode({63, 0})).y, std::sin(63.25 * kPi / 127));
}

}  // namespace
}  // namespace povcodec
