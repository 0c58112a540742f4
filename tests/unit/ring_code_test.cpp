// The ring-code machinery (ring_code.h): table validation, the row lookup, the polynomial
// arctangent, and the three nearest searches (all codes, two rows, fast) agreeing bit for bit on
// FS264, the FS family, Smith 2012 and tables with longitude offsets or without mirror symmetry.
#include "povcodec/codecs/ring_code.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "codecs/ring_code_private.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/smith.h"
#include "random_directions.h"

namespace povcodec {
namespace {

using test::latLng;
using test::Rng;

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

// The fast encoder one by one and in batches (encodeNearestMany: the AVX2 kernel where the CPU
// has it) against the two-row reference, on every direction of `in`.
void checkFastEqualsReference(const RingCode& c, const std::vector<Vec3>& in) {
  std::vector<uint32_t> batch(in.size());
  c.encodeNearestMany(in, batch);
  for (size_t i = 0; i < in.size(); ++i) {
    const uint32_t ref = c.encodeNearestReference(in[i]);
    ASSERT_EQ(c.encodeNearest(in[i]), ref)
        << i << ": " << in[i].x << " " << in[i].y << " " << in[i].z;
    ASSERT_EQ(batch[i], ref) << i << ": " << in[i].x << " " << in[i].y << " " << in[i].z;
  }
}

// The batch kernel (AVX2 where the CPU has it) against the scalar one, lane for lane: the same
// decision and, where it decides, the same code.
void checkKernelLanes(const RingCode& c, std::span<const Vec3> in) {
  std::vector<uint32_t> codes(in.size());
  std::vector<uint8_t> decided(in.size());
  c.kernelDecidesMany(in, codes, decided);
  for (size_t i = 0; i < in.size(); ++i) {
    uint32_t code = 0;
    const bool one = c.kernelDecides(in[i], &code);
    ASSERT_EQ(decided[i] != 0, one) << i << ": " << in[i].x << " " << in[i].y << " " << in[i].z;
    if (one) {
      ASSERT_EQ(codes[i], code) << i;
    }
  }
}

// Random directions: the all-codes definition, the two-row reference and the fast encoder (one
// by one and in batches of 4096).
void checkAgreement(const RingCode& c, int allCodes, int random, uint64_t seed) {
  const std::vector<Vec3> centres = allCentres(c);
  Rng rng(seed);
  std::vector<Vec3> chunk;
  for (int i = 0; i < random; ++i) {
    Vec3 d = rng.direction();
    if (i % 4 == 1) d = (1 + 9 * rng.unit()) * d;  // non-unit input
    if (i < allCodes) {
      ASSERT_EQ(allCodesNearest(centres, d), c.encodeNearestReference(d)) << i;
    }
    chunk.push_back(d);
    if (chunk.size() == 4096 || i + 1 == random) {
      checkFastEqualsReference(c, chunk);
      if (testing::Test::HasFatalFailure()) return;
      chunk.clear();
    }
  }
}

TEST(RingCode, NearestSearchesAgreeFs264) {
  // 10k directions against all 65536 codes, 2 million fast against reference
  // (10^8 in DISABLED_ManyRandom, run with --gtest_also_run_disabled_tests).
  checkAgreement(fs264RingCode(), 10000, 2000000, 1);
}

TEST(RingCode, GeneralPathAgreesWithReference) {
  // encodeNearest is the kernel or else the general path: each half on its own.
  for (const RingCode* c : {&fs264RingCode(), &smith16RingCode()}) {
    Rng rng(21);
    for (int i = 0; i < 300000; ++i) {
      Vec3 d = rng.direction();
      if (i % 3 == 1) d = (0.1 + 9 * rng.unit()) * d;
      const uint32_t ref = c->encodeNearestReference(d);
      ASSERT_EQ(c->encodeNearestGeneral(d), ref) << i;
      uint32_t code = 0;
      if (c->kernelDecides(d, &code)) {
        ASSERT_EQ(code, ref) << i;
      }
    }
  }
}

// K2's and K3's conditions on the pair of rows r, r + 1 (docs/ring-code.md), written out again:
// each row a pole or of >= 6 codes, the two score errors e(q) within 1e-10 together, and the
// within-row margin 0.0017 hLo cos(lat)/n^2 >= 1e-12 of each row that is not a pole.
bool kernelPairAllowed(const RingCode& c, int r) {
  const auto lat = c.latitude();
  const auto n = c.lngCount();
  auto pole = [&](int q) { return std::fabs(lat[q]) == kPi / 2; };
  auto cosLat = [&](int q) { return pole(q) ? 0.0 : std::cos(lat[q]); };
  auto e = [&](int q) {
    const double x = kPi / n[q];
    return pole(q) ? 1e-15
                   : cosLat(q) * (std::pow(x, 10) / 3628800 + 2.5e-10 * std::sin(x)) + 1e-15;
  };
  auto margin = [&](int q, double hLo) {
    return pole(q) || 0.0017 * hLo * cosLat(q) / (double(n[q]) * n[q]) >= 1e-12;
  };
  if (r + 1 >= c.rowCount()) return false;
  for (int q : {r, r + 1})
    if (pole(q) ? n[q] != 1 : n[q] < 6) return false;
  if (!(e(r) + e(r + 1) <= 1e-10) || (pole(r) && pole(r + 1))) return false;
  if (!pole(r) && !pole(r + 1)) {
    const double hLo = std::min(cosLat(r), cosLat(r + 1));
    return margin(r, hLo) && margin(r + 1, hLo);
  }
  const int q = pole(r) ? r + 1 : r;
  const double s = std::fabs(std::sin(lat[q]));
  return margin(q, s * (1 - s) / cosLat(q));
}

TEST(RingCode, KernelDeclinesWhereItMust) {
  // Every way the kernel can leave a direction to the general path, and that it decides the
  // rest: docs/ring-code.md, K1 to K3.
  const RingCode& c = fs264RingCode();
  const auto lat = c.latitude();
  const auto count = c.lngCount();
  uint32_t code = 0;
  auto declines = [&](Vec3 d) { return !c.kernelDecides(d, &code); };
  // Most uniform directions: the kernel (and its codes are the reference's).
  Rng rng(31);
  int decided = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const Vec3 d = rng.direction();
    if (c.kernelDecides(d, &code)) {
      ++decided;
      ASSERT_EQ(code, c.encodeNearestReference(d));
    }
  }
  EXPECT_GT(decided, 0.99 * n);
  // The polar caps (|y| >= 0.98) are the kernel's too, the exact poles included.
  for (Vec3 d : {Vec3{0.1, 0.995, 0.02}, Vec3{0.0, -1.0, 0.0}, Vec3{0.0, 1.0, 0.0},
                 Vec3{-0.05, -0.99, 0.1}, Vec3{1e-9, 1.0, -1e-9}}) {
    EXPECT_FALSE(declines(d)) << d.x << " " << d.y << " " << d.z;
    EXPECT_EQ(code, c.encodeNearestReference(d)) << d.x << " " << d.y << " " << d.z;
  }
  // Invalid and extreme input.
  EXPECT_TRUE(declines({std::nan(""), 0.0, 1.0}));
  EXPECT_TRUE(declines({std::numeric_limits<double>::infinity(), 0.0, 0.0}));
  EXPECT_TRUE(declines({0.0, 0.0, 0.0}));
  EXPECT_TRUE(declines({1e-150, 1e-150, 0.0}));
  EXPECT_TRUE(declines({1e150, 0.0, 1e150}));
  EXPECT_FALSE(declines({0.6, 0.1, 0.8}));
  // Half-way between two codes of the lower row only, of the upper row only (rows 150, 151 at
  // latitude a quarter of the gap from either: the nearest code is clear in latitude).
  const int r = 150;
  const double gap = lat[r + 1] - lat[r];
  for (int q : {r, r + 1}) {
    const double edge = (7.5 / count[q] - 0.5) * 2 * kPi;  // between codes 7 and 8 of row q
    for (double phi : {lat[r] + 0.25 * gap, lat[r] + 0.75 * gap}) {
      EXPECT_TRUE(declines(latLng(phi, edge))) << q << " " << phi;
      EXPECT_FALSE(declines(latLng(phi, edge + 0.01 * 2 * kPi / count[q]))) << q << " " << phi;
    }
  }
  // Scores within 1e-9: on the boundary between the two rows' cells (found by bisection in
  // latitude at a code's longitude), and 1e-6 rad to either side.
  const double lng = (3.0 / count[r] - 0.5) * 2 * kPi;
  double lo = lat[r], hi = lat[r + 1];
  const uint32_t lower = c.encodeNearestReference(latLng(lo, lng));
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (c.encodeNearestReference(latLng(mid, lng)) == lower ? lo : hi) = mid;
  }
  EXPECT_TRUE(declines(latLng(lo, lng)));
  EXPECT_TRUE(declines(latLng(hi, lng)));
  EXPECT_FALSE(declines(latLng(lo - 1e-6, lng)));
  EXPECT_FALSE(declines(latLng(hi + 1e-6, lng)));
  // Pairs of rows that fail K2's or K3's conditions carry the pair's NaN, and the others
  // decide: every pair of FS264, fs12, fs14, Smith 2012 and a tiny FS table (8 rows, 64 codes:
  // rows of 6 to 14 codes far from the poles, whose scores are not accurate enough), at a
  // code's longitude a fifth of the way up the gap (the lower row wins clearly).
  const RingCode fs12(fsRingTable(fsLatCount(12), 1 << 12));
  const RingCode fs14(fsRingTable(fsLatCount(14), 1 << 14));
  const RingCode tiny(fsRingTable(8, 64));
  int allowedPairs = 0, refusedPairs = 0;
  for (const RingCode* t : {&c, &fs12, &fs14, &smith16RingCode(), &tiny}) {
    for (int q = 0; q + 1 < t->rowCount(); ++q) {
      const double lo = t->latitude()[q], hi = t->latitude()[q + 1];
      const double lngCentre = ((0.0 + t->lngOffset()[q]) / t->lngCount()[q] - 0.5) * 2 * kPi;
      const Vec3 d = latLng(lo + 0.2 * (hi - lo), lngCentre + 0.1 / t->lngCount()[q]);
      const bool allowed = kernelPairAllowed(*t, q);
      (allowed ? allowedPairs : refusedPairs) += 1;
      EXPECT_EQ(t->kernelDecides(d, &code), allowed) << t->codeCount() << " " << q;
      if (allowed) {
        EXPECT_EQ(code, t->encodeNearestReference(d)) << t->codeCount() << " " << q;
      }
    }
  }
  EXPECT_GT(refusedPairs, 6);  // the tiny table's
  EXPECT_GT(allowedPairs, 400);
}

