// Smith, Petrova & Schaefer 2012 as a ring code (smith.h): the 16-bit table fills exactly 2^16
// codes, the paper's guarantee holds exactly, and it is a well-formed peer of FS264.
#include "povcodec/codecs/smith.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "codecs/ring_code_private.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"

namespace povcodec {
namespace {

uint64_t total(const RingTable& t) {
  return std::accumulate(t.lngCount.begin(), t.lngCount.end(), uint64_t{0});
}

TEST(Smith, SixteenBitTable) {
  const RingTable t = smithRingTable(kSmith16Rings, kSmith16EpsDeg);
  ASSERT_EQ(t.lngCount.size(), 227u);
  EXPECT_EQ(total(t), 65536u);
  EXPECT_EQ(t.lngCount[0], 1u);
  EXPECT_EQ(t.lngCount[1], 8u);
  EXPECT_EQ(t.lngCount[113], 454u);  // the equator ring
  EXPECT_EQ(t.latitude[113], 0.0);
  for (int j = 0; j < 227; ++j) EXPECT_EQ(t.lngCount[j], t.lngCount[226 - j]);
  // eps is pinned: a millionth of a degree either way changes the count.
  EXPECT_EQ(total(smithRingTable(227, 0.562431)), 65538u);
  EXPECT_EQ(total(smithRingTable(227, 0.562433)), 65534u);
  // No ceil() is near enough an integer for a libm to move it: pi / arccos(...) stays at
  // least 8e-5 from every integer.
  const double eps = kSmith16EpsDeg / kDegPerRad, d = kPi / (2 * 226);
  double closest = 1;
  for (int j = 1; j <= 113; ++j) {
    const double phi = j * kPi / 226;
    const double v = kPi / std::acos((std::cos(eps) - std::cos(phi) * std::cos(phi + d)) /
                                     (std::sin(phi) * std::sin(phi + d)));
    closest = std::min({closest, v - std::floor(v), std::ceil(v) - v});
  }
  EXPECT_GT(closest, 8e-5);
}

TEST(Smith, GuaranteeHoldsExactly) {
  const RingCode& c = smith16RingCode();
  EXPECT_EQ(c.codeCount(), 65536u);
  EXPECT_TRUE(c.symmetric());
  EXPECT_TRUE(c.uniform());
  // The paper's encoder (nearest ring, then nearest longitude: our rounding encoder) errs by at
  // most eps; the exact worst case sits just under it.
  const double rounding = c.exactMaxError(RingEncoder::rounding, RingDecoder::trig).maxDeg;
  EXPECT_LE(rounding, kSmith16EpsDeg + 1e-9);
  EXPECT_GT(rounding, kSmith16EpsDeg - 1e-3);
  // The nearest encoder can only do better.
  const double nearest = c.exactMaxError(RingEncoder::nearest, RingDecoder::trig).maxDeg;
  EXPECT_LE(nearest, rounding);
  EXPECT_NEAR(findCodec("smith16")->maxError().maxDeg, nearest, 1e-12);
  // Sampling confirms both from below; the mean is about 0.3036 degrees for the paper's
  // encoder (the figure quoted for it), a little less for the nearest.
  uint64_t s = 77;
  auto unit = [&] {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (s >> 11) * 0x1p-53;
  };
  double sumR = 0, sumN = 0, maxR = 0, maxN = 0;
  const int count = 1000000;
  for (int i = 0; i < count; ++i) {
    const double y = 2 * unit() - 1, phi = 2 * kPi * unit(), r = std::sqrt(1 - y * y);
    const Vec3 v{r * std::cos(phi), y, r * std::sin(phi)};
    const double er = angleDeg(v, c.decodeTrig(c.encodeRounding(v)));
    const double en = angleDeg(v, c.decodeTrig(c.encodeNearest(v)));
    sumR += er;
    sumN += en;
    maxR = std::max(maxR, er);
    maxN = std::max(maxN, en);
  }
  EXPECT_LE(maxR, rounding);
  EXPECT_LE(maxN, nearest);
  EXPECT_NEAR(sumR / count, 0.3036, 0.001);
  EXPECT_LT(sumN, sumR);
}

TEST(Smith, RoundTripAndDecoders) {
  const RingCode& c = smith16RingCode();
  for (uint32_t k = 0; k < c.codeCount(); ++k) {
    const Vec3 v = c.decodeF64(k);
    ASSERT_EQ(c.encodeNearest(v), k);
    ASSERT_EQ(c.encodeRounding(v), k);
    const Vec3 t = c.decodeTrig(k);
    ASSERT_TRUE(v.x == t.x && v.y == t.y && v.z == t.z);
    ASSERT_NEAR(length(t), 1.0, 3e-16);
  }
  const DirectionCodec* codec = findCodec("smith16");
  ASSERT_NE(codec, nullptr);
  EXPECT_EQ(codec->bits(), 16);
  EXPECT_EQ(codec->codeCount(), 65536u);
}

}  // namespace
}  // namespace povcodec
