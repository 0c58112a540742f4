// Octahedral codecs: exact codes, round trips, the exact rtn bound against its cells, the
// precise encoder never worse than rtn.
#include "povcodec/codecs/octahedral.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "povcodec/analysis/direction_sets.h"
#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/format/photon_map.h"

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

// oct24, the 24-bit map scheme: fixed inputs give these codes (worked by hand from the header's
// formulas: code = i * 4095 + j, i = floor(u * 2047 + 2047.5)), in these record bytes.
TEST(Oct24, ExactCodesAndBytes) {
  const OctahedralCodec& c = oct24Codec();
  EXPECT_EQ(c.name(), "oct12-rtn");
  EXPECT_EQ(c.codeCount(), kOct24CodeCount);
  EXPECT_EQ(kOct24CodeCount, 16769025u);
  EXPECT_EQ(c.invalidInputCode(), kOct24InvalidInputCode);
  struct Case {
    Vec3 d;
    uint32_t code;
  };
  for (Case k : {Case{{0, 1, 0}, 0x7FF000},      // +Y: (0, 0), i = j = 2047
                 Case{{1, 0, 0}, 0xFFD801},      // +X: (1, 0), i = 4094, j = 2047
                 Case{{0, 0, 1}, 0x7FF7FF},      // +Z: (0, 1)
                 Case{{0, -1, 0}, 0xFFE000},     // -Y: the corner (1, 1), the last code
                 Case{{1, 1, 0}, 12577792},      // (0.5, 0): 1023.5 rounds half up, i = 3071
                 Case{{1, 2, 3}, 9781931},       // (1/6, 1/2): i = 2388, j = 3071
                 Case{{1, -2, 3}, 12579498}}) {  // folded: (1/2, 5/6), i = 3071, j = 3753
    EXPECT_EQ(oct24Encode(k.d), k.code) << k.d.x << " " << k.d.y << " " << k.d.z;
    EXPECT_EQ(c.encode(k.d), k.code);
    PhotonRecord r{};
    writeDirectionCode(DirectionScheme::oct24, k.code, r);
    EXPECT_EQ(r.direction[0], k.code & 0xff);
    EXPECT_EQ(r.direction[1], (k.code >> 8) & 0xff);
    EXPECT_EQ(r.direction[2], k.code >> 16);
    EXPECT_EQ(readDirectionCode(DirectionScheme::oct24, r), k.code);
  }
  EXPECT_EQ(oct24Encode({NAN, 0, 0}), kOct24InvalidInputCode);
  EXPECT_EQ(oct24Encode({0, 0, 0}), kOct24InvalidInputCode);
  EXPECT_LT(angleDeg(oct24Decode(0xFFFFFF), {1, 0, 0}), 1e-12);  // above the last code: +X
  // The 16-bit schemes keep byte 17 zero and their code at 18-19, whatever the high bits.
  PhotonRecord r{};
  writeDirectionCode(DirectionScheme::fs264, 0x12345, r);
  EXPECT_EQ(r.direction[0], 0);
  EXPECT_EQ(r.direction[1], 0x45);
  EXPECT_EQ(r.direction[2], 0x23);
  EXPECT_EQ(readDirectionCode(DirectionScheme::tuned16, r), 0x2345u);
}

// Every one of the 16.8M codes decodes to a unit vector that encodes back to it (the square's
// folded edges: to the same direction), and random directions stay within the stated bound.
TEST(Oct24, EveryCodeRoundTripsAndBoundHolds) {
  const OctahedralCodec& c = oct24Codec();
  const ErrorBound bound = c.maxError();
  EXPECT_TRUE(bound.exact);
  std::vector<uint32_t> codes(4095), again(4095);
  std::vector<Vec3> d(4095), back(4095);
  for (uint32_t i = 0; i < 4095; ++i) {
    for (uint32_t j = 0; j < 4095; ++j) codes[j] = i * 4095 + j;
    c.decodeMany(codes, d);
    c.encodeMany(d, again);
    c.decodeMany(again, back);
    for (uint32_t j = 0; j < 4095; ++j) {
      ASSERT_NEAR(length(d[j]), 1, 1e-12);
      if (i != 0 && i != 4094 && j != 0 && j != 4094)
        ASSERT_EQ(again[j], codes[j]);
      else
        ASSERT_LT(angleDeg(back[j], d[j]), 1e-9) << codes[j];
    }
  }
  const auto dirs = makeDirections(DirectionSet::uniform, 600000, 24);
  std::vector<uint32_t> enc(dirs.size());
  std::vector<Vec3> dec(dirs.size());
  c.encodeMany(dirs, enc);
  c.decodeMany(enc, dec);
  for (size_t i = 0; i < dirs.size(); ++i) ASSERT_LE(angleDeg(dirs[i], dec[i]), bound.maxDeg);
}