TEST(RingCode, RowBoundariesOneByOneAndInBatches) {
  // Points on the boundary between the cells of two rows (bisection in latitude at several
  // longitudes, both sides kept, the polar caps and the pole pairs included), where the
  // kernel's lead is below its margin, and in small tables whose rows of few codes it decides
  // only under K2's and K3's conditions; the batch kernel makes the scalar one's decisions
  // there and elsewhere.
  std::vector<const RingCode*> codes = {&fs264RingCode(), &smith16RingCode()};
  const RingCode fs12(fsRingTable(fsLatCount(12), 1 << 12));
  const RingCode fs14(fsRingTable(fsLatCount(14), 1 << 14));
  codes.push_back(&fs12);
  codes.push_back(&fs14);
  for (const RingCode* c : codes) {
    std::vector<Vec3> points;
    const auto lat = c->latitude();
    for (int r = 0; r + 1 < c->rowCount(); ++r) {
      const int longitudes = c->codeCount() <= (1 << 14) ? 64 : 8;
      for (int k = 0; k < longitudes; ++k) {
        const double lng = (k + 0.37) / longitudes * 2 * kPi - kPi;
        double lo = lat[r], hi = lat[r + 1];
        const uint32_t lower = c->encodeNearestReference(latLng(lo, lng));
        for (int i = 0; i < 80; ++i) {
          const double mid = 0.5 * (lo + hi);
          (c->encodeNearestReference(latLng(mid, lng)) == lower ? lo : hi) = mid;
        }
        points.push_back(latLng(lo, lng));
        points.push_back(latLng(hi, lng));
      }
    }
    checkFastEqualsReference(*c, points);
    checkKernelLanes(*c, points);
    // And the kernel's other cases: random directions, half-way longitudes of every row.
    Rng rng(c->rowCount());
    points.clear();
    for (int i = 0; i < 20000; ++i) points.push_back((0.5 + rng.unit()) * rng.direction());
    for (int r = 0; r < c->rowCount(); ++r) {
      const double n = c->lngCount()[r];
      for (double j : {0.5, 7.5, n - 0.5})
        points.push_back(latLng(lat[r], ((j + c->lngOffset()[r]) / n - 0.5) * 2 * kPi));
    }
    checkKernelLanes(*c, points);
  }
}

