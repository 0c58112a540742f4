// Code-space utilisation and intrinsic error (utilisation.h): the exact figures against the
// codecs' own exact bounds, against sampling, and against the figures FORMAT.md and the issue
// quote for uniform directions.
#include "povcodec/utilisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/latitude_bands.h"

namespace povcodec {
namespace {

// Uniform directions: normalised Gaussian triples, seeded.
class UniformDirections {
 public:
  explicit UniformDirections(uint64_t seed) : rng_(seed) {}
  Vec3 next() { return normalized({n_(rng_), n_(rng_), n_(rng_)}); }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_;
};

TEST(Utilisation, CodesDefined) {
  EXPECT_EQ(codesDefined(DirectionScheme::legacy), 32131u);  // 127 x 253
  EXPECT_EQ(codesDefined(DirectionScheme::fs264), 65536u);
  uint64_t legacy = 0;
  for (uint32_t c = 0; c < 65536; ++c) legacy += isDefinedCode(DirectionScheme::legacy, c);
  EXPECT_EQ(legacy, 32131u);
  const CoderGeometry* g = coderGeometry("legacy-edge");
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->utilisation(), 0.490, 0.0005);
  EXPECT_EQ(g->rows.size(), 127u);
  EXPECT_EQ(coderGeometry("fs264-nearest")->rows.size(), 226u);
  EXPECT_EQ(coderGeometry("fs264-nearest")->utilisation(), 1.0);
  EXPECT_EQ(coderGeometry("octahedral-made-up"), nullptr);
}

TEST(Utilisation, RowsTileTheSphereAndCountTheCodes) {
  for (const char* name : {"legacy-edge", "legacy-centre", "fs264-seed", "fs264-nearest"}) {
    SCOPED_TRACE(name);
    const CoderGeometry& g = *coderGeometry(name);
    EXPECT_EQ(g.rows.front().latLoDeg, -90.0);
    EXPECT_EQ(g.rows.back().latHiDeg, 90.0);
    uint64_t codes = 0;
    double area = 0;
    for (size_t r = 0; r < g.rows.size(); ++r) {
      if (r) {
        EXPECT_DOUBLE_EQ(g.rows[r].latLoDeg, g.rows[r - 1].latHiDeg);
      }
      EXPECT_EQ(g.rows[r].latBase, codes);
      codes += g.rows[r].lngCount;
      area += g.rows[r].cellAreaSr * g.rows[r].lngCount;
    }
    EXPECT_EQ(codes, g.codesDefined);
    // For fs264-nearest these are the Voronoi cells' exact areas: they must fill the sphere.
    EXPECT_NEAR(area, 4 * kPi, 1e-9);
  }
}

// The exact worst cases agree with the codecs' own: legacy.h's closed form, and RingCode's
// exactMaxError, computed independently over the whole sphere (the registry's bound for FS264
// is tabulated from it, to 1e-8 degrees).
TEST(Utilisation, MaxErrorsMatchTheCodecsExactBounds) {
  for (const char* name : {"legacy-edge", "legacy-centre", "fs264-seed", "fs264-nearest"}) {
    SCOPED_TRACE(name);
    const ErrorBound b = findCodec(name)->maxError();
    ASSERT_TRUE(b.exact);
    EXPECT_NEAR(coderGeometry(name)->maxErrorDeg, b.maxDeg, 1e-7);
  }
  const RingCode& ring = fs264RingCode();
  EXPECT_NEAR(coderGeometry("fs264-seed")->maxErrorDeg,
              ring.exactMaxError(RingEncoder::rounding, RingDecoder::tableF32).maxDeg, 1e-12);
  EXPECT_NEAR(coderGeometry("fs264-nearest")->maxErrorDeg,
              ring.exactMaxError(RingEncoder::nearest, RingDecoder::tableF32).maxDeg, 1e-11);
  EXPECT_NEAR(coderGeometry("legacy-edge")->maxErrorDeg, 2.0043, 1e-4);
}

// The figures the issue quotes for uniform directions. Legacy as stored (POV-Ray's edge decode):
// mean about 0.98, max about 2.0 (FORMAT.md's measurement). FS264 nearest: mean about 0.302; the
// issue's "max about 0.563" is not the exact supremum, which is 0.5689 at the Voronoi vertices
// of rows 1 and 2 beside each pole; at the equator the rows' worst case is 0.5608, and 4 million
// uniform samples stay near 0.560.
TEST(Utilisation, IssueFigures) {
  EXPECT_NEAR(coderGeometry("legacy-edge")->meanErrorDeg, 0.98, 0.005);
  EXPECT_NEAR(coderGeometry("legacy-edge")->maxErrorDeg, 2.0, 0.005);
  EXPECT_NEAR(coderGeometry("fs264-nearest")->meanErrorDeg, 0.302, 0.0005);
  EXPECT_NEAR(coderGeometry("fs264-nearest")->maxErrorDeg, 0.5689, 0.0001);
  const CoderGeometry& g = *coderGeometry("fs264-nearest");
  EXPECT_NEAR(g.rows[113].maxErrorDeg, 0.5608, 0.0001);
  EXPECT_NEAR(g.rows[1].maxErrorDeg, 0.5689, 0.0001);
}

// Sampling: the mean error of 1,000,000 uniform directions is within 4 standard errors of the
// geometry's mean, over the sphere and within a latitude band; no sample beats the exact max.
TEST(Utilisation, MeansAgreeWithSampling) {
  for (const char* name : {"legacy-edge", "legacy-centre", "fs264-seed", "fs264-nearest"}) {
    SCOPED_TRACE(name);
    const DirectionCodec& c = *findCodec(name);
    const CoderGeometry& g = *coderGeometry(name);
    UniformDirections u(42);
    const int n = 1'000'000;
    double sum = 0, sumSq = 0, max = 0, bandSum = 0, bandSumSq = 0;
    int bandN = 0;
    for (int i = 0; i < n; ++i) {
      const Vec3 d = u.next();
      const double e = angleDeg(d, c.decode(c.encode(d)));
      sum += e;
      sumSq += e * e;
      max = std::max(max, e);
      const double lat = latitudeDeg(d);
      if (lat >= 30 && lat < 40) {
        bandSum += e;
        bandSumSq += e * e;
        ++bandN;
      }
    }
    const double mean = sum / n, se = std::sqrt((sumSq / n - mean * mean) / n);
    EXPECT_NEAR(mean, g.meanErrorDeg, 4 * se);
    EXPECT_LE(max, g.maxErrorDeg + 1e-9);
    const double bandMean = bandSum / bandN;
    const double bandSe = std::sqrt((bandSumSq / bandN - bandMean * bandMean) / bandN);
    EXPECT_NEAR(bandMean, g.inRange(30, 40).meanDeg, 4 * bandSe);
  }
}

// One row by sampling: directions uniform over the row's cells (drawn in a strip around the
// row, kept when they encode into it): legacy-edge's equator row, fs264-nearest's row 1 (six
// Voronoi cells beside the pole, reaching beyond the row's strip), fs264-seed's row 1, and
// legacy-centre's polar row.
TEST(Utilisation, RowMeansAgreeWithSampling) {
  for (auto [name, row] : {std::pair{"legacy-edge", 63}, std::pair{"fs264-nearest", 1},
                           std::pair{"fs264-nearest", 100}, std::pair{"fs264-seed", 1},
                           std::pair{"legacy-centre", 126}}) {
    SCOPED_TRACE(std::string(name) + " row " + std::to_string(row));
    const DirectionCodec& c = *findCodec(name);
    const CoderGeometry& g = *coderGeometry(name);
    const RowGeometry& r = g.rows[row];
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0, 1);
    const double margin = 1.0;  // degrees: beyond any cell's reach out of its strip
    const double zLo = std::sin(std::max(-90.0, r.latLoDeg - margin) / kDegPerRad);
    const double zHi = std::sin(std::min(90.0, r.latHiDeg + margin) / kDegPerRad);
    int n = 0;
    double sum = 0, sumSq = 0, max = 0;
    while (n < 300'000) {
      // Uniform on the strip: z uniform (Archimedes), longitude uniform.
      const double z = zLo + (zHi - zLo) * unit(rng), lng = 2 * kPi * unit(rng);
      const double s = std::sqrt(1 - z * z);
      const Vec3 d{s * std::cos(lng), z, s * std::sin(lng)};
      const uint32_t code = c.encode(d);
      // Legacy codes are (theta << 8 | phi), FS264's are numbered row by row.
      const bool inRow = g.scheme == DirectionScheme::legacy
                             ? legacyAngles(code).theta == r.rowCode
                             : code >= r.latBase && code < r.latBase + r.lngCount;
      if (!inRow) continue;
      const double e = angleDeg(d, c.decode(code));
      sum += e;
      sumSq += e * e;
      max = std::max(max, e);
      ++n;
    }
    const double mean = sum / n, se = std::sqrt((sumSq / n - mean * mean) / n);
    EXPECT_NEAR(mean, r.meanErrorDeg, 4 * se);
    EXPECT_LE(max, r.maxErrorDeg + 1e-9);
  }
}

