// Code-space utilisation and intrinsic error (scheme_geometry.h): the exact figures against the
// codecs' own exact bounds, against sampling, and against the figures docs/format.md and the issue
// quote for uniform directions.
#include "povcodec/analysis/scheme_geometry.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string_view>

#include "codecs/ring_code_private.h"
#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/smith.h"
#include "povcodec/codecs/tuned16.h"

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
  ASSERT_NE(coderGeometry("tuned16"), nullptr);
  EXPECT_EQ(coderGeometry("tuned16")->rows.size(), 244u);
  EXPECT_EQ(coderGeometry("tuned16")->codesDefined, 65536u);
  EXPECT_EQ(coderGeometry("tuned16")->utilisation(), 1.0);
  EXPECT_EQ(coderGeometry("tuned16")->scheme, DirectionScheme::tuned16);
  EXPECT_EQ(coderGeometry("octahedral-made-up"), nullptr);
  // oct24: 1-degree latitude strips for rows, 4095^2 of the 2^24 codes.
  EXPECT_EQ(codesDefined(DirectionScheme::oct24), 16769025u);
  EXPECT_TRUE(isDefinedCode(DirectionScheme::oct24, 16769024));
  EXPECT_FALSE(isDefinedCode(DirectionScheme::oct24, 16769025));
  const CoderGeometry* oct = coderGeometry("oct12-rtn");
  ASSERT_NE(oct, nullptr);
  EXPECT_EQ(oct->scheme, DirectionScheme::oct24);
  EXPECT_TRUE(oct->rowsAreLatitudeStrips);
  EXPECT_FALSE(oct->meanHow.empty());
  EXPECT_EQ(oct->rows.size(), 180u);
  EXPECT_NEAR(oct->utilisation(), 16769025.0 / 16777216, 1e-15);
  EXPECT_EQ(defaultCoder(DirectionScheme::oct24), "oct12-rtn");
}

TEST(Utilisation, RowsTileTheSphereAndCountTheCodes) {
  for (const char* name :
       {"legacy-edge", "legacy-centre", "fs264-seed", "fs264-nearest", "tuned16", "oct12-rtn"}) {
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
    // For fs264-nearest and tuned16 these are the Voronoi cells' exact areas: they must fill
    // the sphere.
    EXPECT_NEAR(area, 4 * kPi, 1e-9);
  }
}