TEST(RingCode, NearUnitLengthTakesTheShortInverse) {
  // Directions whose d.d is within 2^-26 of 1 skip the square root and the division (the
  // kernel's nearUnit); the others do not. Cell boundaries between rows (where the kernel's
  // lead is smallest) and random directions, scaled so that d.d - 1 falls on either side of
  // 2^-26 and mixed in one batch so that a block of four holds both kinds: the same codes as
  // the reference, and the batch kernel the scalar one's decisions.
  const double scales[] = {1.0,
                           std::sqrt(1 + 0x1p-28),
                           std::sqrt(1 - 0x1p-27),
                           std::sqrt(1 + 0x1p-26 * (1 - 0x1p-20)),
                           std::sqrt(1 - 0x1p-26 * (1 - 0x1p-20)),
                           std::sqrt(1 + 0x1p-26 * (1 + 0x1p-20)),
                           std::sqrt(1 - 0x1p-26 * (1 + 0x1p-20)),
                           1 + 1e-6,
                           1 - 1e-6};
  for (const RingCode* c : {&fs264RingCode(), &smith16RingCode()}) {
    std::vector<Vec3> points;
    const auto lat = c->latitude();
    size_t k = 0;
    for (int r = 0; r + 1 < c->rowCount(); ++r)
      for (int i = 0; i < 4; ++i) {
        const double lng = (i + 0.37) / 4 * 2 * kPi - kPi;
        double lo = lat[r], hi = lat[r + 1];
        const uint32_t lower = c->encodeNearestReference(latLng(lo, lng));
        for (int step = 0; step < 80; ++step) {
          const double mid = 0.5 * (lo + hi);
          (c->encodeNearestReference(latLng(mid, lng)) == lower ? lo : hi) = mid;
        }
        points.push_back(scales[k++ % std::size(scales)] * latLng(lo, lng));
        points.push_back(scales[k++ % std::size(scales)] * latLng(hi, lng));
      }
    Rng rng(5);
    for (int i = 0; i < 50000; ++i)
      points.push_back(scales[k++ % std::size(scales)] * rng.direction());
    checkFastEqualsReference(*c, points);
    checkKernelLanes(*c, points);
  }
}

