// The ring-code machinery (ring_code.h): table validation, the row lookup, the polynomial
// arctangent, and the three nearest searches (all codes, two rows, fast) agreeing bit for bit on
// FS264, the FS family, Smith 2012 and tables with longitude offsets or without mirror symmetry.
#include "povcodec/codecs/ring_code.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/smith.h"

namespace povcodec {
namespace {

// A small deterministic generator (the same numbers on every platform).
struct Rng {
  uint64_t s;
  explicit Rng(uint64_t seed) : s(seed) {}
  uint64_t next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    uint64_t z = s;
    z = (z ^ (z >> 33)) * 0xff51afd7ed558ccdULL;
    return z ^ (z >> 33);
  }
  double unit() { return (next() >> 11) * 0x1p-53; }  // [0, 1)
  Vec3 direction() {                                  // uniform on the sphere
    const double y = 2 * unit() - 1, phi = 2 * kPi * unit(), r = std::sqrt(1 - y * y);
    return {r * std::cos(phi), y, r * std::sin(phi)};
  }
};

// The nearest-code definition, written out again here: every code scored as ring_code.h says.
uint32_t allCodesNearest(const std::vector<Vec3>& centres, Vec3 d) {
  const Vec3 u = normalized(d);
  uint32_t best = 0;
  double bestScore = -std::numeric_limits<double>::infinity();
  for (uint32_t k = 0; k < centres.size(); ++k) {
    const double s = (u.x * centres[k].x + u.y * centres[k].y) + u.z * centres[k].z;
    if (s > bestScore) {
      bestScore = s;
      best = k;
    }
  }
  return best;
}

std::vector<Vec3> allCentres(const RingCode& c) {
  std::vector<Vec3> v(c.codeCount());
  for (uint32_t k = 0; k < c.codeCount(); ++k) v[k] = c.decodeTrig(k);
  return v;
}

TEST(RingCode, RejectsMalformedTables) {
  auto make = [](std::vector<double> lat, std::vector<uint32_t> n) {
    RingTable t;
    t.latitude = std::move(lat);
    t.lngCount = std::move(n);
    return t;
  };
  const double h = kPi / 2;
  EXPECT_THROW(RingCode(make({-h, h}, {1})), std::invalid_argument);  // sizes differ
  EXPECT_THROW(RingCode(make({-h, 0.1, 0.1, h}, {1, 8, 8, 1})), std::invalid_argument);
  EXPECT_THROW(RingCode(make({-h, 0, h}, {2, 8, 1})), std::invalid_argument);  // 2 at a pole
  // Too few codes: the rounding worst case is not below the row gap, so the two-row search
  // would be unproven.
  EXPECT_THROW(RingCode(make({-h, 0, h}, {1, 2, 1})), std::invalid_argument);
  RingTable off = fsRingTable(56, 4096);
  off.lngOffset.assign(56, 1.0);  // offsets are fractions of a cell
  EXPECT_THROW(RingCode{off}, std::invalid_argument);
}

TEST(RingCode, RowOfEveryCode) {
  for (const RingCode* c : {&fs264RingCode(), &smith16RingCode()}) {
    const auto base = c->latBase();
    for (uint32_t k = 0; k < c->codeCount(); ++k) {
      const int r = c->rowOf(k);
      ASSERT_TRUE(base[r] <= k && (r + 1 == c->rowCount() || k < base[r + 1])) << k;
    }
  }
  const RingCode fs18(fsRingTable(fsLatCount(18), 1 << 18));
  const auto base = fs18.latBase();
  for (uint32_t k = 0; k < fs18.codeCount(); ++k) {
    const int r = fs18.rowOf(k);
    ASSERT_TRUE(base[r] <= k && (r + 1 == fs18.rowCount() || k < base[r + 1])) << k;
  }
}

TEST(RingCode, FastArctangentError) {
  // Every octant, ratios dense in [0, 1] and both signs; the fast encoder assumes < 2.4e-10.
  double worst = 0;
  const int n = 1 << 20;
  for (int i = 0; i <= n; ++i) {
    const double a = static_cast<double>(i) / n;
    for (double sx : {1.0, -1.0})
      for (double sz : {1.0, -1.0}) {
        // Modulo 2 pi: on the seam fastAtan2 gives +pi where atan2(-0, -1) gives -pi.
        auto err = [](double z, double x) {
          return std::fabs(std::remainder(RingCode::fastAtan2(z, x) - std::atan2(z, x), 2 * kPi));
        };
        worst = std::max({worst, err(sz * a, sx), err(sz, sx * a)});
      }
  }
  RecordProperty("fastAtan2_max_error_rad", std::to_string(worst));
  EXPECT_LT(worst, 2.4e-10);
  // The seam: z = -0 gives +pi (the same code as -pi), the origin gives 0.
  EXPECT_EQ(RingCode::fastAtan2(-0.0, -1.0), kPi);
  EXPECT_EQ(RingCode::fastAtan2(0.0, 0.0), 0.0);
}

// Random directions: the all-codes definition, the two-row reference and the fast encoder.
void checkAgreement(const RingCode& c, int allCodes, int random, uint64_t seed) {
  const std::vector<Vec3> centres = allCentres(c);
  Rng rng(seed);
  for (int i = 0; i < random; ++i) {
    Vec3 d = rng.direction();
    if (i % 4 == 1) d = (1 + 9 * rng.unit()) * d;  // non-unit input
    const uint32_t ref = c.encodeNearestReference(d);
    ASSERT_EQ(c.encodeNearest(d), ref) << d.x << " " << d.y << " " << d.z;
    if (i < allCodes) {
      ASSERT_EQ(allCodesNearest(centres, d), ref) << i;
    }
  }
}

TEST(RingCode, NearestSearchesAgreeFs264) {
  // 10k directions against all 65536 codes, 2 million fast against reference
  // (10^8 in DISABLED_ManyRandom, run with --gtest_also_run_disabled_tests).
  checkAgreement(fs264RingCode(), 10000, 2000000, 1);
}

TEST(RingCode, NearestSearchesAgreeFamilyAndSmith) {
  checkAgreement(smith16RingCode(), 3000, 200000, 2);
  for (int bits : {12, 14, 18}) {
    const RingCode c(fsRingTable(fsLatCount(bits), uint64_t{1} << bits));
    checkAgreement(c, bits == 18 ? 300 : 3000, 100000, 3 + bits);
  }
}

TEST(RingCode, NearestSearchesAgreeWithOffsetsAndWithoutSymmetry) {
  // Half-cell offsets on alternate rows (mirrored, so still symmetric)...
  RingTable t = fsRingTable(fsLatCount(14), 1 << 14);
  t.lngOffset.assign(t.latitude.size(), 0.0);
  for (size_t r = 0; r < t.latitude.size(); ++r)
    t.lngOffset[r] = (std::min(r, t.latitude.size() - 1 - r) % 2) ? 0.5 : 0.0;
  const RingCode staggered(t);
  EXPECT_TRUE(staggered.symmetric());
  checkAgreement(staggered, 3000, 100000, 40);
  // ...and offsets on the north half only: no mirror symmetry, the whole sphere is stored.
  for (size_t r = t.latitude.size() / 2; r < t.latitude.size(); ++r) t.lngOffset[r] = 0.25;
  t.lngOffset.back() = 0;  // the pole
  const RingCode lopsided(t);
  EXPECT_FALSE(lopsided.symmetric());
  checkAgreement(lopsided, 3000, 100000, 41);
  for (uint32_t k = 0; k < lopsided.codeCount(); k += 7)
    ASSERT_EQ(lopsided.encodeNearest(lopsided.decodeF64(k)), k);
}

// The nearest code among every code of every row within 1.5 row gaps of u's latitude: a
// superset of the candidates that needs only "angle >= latitude difference" and "the nearest
// code is within Eseed < one row gap" (ring_code.h), not the two-row argument.
uint32_t prunedAllCodes(const RingCode& c, const std::vector<Vec3>& centres, Vec3 d) {
  const Vec3 u = normalized(d);
  const double phi = std::atan2(u.y, std::sqrt(u.x * u.x + u.z * u.z));
  const auto lat = c.latitude();
  const auto base = c.latBase();
  uint32_t best = 0;
  double bestScore = -2;
  for (int r = 0; r < c.rowCount(); ++r) {
    if (std::fabs(lat[r] - phi) > 1.5 * c.minRowGapRad()) continue;
    const uint32_t end = r + 1 < c.rowCount() ? base[r + 1] : c.codeCount();
    for (uint32_t k = base[r]; k < end; ++k) {
      const double s = RingCode::score(u, centres[k]);
      if (s > bestScore) {
        bestScore = s;
        best = k;
      }
    }
  }
  return best;
}

// v and its six one-ulp neighbours.
std::vector<Vec3> withUlps(Vec3 v) {
  std::vector<Vec3> out{v};
  for (int i = 0; i < 6; ++i) {
    Vec3 w = v;
    double& x = i / 2 == 0 ? w.x : i / 2 == 1 ? w.y : w.z;
    x = std::nextafter(x, (i % 2 ? 1 : -1) * std::numeric_limits<double>::infinity());
    out.push_back(w);
  }
  return out;
}

TEST(RingCode, PrunedAllCodesSearch) {
  // 200k random directions, and adversarial ones: for every fourth code its centre, the
  // rounding cell's edges and corner, and the circumcentre of it, its row neighbour and the
  // nearest code of the row above (a Voronoi vertex or close), each with its one-ulp
  // neighbours.
  const RingCode& c = fs264RingCode();
  const std::vector<Vec3> centres = allCentres(c);
  Rng rng(7);
  for (int i = 0; i < 200000; ++i) {
    const Vec3 u = rng.direction();
    const uint32_t best = prunedAllCodes(c, centres, u);
    ASSERT_EQ(c.encodeNearestReference(u), best) << i;
    ASSERT_EQ(c.encodeNearest(u), best) << i;
  }
  const auto lat = c.latitude();
  const auto count = c.lngCount();
  const auto base = c.latBase();
  auto dir = [](double la, double lo) {
    return Vec3{std::cos(la) * std::cos(lo), std::sin(la), std::cos(la) * std::sin(lo)};
  };
  for (uint32_t k = 0; k < c.codeCount(); k += 4) {
    const int r = c.rowOf(k);
    const uint32_t n = count[r], j = k - base[r];
    const double lng = (static_cast<double>(j) / n - 0.5) * 2 * kPi, h = kPi / n;
    const double g = c.minRowGapRad() / 2;
    std::vector<Vec3> points = {centres[k], dir(lat[r], lng + h), dir(lat[r] + g, lng),
                                dir(lat[r] + g, lng + h)};
    if (r + 1 < c.rowCount() && n > 1) {
      const Vec3 a = centres[k], b = centres[base[r] + (j + 1) % n];
      const Vec3 apex = centres[c.encodeNearest(dir(lat[r + 1], lng))];
      Vec3 v = normalized(cross(b - a, apex - a));
      points.push_back(dot(v, a) < 0 ? -1.0 * v : v);
    }
    for (Vec3 p : points)
      for (Vec3 q : withUlps(p)) {
        const uint32_t best = prunedAllCodes(c, centres, q);
        ASSERT_EQ(c.encodeNearestReference(q), best) << k;
        ASSERT_EQ(c.encodeNearest(q), best) << k;
      }
  }
}

TEST(RingCode, FamilyBoundsConfirmedFromBelow) {
  // Exact worst cases of the FS family's smaller sizes and Smith's, against dense sampling
  // around the worst point (FS264's own are in fs264_test).
  auto check = [](const RingCode& c, RingEncoder e) {
    const RingWorstCase w = c.exactMaxError(e, RingDecoder::trig);
    Rng rng(12);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const double s = i % 2 ? 1e-4 : 1e-7;
      const Vec3 p =
          normalized({w.where.x + s * (2 * rng.unit() - 1), w.where.y + s * (2 * rng.unit() - 1),
                      w.where.z + s * (2 * rng.unit() - 1)});
      worst = std::max(worst, angleDeg(p, c.decodeTrig(c.encode(e, p))));
    }
    EXPECT_LE(worst, w.maxDeg + 1e-9);
    EXPECT_GE(worst, w.maxDeg - 1e-4);
  };
  for (int bits : {12, 14}) {
    const RingCode c(fsRingTable(fsLatCount(bits), uint64_t{1} << bits));
    check(c, RingEncoder::nearest);
    check(c, RingEncoder::rounding);
  }
  check(smith16RingCode(), RingEncoder::nearest);
  check(smith16RingCode(), RingEncoder::rounding);
}