// The rectangle quadrature against a fine midpoint rule on one legacy cell decoded at its corner.
TEST(Utilisation, CellIntegralAgreesWithAFineGrid) {
  const double step = kPi / 127;
  const LatLngCell cell{10 * step, 11 * step, 5 * step, 6 * step,
                        legacyDecodeAngles({10, 5}, LegacyDecode::edge)};
  const int n = 1000;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double lat = cell.latLo + (i + 0.5) * step / n, lng = cell.lngLo + (j + 0.5) * step / n;
      sum += angleDeg(directionAt(lat, lng), cell.decoded) * std::cos(lat);
    }
  sum *= (step / n) * (step / n);
  EXPECT_NEAR(cellErrorIntegral(cell), sum, 1e-7 * sum);
  EXPECT_NEAR(cellAreaSr(cell), (std::sin(11 * step) - std::sin(10 * step)) * step, 1e-15);
  EXPECT_NEAR(cellMaxErrorDeg(cell), angleDeg(directionAt(11 * step, 6 * step), cell.decoded),
              1e-12);
}

// fs264-nearest's rows are tabulated (utilisation.cpp) from the exact computation: recompute
// them. On a mismatch the fresh table is printed, ready to paste.
TEST(Utilisation, TabulatedFs264NearestRowsAreTheExactOnes) {
  const auto fresh = computeCoderGeometry("fs264-nearest");
  ASSERT_TRUE(fresh);
  const CoderGeometry& used = *coderGeometry("fs264-nearest");
  ASSERT_EQ(fresh->rows.size(), used.rows.size());
  bool same = true;
  for (size_t r = 0; r < used.rows.size(); ++r) {
    const RowGeometry &a = fresh->rows[r], &b = used.rows[r];
    same = same && a.lngCount == b.lngCount && std::fabs(a.maxErrorDeg - b.maxErrorDeg) < 1e-9 &&
           std::fabs(a.meanErrorDeg - b.meanErrorDeg) < 1e-9 &&
           std::fabs(a.cellAreaSr - b.cellAreaSr) < 1e-12;
  }
  EXPECT_NEAR(fresh->meanErrorDeg, used.meanErrorDeg, 1e-9);
  if (!same) {
    std::string table;
    char line[160];
    for (size_t r = 0; r < fresh->rows.size() / 2; ++r) {
      const RowGeometry& a = fresh->rows[r];
      std::snprintf(line, sizeof line, "    {%u, %.12g, %.12g, %.12g},\n", a.lngCount,
                    a.maxErrorDeg, a.meanErrorDeg, a.cellAreaSr);
      table += line;
    }
    ADD_FAILURE() << "kFs264NearestSouth is stale; the exact rows are:\n" << table;
  }
  // The north half mirrors the south.
  for (size_t r = 0; r < fresh->rows.size(); ++r)
    EXPECT_NEAR(fresh->rows[r].meanErrorDeg, fresh->rows[fresh->rows.size() - 1 - r].meanErrorDeg,
                1e-12);
}