TEST(RingCode, BatchEqualsOneByOne) {
  // encodeNearestMany over every length 0 .. 70 (the AVX2 blocks of four and their tails),
  // starting at every offset mod 32 bytes (directions are 24 bytes apart), with special inputs
  // mixed in.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double denorm = std::numeric_limits<double>::denorm_min();
  std::vector<Vec3> pool = {
      {0, 0, 0},       {nan, 0, 1},         {0, -inf, 0},           {1, 1, inf},
      {0, 1, 0},       {0, -1, 0},          {-1, 0, 0.0},           {-1, 0, -0.0},
      {denorm, 0, 0},  {1e-300, 2e-300, 0}, {1e300, -1e300, 3e299}, {DBL_MAX, 0, 0},
      {0.6, 0.0, 0.8}, {-0.0, 0.3, -0.0},   {1e-8, 1, 1e-8}};
  Rng rng(17);
  while (pool.size() < 200) {
    Vec3 d = rng.direction();
    if (pool.size() % 5 == 0) d = (1e-3 + 1e3 * rng.unit()) * d;
    pool.push_back(d);
  }
  for (const RingCode* c : {&fs264RingCode(), &smith16RingCode()}) {
    for (size_t length = 0; length <= 70; ++length)
      for (size_t start = 0; start < 4; ++start) {
        const std::span<const Vec3> in(pool.data() + start, length);
        std::vector<uint32_t> out(length + 1, 0xDEADBEEF);
        c->encodeNearestMany(in, std::span(out.data(), length));
        for (size_t i = 0; i < length; ++i)
          ASSERT_EQ(out[i], c->encodeNearestReference(in[i])) << length << " " << start << " " << i;
        ASSERT_EQ(out[length], 0xDEADBEEF);  // nothing written past the end
        checkKernelLanes(*c, in);
      }
  }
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
// code is within Eseed < one row gap" (docs/ring-code.md), not the two-row argument.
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

// The polar caps (|y| >= 0.98, the kernel's h buckets and pole pairs): fast (one by one and in
// one batch) == two-row reference == the pruned all-codes search on every point, and the batch
// kernel makes the scalar kernel's decisions lane for lane.
void checkPolarPoints(const RingCode& c, const std::vector<Vec3>& centres,
                      const std::vector<Vec3>& points) {
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 q = points[i];
    ASSERT_EQ(c.encodeNearestReference(q), prunedAllCodes(c, centres, q))
        << i << ": " << q.x << " " << q.y << " " << q.z;
  }
  checkFastEqualsReference(c, points);
  checkKernelLanes(c, points);
}