// The decode works in integers up to the length (octahedralGridDirection): for every code it is
// the double inverse's direction to rounding, its y is exactly 0 on the fold and has the sign of
// the grid point's m - |k_u| - |k_v| elsewhere, and it is of unit length to a few ulp.
TEST(Oct24, DecodeIsTheInverseOfItsGridPoint) {
  const OctahedralCodec& c = oct24Codec();
  const int m = 2047;
  size_t onFold = 0;
  for (int i = 0; i < 4095; ++i)
    for (int j = 0; j < 4095; ++j) {
      const int ku = i - m, kv = j - m, y = m - std::abs(ku) - std::abs(kv);
      const Vec3 d = c.decode(uint32_t(i * 4095 + j));
      const Vec3 ref = octahedralUnproject({double(ku) / m, double(kv) / m});
      ASSERT_LT(dot(d - ref, d - ref), 1e-30) << i << " " << j;
      ASSERT_NEAR(length(d), 1, 1e-15) << i << " " << j;
      if (y == 0) {
        ASSERT_EQ(d.y, 0.0) << i << " " << j;
        ++onFold;
      } else {
        ASSERT_EQ(d.y > 0, y > 0) << i << " " << j;
      }
    }
  EXPECT_EQ(onFold, 4u * 2047);  // the square's inscribed diamond, |k_u| + |k_v| = 2047
}

// The worst case from below: per 1-degree strip, random directions never exceed the strip's
// stated max; just inside the corners of every cell in the worst strip, the largest error found
// comes within 1e-6 deg of the stated max (and never above it).
TEST(Oct24, WorstCaseFromBelow) {
  const OctahedralCodec& c = oct24Codec();
  const double bound = c.maxError().maxDeg;
  const std::vector<double> strips = octahedralRoundedMaxErrorByLatitude(12, 180);
  ASSERT_EQ(strips.size(), 180u);
  EXPECT_EQ(*std::max_element(strips.begin(), strips.end()), bound);
  EXPECT_NEAR(bound, 0.957 * 255 / 4095, 0.002);      // oct8's 0.957 scaled by the step
  for (double m : strips) EXPECT_GT(m, 0.3 * bound);  // 0.0208 at the poles, 0.0594 at most
  auto stripOf = [](Vec3 u) { return std::clamp(int(latitudeDeg(u) + 90), 0, 179); };
  for (const Vec3& d : makeDirections(DirectionSet::uniform, 600000, 25)) {
    const double e = angleDeg(d, c.decode(c.encode(d)));
    ASSERT_LE(e, strips[stripOf(d)] + 1e-12) << latitudeDeg(d);
  }
  const int worstStrip = int(std::max_element(strips.begin(), strips.end()) - strips.begin());
  const double m = 2047, in = 0.5 - 1e-9;
  double worst = 0;
  for (int ku = -2047; ku <= 2047; ++ku)
    for (int kv = -2047; kv <= 2047; ++kv) {
      const Vec3 centre = octahedralUnproject({ku / m, kv / m});
      if (std::abs(stripOf(centre) - worstStrip) > 1) continue;
      for (double su : {-in, in})
        for (double sv : {-in, in}) {
          const Vec3 d = octahedralUnproject(
              {std::clamp((ku + su) / m, -1.0, 1.0), std::clamp((kv + sv) / m, -1.0, 1.0)});
          const double e = angleDeg(d, c.decode(c.encode(d)));
          ASSERT_LE(e, bound + 1e-9);
          worst = std::max(worst, e);
        }
    }
  EXPECT_NEAR(worst, bound, 1e-6);
}

}  // namespace
}  // namespace povcodec
