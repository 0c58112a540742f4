// Spherical Fibonacci: the points, the inverse mapping against brute force, the exact bound.
#include "povcodec/codecs/fibonacci.h"

#include <gtest/gtest.h>

#include "povcodec/analysis/direction_sets.h"

namespace povcodec {
namespace {

constexpr uint32_t kN = 65536;

// The nearest point by brute force over the points whose y is near d's (|j - i| < band).
uint32_t nearestByBand(const std::vector<Vec3>& pts, Vec3 d) {
  const double n = pts.size();
  const int64_t guess = int64_t((1 - d.y) * n / 2);
  const int64_t band = int64_t(0.03 * n / 2) + 4;  // 1.7 degrees: far beyond the cell radius
  double best = 1e9;
  uint32_t bi = 0;
  for (int64_t j = std::max<int64_t>(0, guess - band);
       j <= std::min<int64_t>(int64_t(n) - 1, guess + band); ++j) {
    const Vec3 e = pts[size_t(j)] - d;
    if (dot(e, e) < best) best = dot(e, e), bi = uint32_t(j);
  }
  return bi;
}

std::vector<Vec3> allPoints() {
  std::vector<Vec3> p(kN);
  for (uint32_t i = 0; i < kN; ++i) p[i] = sphericalFibonacciPoint(i, kN);
  return p;
}

TEST(SphericalFibonacci, Points) {
  const Vec3 p0 = sphericalFibonacciPoint(0, kN);
  EXPECT_DOUBLE_EQ(p0.y, 1 - 1.0 / kN);
  EXPECT_DOUBLE_EQ(p0.x, std::sqrt(1.0 * (2 * kN - 1)) / kN);  // longitude 0
  EXPECT_DOUBLE_EQ(sphericalFibonacciPoint(kN - 1, kN).y, -(1 - 1.0 / kN));
  for (uint32_t i = 0; i < kN; i += 97)
    EXPECT_NEAR(length(sphericalFibonacciPoint(i, kN)), 1, 1e-15);
  const SphericalFibonacciCodec c(kN, FibonacciDecode::formula);
  EXPECT_EQ(c.bits(), 16);
  EXPECT_EQ(c.encode({0, 1, 0}), 0u);
  EXPECT_EQ(c.encode({0, -1, 0}), kN - 1);
  EXPECT_EQ(c.encode({NAN, 0, 0}), c.invalidInputCode());
  EXPECT_LT(angleDeg(c.decode(c.invalidInputCode()), {1, 0, 0}), 0.62);
  EXPECT_EQ(c.decode(kN + 5).y, c.decode(5).y);  // codes beyond n wrap
}

TEST(SphericalFibonacci, EncoderReturnsTheNearestPoint) {
  const SphericalFibonacciCodec c(kN, FibonacciDecode::formula);
  const auto pts = allPoints();
  for (DirectionSet set : kDirectionSets)
    for (const Vec3& d : makeDirections(set, set == DirectionSet::uniform ? 100000 : 30000, 8)) {
      const uint32_t want = nearestByBand(pts, d), got = c.encode(d);
      if (got != want) {  // a tie is fine; anything else is not
        ASSERT_NEAR(angleDeg(d, pts[got]), angleDeg(d, pts[want]), 1e-12)
            << directionSetName(set) << " " << d.x << " " << d.y << " " << d.z;
      }
    }
}

TEST(SphericalFibonacci, TableDecodeIsTheFormula) {
  const SphericalFibonacciCodec f(kN, FibonacciDecode::formula), t(kN, FibonacciDecode::table);
  for (uint32_t i = 0; i < kN; ++i) {
    const Vec3 a = f.decode(i), b = t.decode(i);
    ASSERT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << i;
  }
}

TEST(SphericalFibonacci, ExactBoundAndCells) {
  const SphericalFibonacciCodec c(kN, FibonacciDecode::formula);
  const ErrorBound b = c.maxError();
  EXPECT_TRUE(b.exact);
  // Published: max about 0.611 degrees (Keinert et al. 2015, 16 bits); any 16-bit code is at
  // least 0.4922 (a hexagonal covering).
  EXPECT_NEAR(b.maxDeg, 0.611, 0.611 * 0.01);
  EXPECT_GT(b.maxDeg, 0.4922);
  // The Voronoi corners of a cell are equidistant from three points, nearest of all.
  for (uint32_t i : {0u, 1u, 5u, 1000u, 32768u, kN - 1}) {
    const auto v = sphericalFibonacciCellVertices(i, kN);
    ASSERT_GE(v.size(), 3u);
    for (const Vec3& corner : v) {
      const double e = angleDeg(corner, c.decode(c.encode(corner)));
      EXPECT_NEAR(e, angleDeg(corner, c.decode(i)), 1e-9);
      EXPECT_LE(e, b.maxDeg + 1e-9);
    }
  }
  // The bound is reached at a corner of the cells next to the poles (points 1, 2, 4 and their
  // mirrors: 0.6106; elsewhere cells stay below 0.575), which uniform samples seldom hit.
  double corner = 0;
  for (const Vec3& v : sphericalFibonacciCellVertices(1, kN))
    corner = std::max(corner, angleDeg(v, c.decode(c.encode(v))));
  EXPECT_NEAR(corner, b.maxDeg, 1e-9);
  double sampled = 0;
  for (const Vec3& d : makeDirections(DirectionSet::uniform, 200000, 3))
    sampled = std::max(sampled, angleDeg(d, c.decode(c.encode(d))));
  EXPECT_LE(sampled, b.maxDeg);
  EXPECT_GT(sampled, 0.5);
}

}  // namespace
}  // namespace povcodec