TEST(RingCode, PolarCapsFs264) {
  const RingCode& c = fs264RingCode();
  const std::vector<Vec3> centres = allCentres(c);
  const auto lat = c.latitude();
  const auto count = c.lngCount();
  const auto base = c.latBase();
  const int L = c.rowCount();
  auto polarRow = [&](int r) { return std::fabs(std::sin(lat[r])) >= 0.97; };
  std::vector<Vec3> points;
  auto add = [&](Vec3 v) {
    for (Vec3 w : withUlps(v)) points.push_back(w);
  };
  // Every code centre of the polar rows, its cell edges in longitude (half-way to the next
  // code) and in latitude (half-way to either neighbouring row), and the corners; each with
  // its one-ulp neighbours.
  int rows = 0;
  for (int r = 0; r < L; ++r) {
    if (!polarRow(r)) continue;
    ++rows;
    const double down = r > 0 ? 0.5 * (lat[r - 1] + lat[r]) : lat[r];
    const double up = r + 1 < L ? 0.5 * (lat[r] + lat[r + 1]) : lat[r];
    for (uint32_t j = 0; j < count[r]; ++j) {
      const double lng = (static_cast<double>(j) / count[r] - 0.5) * 2 * kPi;
      const double half = kPi / count[r];
      add(centres[base[r] + j]);
      for (double la : {lat[r], down, up})
        for (double lo : {lng, lng + half, lng - half}) add(latLng(la, lo));
    }
  }
  EXPECT_EQ(rows, 36);  // 18 rows at each pole
  // Voronoi vertices: the circumcentre of two codes adjacent in a polar row and each of the
  // two codes nearest them in the rows above and below (the pole itself, next to a pole).
  for (int r = 0; r < L; ++r) {
    if (!polarRow(r) || count[r] < 2) continue;
    for (uint32_t j = 0; j < count[r]; ++j) {
      const Vec3 a = centres[base[r] + j], b = centres[base[r] + (j + 1) % count[r]];
      for (int q : {r - 1, r + 1}) {
        if (q < 0 || q >= L) continue;
        const uint32_t k0 = c.encodeNearestReference(latLng(lat[q], std::atan2(a.z, a.x)));
        for (uint32_t k : {k0, k0 + 1, k0 - 1}) {
          if (k >= c.codeCount() || c.rowOf(k) != q) continue;
          Vec3 v = normalized(cross(b - a, centres[k] - a));
          if (dot(v, a) < 0) v = -1.0 * v;
          add(v);
        }
      }
    }
  }
  // The exact poles, and one ulp (or a denormal, or a tiny step) off them at many longitudes.
  const double denorm = std::numeric_limits<double>::denorm_min();
  const double below1 = std::nextafter(1.0, 0.0);
  for (double sy : {1.0, -1.0}) {
    for (Vec3 v :
         {Vec3{0, sy, 0}, Vec3{denorm, sy, 0}, Vec3{0, sy, -denorm}, Vec3{-denorm, sy, denorm},
          Vec3{0, sy * below1, 0}, Vec3{1e-300, sy, 0}, Vec3{-0.0, sy, -0.0}, Vec3{0, 7 * sy, 0}})
      add(v);
    for (int k = 0; k < 64; ++k) {
      const double lng = (k + 0.5) / 64 * 2 * kPi - kPi;
      for (double step : {1e-300, 1e-16, 1e-8, 1e-4})
        add({step * std::cos(lng), sy, step * std::sin(lng)});
    }
  }
  checkPolarPoints(c, centres, points);
  if (testing::Test::HasFatalFailure()) return;
  // 10^6 random directions with |y| > 0.98 (uniform on the two caps; every fourth one scaled),
  // fast against reference; every 50th also against the pruned all-codes search.
  Rng rng(1234);
  std::vector<Vec3> chunk;
  for (int i = 0; i < 1000000; ++i) {
    const double y = (i % 2 ? 1 : -1) * (0.98 + 0.02 * rng.unit());
    const double phi = 2 * kPi * rng.unit(), h = std::sqrt((1 - y) * (1 + y));
    Vec3 d{h * std::cos(phi), y, h * std::sin(phi)};
    if (i % 4 == 1) d = (1e-3 + 1e3 * rng.unit()) * d;
    if (i % 50 == 0) {
      ASSERT_EQ(c.encodeNearestReference(d), prunedAllCodes(c, centres, d)) << i;
    }
    chunk.push_back(d);
    if (chunk.size() == 4096) {
      checkFastEqualsReference(c, chunk);
      if (i < 100000) checkKernelLanes(c, chunk);
      if (testing::Test::HasFatalFailure()) return;
      chunk.clear();
    }
  }
  checkFastEqualsReference(c, chunk);
  // The kernel decides nearly all of them (only half-way longitudes and near-ties are left).
  Rng again(99);
  int decided = 0;
  uint32_t code = 0;
  for (int i = 0; i < 100000; ++i) {
    const double y = (i % 2 ? 1 : -1) * (0.98 + 0.02 * again.unit());
    const double phi = 2 * kPi * again.unit(), h = std::sqrt((1 - y) * (1 + y));
    decided += c.kernelDecides({h * std::cos(phi), y, h * std::sin(phi)}, &code);
  }
  EXPECT_GT(decided, 99000);
}

