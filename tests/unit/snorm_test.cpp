// snorm8x3: exact bytes, hostile codes, the bound.
#include "povcodec/codecs/snorm.h"

#include <gtest/gtest.h>

#include "povcodec/analysis/direction_sets.h"

namespace povcodec {
namespace {

TEST(Snorm8x3, ExactBytes) {
  const SnormCodec c;
  EXPECT_EQ(c.encode({1, 0, 0}), 0x00007Fu);
  EXPECT_EQ(c.encode({-1, 0, 0}), 0x000081u);  // -127
  EXPECT_EQ(c.encode({0, 1, 0}), 0x007F00u);
  EXPECT_EQ(c.encode({0, 0, -1}), 0x810000u);
  EXPECT_EQ(c.encode({3, 4, 0}), 0x00664Cu);  // (0.6, 0.8) * 127 = (76.2, 101.6): 76, 102
  EXPECT_EQ(c.encode({1e-300, 0, 0}), 0x00007Fu);
  EXPECT_EQ(c.encode({0, 0, 0}), c.invalidInputCode());
  EXPECT_EQ(c.encode({INFINITY, 0, 0}), c.invalidInputCode());
  EXPECT_EQ(c.invalidInputCode(), c.encode({1, 0, 0}));
}

TEST(Snorm8x3, HostileCodesDecodeToUnitVectors) {
  const SnormCodec c;
  EXPECT_LT(angleDeg(c.decode(0), {1, 0, 0}), 1e-12);           // (0, 0, 0)
  EXPECT_LT(angleDeg(c.decode(0x000080), {-1, 0, 0}), 1e-12);   // -128 reads as -127
  EXPECT_LT(angleDeg(c.decode(0xFF00007F), {1, 0, 0}), 1e-12);  // bits above 24 ignored
  for (uint32_t code = 0; code < (1u << 24); code += 4099)
    ASSERT_NEAR(length(c.decode(code)), 1, 1e-12) << code;
}

TEST(Snorm8x3, WithinBound) {
  const SnormCodec c;
  const double bound = c.maxError().maxDeg;
  EXPECT_FALSE(c.maxError().exact);
  double worst = 0;
  for (const Vec3& d : makeDirections(DirectionSet::uniform, 200000, 5)) {
    const double e = angleDeg(d, c.decode(c.encode(d)));
    ASSERT_LE(e, bound);
    worst = std::max(worst, e);
  }
  EXPECT_GT(worst, 0.9 * bound);  // the bound is not loose
}

}  // namespace
}  // namespace povcodec