TEST(Utilisation, InRange) {
  const CoderGeometry& g = *coderGeometry("legacy-centre");
  // A range that is exactly one row gives that row.
  const RowGeometry& r = g.rows[70];
  const IntrinsicError e = g.inRange(r.latLoDeg, r.latHiDeg);
  EXPECT_NEAR(e.meanDeg, r.meanErrorDeg, 1e-12);
  EXPECT_EQ(e.maxDeg, r.maxErrorDeg);
  // The whole sphere gives the sphere's figures.
  EXPECT_NEAR(g.inRange(-90, 90).meanDeg, g.meanErrorDeg, 1e-12);
  EXPECT_EQ(g.inRange(-90, 90).maxDeg, g.maxErrorDeg);
}

TEST(LatitudeBands, EdgesAndLookup) {
  const LatitudeBands b = LatitudeBands::uniform(10);
  ASSERT_EQ(b.size(), 18u);
  EXPECT_EQ(b[0].loDeg, -90);
  EXPECT_EQ(b[17].hiDeg, 90);
  EXPECT_EQ(b.bandOf(-90), 0u);
  EXPECT_EQ(b.bandOf(-80.0001), 0u);
  EXPECT_EQ(b.bandOf(-80 - 1e-6), 1u);  // rounding just below an edge counts as on it
  EXPECT_EQ(b.bandOf(-80), 1u);         // [lo, hi)
  EXPECT_EQ(b.bandOf(0), 9u);
  EXPECT_EQ(b.bandOf(89.999), 17u);
  EXPECT_EQ(b.bandOf(90), 17u);  // the last band is closed at the pole
  EXPECT_EQ(b.bandOf(123), 17u);
  EXPECT_EQ(b.bandOf(-123), 0u);
  EXPECT_EQ(LatitudeBands::uniform(5).size(), 36u);
  EXPECT_THROW(LatitudeBands::uniform(7), std::invalid_argument);
  const LatitudeBands rows = LatitudeBands::fs264Rows();
  ASSERT_EQ(rows.size(), 226u);
  EXPECT_NEAR(rows[0].hiDeg, -89.6, 1e-12);
  EXPECT_NEAR(rows[113].loDeg, 0, 1e-12);
  // Row k holds exactly the latitudes the seed's latCode formula puts in row k.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> lat(-90, 90);
  for (int i = 0; i < 10000; ++i) {
    const double l = lat(rng);
    const double x = (kFs264LatCount - 1) * (l / 180 + 0.5) + 0.5;
    if (x - std::floor(x) > 1 - 1e-6) continue;  // within the edge tolerance below a row edge
    EXPECT_EQ(rows.bandOf(l), static_cast<size_t>(x)) << l;
  }
  EXPECT_NEAR(latitudeDeg({0, 1, 0}), 90, 0);
  EXPECT_NEAR(bandArea(-90, 90), 4 * kPi, 1e-15);
}

}  // namespace
}  // namespace povcodec