TEST(RingCode, DISABLED_ManyRandom) {
  // 10^8 random directions, fast against reference (minutes); 300k against all 65536 codes.
  checkAgreement(fs264RingCode(), 300000, 100000000, 99);
}

TEST(RingCode, DecodersNeverReadOutOfBounds) {
  // Any 32-bit value: codes past the end decode like code 0 (the south pole).
  const RingCode& c = fs264RingCode();
  const Vec3 south = c.decodeTrig(0);
  EXPECT_EQ(south.y, -1.0);
  Rng rng(5);
  for (int i = 0; i < 20000; ++i) {
    const uint32_t code = i < 8 ? (0xFFFFFFFFu - i) : static_cast<uint32_t>(rng.next());
    for (RingDecoder d :
         {RingDecoder::trig, RingDecoder::tableF64, RingDecoder::tableF32, RingDecoder::tableI16,
          RingDecoder::tableI8, RingDecoder::tableI8Renormalised}) {
      const Vec3 v = c.decode(d, code);
      if (code >= c.codeCount()) {
        EXPECT_EQ(v.y, -1.0);
      }
      ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    }
  }
}

TEST(RingCode, InvalidInputIsCodeZero) {
  const RingCode& c = fs264RingCode();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (Vec3 d : {Vec3{0, 0, 0}, Vec3{-0.0, 0, -0.0}, Vec3{nan, 0, 1}, Vec3{1, nan, 0},
                 Vec3{0, 0, nan}, Vec3{inf, 0, 0}, Vec3{0, -inf, 0}, Vec3{1, 1, inf}})
    for (RingEncoder e :
         {RingEncoder::rounding, RingEncoder::nearestReference, RingEncoder::nearest})
      EXPECT_EQ(c.encode(e, d), kRingInvalidInputCode);
}

}  // namespace
}  // namespace povcodec