TEST(RingCode, PolarCapsFamilyAndSmith) {
  // The other tables' caps: random directions with |y| > 0.98 and the exact poles.
  std::vector<std::unique_ptr<RingCode>> own;
  std::vector<const RingCode*> codes = {&smith16RingCode()};
  for (int bits : {12, 14, 18}) {
    own.push_back(std::make_unique<RingCode>(fsRingTable(fsLatCount(bits), uint64_t{1} << bits)));
    codes.push_back(own.back().get());
  }
  for (const RingCode* c : codes) {
    const std::vector<Vec3> centres = allCentres(*c);
    Rng rng(c->codeCount());
    std::vector<Vec3> points = {{0, 1, 0}, {0, -1, 0}, {1e-300, 1, 0}, {0, -1, 1e-300}};
    for (int i = 0; i < 30000; ++i) {
      const double y = (i % 2 ? 1 : -1) * (0.98 + 0.02 * rng.unit());
      const double phi = 2 * kPi * rng.unit(), h = std::sqrt((1 - y) * (1 + y));
      points.push_back({h * std::cos(phi), y, h * std::sin(phi)});
    }
    checkPolarPoints(*c, centres, points);
    if (testing::Test::HasFatalFailure()) return;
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

TEST(RingCode, DISABLED_ManyRandomPolar) {
  // 10^8 random directions with |y| > 0.98 (the kernel's polar caps), fast (one by one and in
  // batches) against reference (about a minute).
  const RingCode& c = fs264RingCode();
  Rng rng(98);
  std::vector<Vec3> chunk;
  for (int i = 0; i < 100000000; ++i) {
    const double y = (i % 2 ? 1 : -1) * (0.98 + 0.02 * rng.unit());
    const double phi = 2 * kPi * rng.unit(), h = std::sqrt((1 - y) * (1 + y));
    chunk.push_back({h * std::cos(phi), y, h * std::sin(phi)});
    if (chunk.size() == 4096) {
      checkFastEqualsReference(c, chunk);
      if (testing::Test::HasFatalFailure()) return;
      chunk.clear();
    }
  }
  checkFastEqualsReference(c, chunk);
}

constexpr RingDecoder kDecoders[] = {RingDecoder::trig,     RingDecoder::tableF64,
                                     RingDecoder::tableF32, RingDecoder::tableI16,
                                     RingDecoder::tableI8,  RingDecoder::tableI8Renormalised};

TEST(RingCode, DecodersNeverReadOutOfBounds) {
  // Any 32-bit value: codes past the end decode like code 0 (the south pole).
  const RingCode& c = fs264RingCode();
  const Vec3 south = c.decodeTrig(0);
  EXPECT_EQ(south.y, -1.0);
  Rng rng(5);
  std::vector<uint32_t> codes;
  for (int i = 0; i < 20000; ++i) {
    const uint32_t code = i < 8 ? (0xFFFFFFFFu - i) : static_cast<uint32_t>(rng.next());
    codes.push_back(code);
    for (RingDecoder d : kDecoders) {
      const Vec3 v = c.decode(d, code);
      if (code >= c.codeCount()) {
        EXPECT_EQ(v.y, -1.0);
      }
      ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    }
  }
  for (RingDecoder d : kDecoders) {
    std::vector<Vec3> out(codes.size());
    c.decodeMany(d, codes, out);
    for (size_t i = 0; i < codes.size(); ++i) ASSERT_EQ(out[i].y, c.decode(d, codes[i]).y);
  }
}

TEST(RingCode, DecodeManyEqualsDecode) {
  // Every code of FS264, Smith 2012 and a table without mirror symmetry, every decoder: the
  // batch form gives the very doubles of the single one.
  RingTable t = fsRingTable(fsLatCount(14), 1 << 14);
  t.lngOffset.assign(t.latitude.size(), 0.0);
  for (size_t r = t.latitude.size() / 2; r + 1 < t.latitude.size(); ++r) t.lngOffset[r] = 0.25;
  const RingCode lopsided(t);
  for (const RingCode* c : {&fs264RingCode(), &smith16RingCode(), &lopsided}) {
    std::vector<uint32_t> codes(c->codeCount() + 3);
    for (uint32_t k = 0; k < codes.size(); ++k) codes[k] = k;
    codes.back() = 0xFFFFFFFFu;
    std::vector<Vec3> out(codes.size());
    for (RingDecoder d : kDecoders) {
      c->decodeMany(d, codes, out);
      for (size_t i = 0; i < codes.size(); ++i) {
        const Vec3 v = c->decode(d, codes[i]);
        ASSERT_TRUE(out[i].x == v.x && out[i].y == v.y && out[i].z == v.z)
            << ringDecoderName(d) << " " << codes[i];
      }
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