// The exact worst cases agree with the codecs' own: legacy.h's closed form, and RingCode's
// exactMaxError, computed independently over the whole sphere (the registry's bound for FS264
// is tabulated from it, to 1e-8 degrees).
TEST(Utilisation, MaxErrorsMatchTheCodecsExactBounds) {
  for (const char* name :
       {"legacy-edge", "legacy-centre", "fs264-seed", "fs264-nearest", "tuned16", "oct12-rtn"}) {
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
// mean about 0.98, max about 2.0 (docs/format.md's measurement). FS264 nearest: mean about 0.302;
// the issue's "max about 0.563" is not the exact supremum, which is 0.5689 at the Voronoi vertices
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
  for (const char* name :
       {"legacy-edge", "legacy-centre", "fs264-seed", "fs264-nearest", "tuned16", "oct12-rtn"}) {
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

// The rows of legacy-edge, legacy-centre, fs264-nearest and tuned16 are tabulated
// (scheme_geometry_tables.h) from the exact computation: recompute them. On a mismatch the fresh
// table is printed, ready to paste.
TEST(Utilisation, TabulatedRowsAreTheExactOnes) {
  for (const char* name :
       {"legacy-edge", "legacy-centre", "fs264-nearest", "tuned16", "tuned16-v1"}) {
    SCOPED_TRACE(name);
    const auto fresh = computeCoderGeometry(name);
    ASSERT_TRUE(fresh);
    const CoderGeometry& used = *coderGeometry(name);
    ASSERT_EQ(fresh->rows.size(), used.rows.size());
    bool same = true;
    for (size_t r = 0; r < used.rows.size(); ++r) {
      const RowGeometry &a = fresh->rows[r], &b = used.rows[r];
      same = same && a.lngCount == b.lngCount && std::fabs(a.maxErrorDeg - b.maxErrorDeg) < 1e-9 &&
             std::fabs(a.meanErrorDeg - b.meanErrorDeg) < 1e-9 &&
             std::fabs(a.cellAreaSr - b.cellAreaSr) < 1e-12 && a.latDeg == b.latDeg &&
             a.latBase == b.latBase;
    }
    EXPECT_NEAR(fresh->meanErrorDeg, used.meanErrorDeg, 1e-9);
    EXPECT_NEAR(fresh->maxErrorDeg, used.maxErrorDeg, 1e-9);
    if (!same) {
      // fs264-nearest's table holds the south half (the north mirrors it, checked below).
      const bool legacy = fresh->scheme == DirectionScheme::legacy;
      const size_t n =
          std::string(name) == "fs264-nearest" ? fresh->rows.size() / 2 : fresh->rows.size();
      std::string table;
      char line[160];
      for (size_t r = 0; r < n; ++r) {
        const RowGeometry& a = fresh->rows[r];
        if (legacy)
          std::snprintf(line, sizeof line, "    {%.17g, %.17g},\n", a.maxErrorDeg, a.meanErrorDeg);
        else
          std::snprintf(line, sizeof line, "    {%u, %.17g, %.17g, %.17g},\n", a.lngCount,
                        a.maxErrorDeg, a.meanErrorDeg, a.cellAreaSr);
        table += line;
      }
      ADD_FAILURE() << "the table of " << name << " is stale; the exact rows are:\n" << table;
    }
  }
  // The north half of fs264-nearest mirrors the south.
  const auto fresh = computeCoderGeometry("fs264-nearest");
  for (size_t r = 0; r < fresh->rows.size(); ++r)
    EXPECT_NEAR(fresh->rows[r].meanErrorDeg, fresh->rows[fresh->rows.size() - 1 - r].meanErrorDeg,
                1e-12);
}

// An independent construction of a ring code's nearest-encoder Voronoi cells, to check
// RingCode::forEachVoronoiVertex and the figures built on it: no circumcentres and no argument
// about which triples can meet. Each code's cell is clipped, Sutherland-Hodgman, from a square on
// the plane tangent at its site, in the central (gnomonic) projection p = site + x e1 + y e2, where
// great circles are straight lines: the directions closer to the site than to code t are the
// half-plane p . (t - site) <= 0. Every code within 2 Eseed of the site clips (a cell lies
// within Eseed of its site, ring_code.h, so no farther code can share an edge with it). The
// integrals are in polar coordinates on that plane (plane radius r, arc rho = atan r, area
// element r dr dtheta / (1 + r^2)^(3/2)), whose radial integrals have closed forms: of rho,
// (R - atan R) / sqrt(1 + R^2); of 1, 1 - 1 / sqrt(1 + R^2); the fan angle by composite Simpson
// in the tangent of the angle (scheme_geometry.cpp instead walks each edge in 3D with
// Gauss-Legendre).
struct ClippedCells {
  std::vector<double> rowMaxDeg;                  // to the codec's decoded direction
  std::vector<double> rowMaxTrigDeg;              // to the site (the trig decoder)
  std::vector<Vec3> rowWorstAt;                   // where rowMaxDeg is reached
  std::vector<double> rowErrorIntegral, rowArea;  // degrees x steradians, steradians
  double maxDeg = 0, maxTrigDeg = 0, meanDeg = 0, area = 0;
};

ClippedCells clipCells(const RingCode& ring, const DirectionCodec& codec) {
  const int L = ring.rowCount();
  ClippedCells out;
  out.rowMaxDeg.assign(L, 0);
  out.rowMaxTrigDeg.assign(L, 0);
  out.rowWorstAt.assign(L, {});
  out.rowErrorIntegral.assign(L, 0);
  out.rowArea.assign(L, 0);
  const double reach = 2 * ring.roundingMaxErrorRad() + 1e-9;
  const double w = std::tan(reach);  // the starting square's half-width
  struct P {
    double x, y;
  };
  std::vector<P> poly, next;
  std::vector<Vec3> sites(ring.codeCount());
  for (uint32_t k = 0; k < ring.codeCount(); ++k) sites[k] = ring.decodeTrig(k);
  const double reachCos = std::cos(reach);
  double errorSum = 0;
  for (int r = 0; r < L; ++r) {
    for (uint32_t j = 0; j < ring.lngCount()[r]; ++j) {
      const uint32_t k = ring.latBase()[r] + j;
      const Vec3 s = sites[k];
      const Vec3 helper = std::fabs(s.y) < 0.5 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
      const Vec3 e1 = normalized(cross(helper, s)), e2 = cross(s, e1);
      poly = {{-w, -w}, {w, -w}, {w, w}, {-w, w}};
      for (int q = 0; q < L; ++q) {
        if (std::fabs(ring.latitude()[q] - ring.latitude()[r]) > reach) continue;
        for (uint32_t i = 0; i < ring.lngCount()[q]; ++i) {
          const uint32_t t = ring.latBase()[q] + i;
          const Vec3 c = sites[t];
          if (t == k || dot(s, c) < reachCos) continue;
          const Vec3 d = c - s;
          const double a = dot(e1, d), b = dot(e2, d), c0 = dot(s, d);
          auto f = [&](P p) { return c0 + a * p.x + b * p.y; };  // <= 0: closer to s
          next.clear();
          for (size_t m = 0; m < poly.size(); ++m) {
            const P p = poly[m], p2 = poly[(m + 1) % poly.size()];
            const double fp = f(p), fq = f(p2);
            if (fp <= 0) next.push_back(p);
            if ((fp < 0) != (fq < 0) && fp != fq) {
              const double u = fp / (fp - fq);
              next.push_back({p.x + u * (p2.x - p.x), p.y + u * (p2.y - p.y)});
            }
          }
          poly.swap(next);
        }
      }
      const Vec3 decoded = codec.decode(k);
      double error = 0, area = 0;
      for (size_t m = 0; m < poly.size(); ++m) {
        const P p = poly[m], p2 = poly[(m + 1) % poly.size()];
        const Vec3 v = normalized(s + p.x * e1 + p.y * e2);
        const double e = angleDeg(v, decoded);
        if (e > out.rowMaxDeg[r]) {
          out.rowMaxDeg[r] = e;
          out.rowWorstAt[r] = v;
        }
        out.rowMaxTrigDeg[r] = std::max(out.rowMaxTrigDeg[r], angleDeg(v, s));
        // The fan triangle (0, p, p2): the edge's line has its foot at distance h from 0 in
        // direction t0, and R = h / cos(theta - t0).
        const double ex = p2.x - p.x, ey = p2.y - p.y, ee = ex * ex + ey * ey;
        if (ee < 1e-30) continue;
        const double along = (p.x * ex + p.y * ey) / ee;
        const double fx = p.x - along * ex, fy = p.y - along * ey;
        const double h = std::hypot(fx, fy), t0 = std::atan2(fy, fx);
        // Simpson in u = tan(theta - t0), the position along the edge in units of h, where
        // R = h sqrt(1 + u^2) and dtheta = du / (1 + u^2) leave a smooth integrand.
        const double ta = std::atan2(p.y, p.x), tb = std::atan2(p2.y, p2.x);
        const double ua = std::tan(std::remainder(ta - t0, 2 * kPi));
        const double span = std::tan(std::remainder(tb - t0, 2 * kPi)) - ua;
        const int n = 128;  // Simpson intervals (even)
        double se = 0, sa = 0;
        for (int i = 0; i <= n; ++i) {
          const double u = ua + span * i / n;
          const double R = h * std::sqrt(1 + u * u);
          const double wgt = ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2)) / (1 + u * u);
          se += wgt * (R - std::atan(R)) / std::sqrt(1 + R * R);
          sa += wgt * (1 - 1 / std::sqrt(1 + R * R));
        }
        error += se * span / (3 * n);
        area += sa * span / (3 * n);
      }
      out.rowErrorIntegral[r] += error * kDegPerRad;
      out.rowArea[r] += area;
      errorSum += error * kDegPerRad;
      out.area += area;
    }
    out.maxDeg = std::max(out.maxDeg, out.rowMaxDeg[r]);
    out.maxTrigDeg = std::max(out.maxTrigDeg, out.rowMaxTrigDeg[r]);
  }
  out.meanDeg = errorSum / out.area;
  return out;
}

// Every row of the nearest coders' geometry against the clipped cells: worst case, mean, mean
// cell area; over the sphere, the max against the codec's own exact bound and the figures
// tuned16.h states (0.509850 with the trig centres, which its float table moves to 0.509852).
// With 1024 Simpson intervals the clipped row means agreed with scheme_geometry.cpp's to 2e-12
// (measured once); the 128 used here pass at 1e-9, a real check: it caught scheme_geometry.cpp's
// former one Gauss block per edge, 4.6e-7 deg off in tuned16's rows 1 and 241.
TEST(Utilisation, NearestRowsAgreeWithClippedCells) {
  for (const char* name : {"tuned16", "fs264-nearest"}) {
    SCOPED_TRACE(name);
    const DirectionCodec& codec = *findCodec(name);
    const RingCode& ring =
        std::string_view(name) == "tuned16" ? tuned16RingCode() : fs264RingCode();
    const CoderGeometry& g = *coderGeometry(name);
    const ClippedCells c = clipCells(ring, codec);
    ASSERT_EQ(g.rows.size(), c.rowMaxDeg.size());
    EXPECT_NEAR(c.area, 4 * kPi, 1e-10);
    uint64_t codes = 0;
    for (size_t r = 0; r < g.rows.size(); ++r) {
      SCOPED_TRACE(r);
      const RowGeometry& row = g.rows[r];
      codes += row.lngCount;
      EXPECT_NEAR(row.maxErrorDeg, c.rowMaxDeg[r], 1e-9);
      EXPECT_NEAR(row.meanErrorDeg, c.rowErrorIntegral[r] / c.rowArea[r], 1e-9);
      EXPECT_NEAR(row.cellAreaSr, c.rowArea[r] / row.lngCount, 1e-14);
    }
    EXPECT_EQ(codes, 65536u);
    const ErrorBound bound = codec.maxError();
    ASSERT_TRUE(bound.exact);
    EXPECT_NEAR(g.maxErrorDeg, bound.maxDeg, 1e-9);
    EXPECT_NEAR(c.maxDeg, bound.maxDeg, 1e-9);
    EXPECT_NEAR(g.meanErrorDeg, c.meanDeg, 1e-10);
    EXPECT_NEAR(c.maxTrigDeg, ring.exactMaxError(RingEncoder::nearest, RingDecoder::trig).maxDeg,
                1e-9);
    if (std::string_view(name) == "tuned16") {
      // tuned16.h's figures, to the 6 decimals it states them in.
      EXPECT_NEAR(c.maxTrigDeg, kTuned16MaxDeg, 5e-7);
      EXPECT_NEAR(g.meanErrorDeg, kTuned16MeanDeg, 5e-7);
      EXPECT_NEAR(c.meanDeg, kTuned16MeanDeg, 5e-7);
      EXPECT_NEAR(g.maxErrorDeg, 0.509852, 5e-7);  // the float table's, tuned16.h
    }
  }
}

// RingCode::exactMaxError(nearest, decoder) is the largest angle over forEachVoronoiVertex's
// vertices to each decoder's direction, for three ring codes and every decoder: exactMaxError
// runs that search once for all six decoders and caches each, so this checks its bookkeeping
// (the search itself is checked against the clipped cells above and by sampling below).
TEST(Utilisation, VoronoiVerticesGiveExactMaxError) {
  constexpr std::array decoders = {RingDecoder::trig,     RingDecoder::tableF64,
                                   RingDecoder::tableF32, RingDecoder::tableI16,
                                   RingDecoder::tableI8,  RingDecoder::tableI8Renormalised};
  for (const RingCode* ring : {&fs264RingCode(), &tuned16RingCode(), &smith16RingCode()}) {
    std::array<double, decoders.size()> worst{};
    uint64_t visits = 0;
    ring->forEachVoronoiVertex([&](Vec3 v, uint32_t k) {
      ++visits;
      for (size_t i = 0; i < decoders.size(); ++i)
        worst[i] = std::max(worst[i], angleDeg(v, ring->decode(decoders[i], k)));
    });
    // Each cell of a 16-bit ring has about 6 vertices.
    EXPECT_GT(visits, 5 * uint64_t{ring->codeCount()});
    for (size_t i = 0; i < decoders.size(); ++i) {
      SCOPED_TRACE(ringDecoderName(decoders[i]));
      EXPECT_NEAR(worst[i], ring->exactMaxError(RingEncoder::nearest, decoders[i]).maxDeg, 1e-12);
    }
  }
}

// Each row's worst case confirmed from below: a grid of 201 x 201 directions 1e-5 degrees apart
// around the clipped cells' worst vertex of the row, encoded with the codec. The largest error
// of those encoding into the row is at most the row's max, and within 3 grid steps of it: the
// row's cell meets the vertex in a wedge (of about 120 degrees), which holds grid points within
// a step or two of the vertex, and the error moves by at most the distance moved.
TEST(Utilisation, RowMaxReachedByDenseSampling) {
  const DirectionCodec& codec = *findCodec("tuned16");
  const RingCode& ring = tuned16RingCode();
  const CoderGeometry& g = *coderGeometry("tuned16");
  const ClippedCells c = clipCells(ring, codec);
  // Rows 121 and 122 astride the equator (440 codes), 123 the first of the 385-code band, 173
  // its last, then 308 (tuned16.h).
  ASSERT_EQ(ring.lngCount()[122], 440u);
  ASSERT_EQ(ring.lngCount()[123], 385u);
  ASSERT_EQ(ring.lngCount()[173], 385u);
  ASSERT_EQ(ring.lngCount()[174], 308u);
  for (int r : {1, 2, 121, 122, 123, 173, 174, 242}) {
    SCOPED_TRACE(r);
    const RowGeometry& row = g.rows[r];
    const Vec3 at = c.rowWorstAt[r];
    const Vec3 helper = std::fabs(at.y) < 0.5 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    const Vec3 e1 = normalized(cross(helper, at)), e2 = cross(at, e1);
    const double step = 1e-5 / kDegPerRad;
    double max = 0;
    for (int i = -100; i <= 100; ++i)
      for (int j = -100; j <= 100; ++j) {
        const Vec3 d = normalized(at + (i * step) * e1 + (j * step) * e2);
        const uint32_t code = codec.encode(d);
        if (code < row.latBase || code >= row.latBase + row.lngCount) continue;
        max = std::max(max, angleDeg(d, codec.decode(code)));
      }
    EXPECT_LE(max, row.maxErrorDeg + 1e-9);
    EXPECT_GE(max, row.maxErrorDeg - 3e-5);
  }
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
