// Octahedral codecs: exact codes, round trips, the exact rtn bound against its cells, the
// precise encoder never worse than rtn.
#include "povcodec/codecs/octahedral.h"

#include <gtest/gtest.h>

#include "povcodec/analysis/direction_sets.h"

namespace povcodec {
namespace {

TEST(Octahedral, ExactCodes) {
  const OctahedralCodec c(8, OctahedralEncode::rtn);
  EXPECT_EQ(c.codeCount(), 255u * 255u);
  EXPECT_EQ(c.bits(), 16);
  // code = (k_x + 127) * 255 + (k_z + 127).
  EXPECT_EQ(c.encode({0, 1, 0}), 127u * 255 + 127);      // +Y: the centre of the square
  EXPECT_EQ(c.encode({1, 0, 0}), 254u * 255 + 127);      // +X: (1, 0)
  EXPECT_EQ(c.encode({-1, 0, 0}), 0u * 255 + 127);       // -X: (-1, 0)
  EXPECT_EQ(c.encode({0, 0, 1}), 127u * 255 + 254);      // +Z: (0, 1)
  EXPECT_EQ(c.encode({0, -1, 0}), 254u * 255 + 254);     // -Y folds to the corner (1, 1)
  EXPECT_EQ(c.encode({0, -1, -0.0}), 254u * 255 + 254);  // signNotZero(-0) = +1
  EXPECT_EQ(c.encode({1, 1, 0}), 191u * 255 + 127);      // (0.5, 0): round(63.5) = 64, half up
  EXPECT_EQ(c.invalidInputCode(), c.encode({1, 0, 0}));
  EXPECT_EQ(c.encode({NAN, 0, 0}), c.invalidInputCode());
  // All four corners are -Y.
  for (uint32_t code : {0u, 254u, 254u * 255, 254u * 255 + 254})
    EXPECT_LT(angleDeg(c.decode(code), {0, -1, 0}), 1e-12) << code;
  // Codes beyond the range decode as the invalid code does.
  EXPECT_LT(angleDeg(c.decode(65025), {1, 0, 0}), 1e-12);
  EXPECT_LT(angleDeg(c.decode(0xFFFFFFFF), {1, 0, 0}), 1e-12);
}

TEST(Octahedral, EveryCodeRoundTrips) {
  for (int bits : {8, 10}) {
    const OctahedralCodec c(bits, OctahedralEncode::rtn);
    const uint32_t m = (1u << (bits - 1)) - 1, levels = 2 * m + 1;
    for (uint32_t code = 0; code < c.codeCount(); ++code) {
      const Vec3 d = c.decode(code);
      ASSERT_NEAR(length(d), 1, 1e-12);
      const uint32_t again = c.encode(d);
      // The square's edges are folded onto each other: (1, v) and (1, -v) are one direction.
      const uint32_t i = code / levels, j = code % levels;
      if (i != 0 && i != 2 * m && j != 0 && j != 2 * m)
        ASSERT_EQ(again, code) << bits << " bits";
      else
        ASSERT_LT(angleDeg(c.decode(again), d), 1e-9) << bits << " bits, code " << code;
    }
  }
}

TEST(Octahedral, RoundedBoundIsExact) {
  // Just inside every corner of every cell: the largest error found is the bound (cells whose
  // farthest vertex is a corner; the rest are checked by the bound's own break-line vertices).
  const OctahedralCodec c(8, OctahedralEncode::rtn);
  const double bound = c.maxError().maxDeg;
  EXPECT_TRUE(c.maxError().exact);
  const double m = 127, in = 0.5 - 1e-9;
  double worst = 0;
  for (int ku = -127; ku <= 127; ++ku)
    for (int kv = -127; kv <= 127; ++kv)
      for (double su : {-in, in})
        for (double sv : {-in, in}) {
          const double u = std::clamp((ku + su) / m, -1.0, 1.0);
          const double v = std::clamp((kv + sv) / m, -1.0, 1.0);
          const Vec3 d = octahedralUnproject({u, v});
          const double e = angleDeg(d, c.decode(c.encode(d)));
          ASSERT_LE(e, bound + 1e-9);
          worst = std::max(worst, e);
        }
  EXPECT_NEAR(worst, bound, 1e-5);
  // Published: "max about 0.95" (Cigolle et al. 2014, oct 16 bits).
  EXPECT_NEAR(bound, 0.957, 0.001);
  EXPECT_NEAR(OctahedralCodec(10, OctahedralEncode::rtn).maxError().maxDeg, 0.2379, 0.0001);
}

TEST(Octahedral, BoundsHoldAndPreciseNeverWorse) {
  const auto dirs = makeDirections(DirectionSet::uniform, 200000, 21);
  for (int bits : {8, 10, 12}) {
    const OctahedralCodec rtn(bits, OctahedralEncode::rtn),
        precise(bits, OctahedralEncode::precise);
    const double bound = rtn.maxError().maxDeg;
    EXPECT_EQ(precise.maxError().maxDeg, bound);
    EXPECT_FALSE(precise.maxError().exact);
    for (const Vec3& d : dirs) {
      const double er = angleDeg(d, rtn.decode(rtn.encode(d)));
      const double ep = angleDeg(d, precise.decode(precise.encode(d)));
      ASSERT_LE(er, bound + 1e-12);
      ASSERT_LE(ep, er + 1e-12);
    }
  }
}

TEST(Octahedral, NonUnitInputGivesTheSameCode) {
  const OctahedralCodec c(8, OctahedralEncode::precise), r(8, OctahedralEncode::rtn);
  for (const Vec3& d : makeDirections(DirectionSet::uniform, 2000, 4))
    for (double s : {1e-300, 1e-30, 3.0, 1e30, 1e300}) {
      EXPECT_EQ(c.encode(s * d), c.encode(d));
      EXPECT_EQ(r.encode(s * d), r.encode(d));
    }
}

}  // namespace
}  // namespace povcodec
