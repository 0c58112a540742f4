#include "povcodec/analysis/scheme_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>

#include "codecs/ring_code_private.h"
#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/codecs/tuned16.h"
#include "scheme_geometry_tables.h"

namespace povcodec {

namespace {

constexpr double kHalfPi = kPi / 2;

// 5-point Gauss-Legendre on [-1, 1]: exact for polynomials of degree 9.
constexpr std::array<double, 5> kNode = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                         0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kWeight = {0.2369268850561891, 0.4786286704993665,
                                           0.5688888888888889, 0.4786286704993665,
                                           0.2369268850561891};
// Levels of grading toward the decoded point. Each level leaves a corner a quarter the area;
// after 10 the rest (1e-6 of the area, where the error is smallest) is one more Gauss block.
constexpr int kGradingLevels = 10;

// Angle between unit vectors in degrees: 2 asin(|u - v| / 2), accurate for small angles
// (unlike acos of the dot product) and cheaper than atan2 of the cross product; for the
// quadratures. Worst cases use angleDeg, which does not need exactly unit input (a float
// table's decoded vectors are unit only to 1e-7).
double unitAngleDeg(Vec3 u, Vec3 v) {
  const Vec3 d = u - v;
  return 2 * std::asin(std::min(1.0, 0.5 * length(d))) * kDegPerRad;
}

// Integral over [a0, a1] x [b0, b1] (latitude, longitude; either order) of the angle to `to`,
// with the area element cos(lat).
double gaussBlock(double a0, double a1, double b0, double b1, Vec3 to) {
  const double ha = (a1 - a0) / 2, ma = (a1 + a0) / 2;
  const double hb = (b1 - b0) / 2, mb = (b1 + b0) / 2;
  std::array<double, 5> cl, sl, cg, sg;
  for (size_t i = 0; i < 5; ++i) {
    cl[i] = std::cos(ma + ha * kNode[i]);
    sl[i] = std::sin(ma + ha * kNode[i]);
    cg[i] = std::cos(mb + hb * kNode[i]);
    sg[i] = std::sin(mb + hb * kNode[i]);
  }
  double sum = 0;
  for (size_t i = 0; i < 5; ++i) {
    double row = 0;
    for (size_t j = 0; j < 5; ++j)
      row += kWeight[j] * unitAngleDeg({cl[i] * cg[j], sl[i], cl[i] * sg[j]}, to);
    sum += kWeight[i] * cl[i] * row;
  }
  return sum * std::fabs(ha * hb);
}

// The same integral when the angle has its cone (|x|-like, not smooth) at the corner (a0, b0):
// Gauss blocks on a mesh graded toward that corner, so each block is smooth on its own scale.
double gradedBlock(double a0, double a1, double b0, double b1, Vec3 to) {
  double sum = 0;
  for (int level = 0; level < kGradingLevels; ++level) {
    const double am = (a0 + a1) / 2, bm = (b0 + b1) / 2;
    sum += gaussBlock(am, a1, b0, bm, to) + gaussBlock(a0, am, bm, b1, to) +
           gaussBlock(am, a1, bm, b1, to);
    a1 = am;
    b1 = bm;
  }
  return sum + gaussBlock(a0, a1, b0, b1, to);
}

// Longitude of a direction; 0 on the poles.
double lngOf(Vec3 d) {
  return (d.x == 0 && d.z == 0) ? 0.0 : std::atan2(d.z, d.x);
}

// Splits [lo, hi] at v when v lies strictly inside.
std::vector<std::pair<double, double>> splitAt(double lo, double hi, double v) {
  if (v > lo && v < hi) return {{lo, v}, {v, hi}};
  return {{lo, hi}};
}

}  // namespace

Vec3 directionAt(double latRad, double lngRad) {
  const double c = std::cos(latRad);
  return {c * std::cos(lngRad), std::sin(latRad), c * std::sin(lngRad)};
}

double cellAreaSr(const LatLngCell& c) {
  return (std::sin(c.latHi) - std::sin(c.latLo)) * (c.lngHi - c.lngLo);
}

double cellMaxErrorDeg(const LatLngCell& c) {
  const Vec3 to = c.decoded;
  double m = 0;
  for (double lat : {c.latLo, c.latHi})
    for (double lng : {c.lngLo, c.lngHi}) m = std::max(m, angleDeg(directionAt(lat, lng), to));
  return m;
}

double cellErrorIntegral(const LatLngCell& c) {
  const Vec3 to = c.decoded;
  const double latDec = std::atan2(to.y, std::hypot(to.x, to.z));
  // The decoded longitude's copy nearest the cell, so the split below finds it.
  const double mid = (c.lngLo + c.lngHi) / 2;
  double lngDec = lngOf(to);
  lngDec += 2 * kPi * std::round((mid - lngDec) / (2 * kPi));
  double sum = 0;
  // After splitting at the decoded point each part has it at (or nearest to) one corner.
  for (auto [a0, a1] : splitAt(c.latLo, c.latHi, latDec))
    for (auto [b0, b1] : splitAt(c.lngLo, c.lngHi, lngDec)) {
      const bool nearA0 = std::fabs(latDec - a0) <= std::fabs(latDec - a1);
      const bool nearB0 = std::fabs(lngDec - b0) <= std::fabs(lngDec - b1);
      sum +=
          gradedBlock(nearA0 ? a0 : a1, nearA0 ? a1 : a0, nearB0 ? b0 : b1, nearB0 ? b1 : b0, to);
    }
  return sum;
}

std::string_view defaultCoder(DirectionScheme s) {
  return schemeCoder(s);
}

IntrinsicError CoderGeometry::inRange(double loDeg, double hiDeg) const {
  IntrinsicError e;
  double weight = 0, sum = 0;
  for (const RowGeometry& r : rows) {
    const double lo = std::max(loDeg, r.latLoDeg), hi = std::min(hiDeg, r.latHiDeg);
    if (!(hi > lo)) continue;
    const double w = bandArea(lo, hi);
    weight += w;
    sum += w * r.meanErrorDeg;
    e.maxDeg = std::max(e.maxDeg, r.maxErrorDeg);
  }
  e.meanDeg = weight > 0 ? sum / weight : 0;
  return e;
}

namespace {

void finishGeometry(CoderGeometry& g) {
  double integral = 0;
  uint32_t base = 0;
  for (RowGeometry& r : g.rows) {
    r.latBase = base;
    base += r.lngCount;
    r.cellAreaSr = bandArea(r.latLoDeg, r.latHiDeg) / r.lngCount;
    integral += r.meanErrorDeg * bandArea(r.latLoDeg, r.latHiDeg);
    g.maxErrorDeg = std::max(g.maxErrorDeg, r.maxErrorDeg);
  }
  g.meanErrorDeg = integral / (4 * kPi);
}

// Legacy (legacy.h): theta row t covers [t, t+1) steps of pi/127 above the equator, (t-1, t]
// below, (-1, 1) at t = 0, clipped to the poles (63.5 steps); phi cells alike up to +-127 steps.
// In a row the phi = 0 cell is double width; the 126 cells either side are mirror images of each
// other, so two cells give the whole row. With `tabulated` (127 rows, scheme_geometry_tables.h)
// each row's max and mean are taken from it instead of the quadrature.
CoderGeometry legacyGeometry(LegacyDecode how, std::span<const tables::LegacyRow> tabulated = {}) {
  static constexpr double step = kPi / 127;
  CoderGeometry g;
  g.codec = LegacyCodec(how).name();
  g.scheme = DirectionScheme::legacy;
  g.codesDefined = kLegacyCodesDefined;
  auto cellOf = [](int k, double limit) -> std::pair<double, double> {
    if (k == 0) return {-step, step};
    if (k > 0) return {k * step, std::min(k + 1.0, limit) * step};
    return {std::max(k - 1.0, -limit) * step, k * step};
  };
  for (int t = -63; t <= 63; ++t) {
    const auto [latLo, latHi] = cellOf(t, 63.5);
    const Vec3 zeroDecoded = legacyDecodeAngles({static_cast<int8_t>(t), 0}, how);
    const double latDec = std::atan2(zeroDecoded.y, std::hypot(zeroDecoded.x, zeroDecoded.z));
    const LatLngCell zero{latLo, latHi, -step, step, zeroDecoded};
    // Phi code 1: [1, 2) steps, decoded at 1 (edge) or 1.5 (centre) steps.
    const LatLngCell one{latLo, latHi, step, 2 * step,
                         legacyDecodeAngles({static_cast<int8_t>(t), 1}, how)};
    RowGeometry r;
    r.row = t + 63;
    r.rowCode = t;
    r.latDeg = latDec * kDegPerRad;
    r.latLoDeg = latLo * kDegPerRad;
    r.latHiDeg = latHi * kDegPerRad;
    r.lngCount = 253;
    if (!tabulated.empty()) {
      r.maxErrorDeg = tabulated[static_cast<size_t>(r.row)].maxErrorDeg;
      r.meanErrorDeg = tabulated[static_cast<size_t>(r.row)].meanErrorDeg;
    } else {
      r.maxErrorDeg = std::max(cellMaxErrorDeg(zero), cellMaxErrorDeg(one));
      const double integral = cellErrorIntegral(zero) + 252 * cellErrorIntegral(one);
      r.meanErrorDeg = integral / bandArea(r.latLoDeg, r.latHiDeg);
    }
    g.rows.push_back(r);
  }
  finishGeometry(g);
  return g;
}

// The strip of ring row r: halfway to the neighbouring rows (the rounding encoder's rows, which
// for FS264's uniform rows are the seed's latCode formula), the poles closing the end rows.
std::pair<double, double> ringStrip(const RingCode& ring, int r) {
  const auto lat = ring.latitude();
  const int L = ring.rowCount();
  return {r == 0 ? -kHalfPi : (lat[r - 1] + lat[r]) / 2,
          r == L - 1 ? kHalfPi : (lat[r] + lat[r + 1]) / 2};
}

// Rows of a ring code with everything but the errors.
CoderGeometry ringRows(const DirectionCodec& codec, const RingCode& ring, DirectionScheme scheme) {
  CoderGeometry g;
  g.codec = codec.name();
  g.scheme = scheme;
  g.codesDefined = ring.codeCount();
  for (int r = 0; r < ring.rowCount(); ++r) {
    const auto [lo, hi] = ringStrip(ring, r);
    RowGeometry row;
    row.row = row.rowCode = r;
    row.latDeg = ring.latitude()[r] * kDegPerRad;
    row.latLoDeg = lo * kDegPerRad;
    row.latHiDeg = hi * kDegPerRad;
    row.lngCount = ring.lngCount()[r];
    g.rows.push_back(row);
  }
  return g;
}

// The seed's rounding encoder: cell j of row r is the strip times the longitudes within half a
// cell of code j's (a whole cap on a pole row). The max is over every cell's corners with the
// codec's own decoder (which may differ from the cell's centre by table rounding); the mean is
// one cell's, the row's cells being rotations of one another.
CoderGeometry roundingGeometry(const DirectionCodec& codec, const RingCode& ring) {
  CoderGeometry g = ringRows(codec, ring, DirectionScheme::fs264);
  for (RowGeometry& row : g.rows) {
    const auto [lo, hi] = ringStrip(ring, row.row);
    const uint32_t n = row.lngCount;
    const double half = kPi / n;
    double integral = 0;
    for (uint32_t j = 0; j < n; ++j) {
      const double offset = ring.lngOffset().empty() ? 0.0 : ring.lngOffset()[row.row];
      const double centre = n == 1 ? 0.0 : ((j + offset) / n - 0.5) * 2 * kPi;
      const LatLngCell cell{lo, hi, centre - half, centre + half,
                            codec.decode(ring.latBase()[row.row] + j)};
      row.maxErrorDeg = std::max(row.maxErrorDeg, cellMaxErrorDeg(cell));
      if (j == 0) integral = n * cellErrorIntegral(cell);
    }
    row.meanErrorDeg = integral / bandArea(row.latLoDeg, row.latHiDeg);
  }
  finishGeometry(g);
  return g;
}

// The nearest encoder: Voronoi cells. As docs/ring-code.md proves, their vertices are the
// circumcentres of two codes adjacent in one row and a code of the next row within 2 Eseed,
// kept when no code is nearer than the three: RingCode::forEachVoronoiVertex, for any ring code
// (FS264, tuned16, smith16). nearestGeometry keeps each vertex with its cells, for each row's
// worst case and for the cells' exact integrals (the tests check that the rows' largest equals
// RingCode::exactMaxError, that the cells' areas add up to the sphere, and both against an
// independent construction of every cell by clipping).
constexpr std::array<double, 8> kNode8 = {
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kWeight8 = {
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// A vertex slot: trivially constructible (Vec3's zero initialisers would write all 65536 cells'
// slots before they are used).
struct VertexSlot {
  double x, y, z;
  Vec3 vec() const { return {x, y, z}; }
};
constexpr uint8_t kMaxVertices = 16;  // slots per Voronoi cell; FS264's have at most 8

// atan(t) for t >= 0: its series where t is small (every Voronoi edge of a 16-bit code is within
// 0.6 degrees of its site, t < 0.011, where 8 terms leave < 1e-19), std::atan beyond.
double smallAtan(double t) {
  if (t > 0.05) return std::atan(t);
  const double t2 = t * t;
  return t * (1 - t2 * (1.0 / 3 -
                        t2 * (1.0 / 5 -
                              t2 * (1.0 / 7 - t2 * (1.0 / 9 - t2 * (1.0 / 11 -
                                                                    t2 * (1.0 / 13 - t2 / 15)))))));
}

// Integrals over a Voronoi cell (its site and its vertices in any order) of the distance from
// the site (radians x steradians) and of 1 (steradians), in polar coordinates (rho, theta) about
// the site. Over the fan triangle (site, a, b) the integrals of rho sin(rho) and sin(rho) over
// rho are sin R - R cos R and 1 - cos R, R the distance to the edge ab at fan angle theta.
// Parametrised along the edge by q = (1 - s) a + s b (s in [0, 1]; p = q / |q| on the great
// circle), d theta / ds = det(site, a, b) / (|q|^2 - (site . q)^2), R = atan(|site x q| / site .
// q): no trigonometry but one arctangent per Gauss node.
std::pair<double, double> voronoiIntegrals(Vec3 site, std::span<const VertexSlot> slots) {
  const Vec3 helper = std::fabs(site.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  const Vec3 e1 = normalized(cross(site, helper));
  const Vec3 e2 = cross(site, e1);
  // The vertices in fan order (indices and angles only: this runs once per code).
  std::array<Vec3, kMaxVertices> vertices;
  for (size_t i = 0; i < slots.size(); ++i) vertices[i] = slots[i].vec();
  std::array<double, kMaxVertices> angle;
  std::array<uint8_t, kMaxVertices> order;
  size_t m = slots.size();
  for (size_t i = 0; i < m; ++i) {
    angle[i] = std::atan2(dot(vertices[i], e2), dot(vertices[i], e1));
    order[i] = static_cast<uint8_t>(i);
  }
  std::sort(order.begin(), order.begin() + m,
            [&](uint8_t a, uint8_t b) { return angle[a] < angle[b]; });
  auto same = [&](uint8_t a, uint8_t b) { return length(vertices[a] - vertices[b]) < 1e-12; };
  // The same vertex found from more than one triple (co-circular codes).
  m = std::unique(order.begin(), order.begin() + m, same) - order.begin();
  while (m > 1 && same(order[0], order[m - 1])) --m;
  double error = 0, area = 0;
  for (size_t i = 0; i < m; ++i) {
    const Vec3 a = vertices[order[i]], b = vertices[order[(i + 1) % m]];
    const Vec3 ab = cross(a, b);
    const double det = dot(site, ab);
    // The integrand varies along the edge on the scale of the edge's distance from the site
    // (dtheta/ds peaks at the foot of the perpendicular): one Gauss block per piece no longer
    // than that distance. A narrow cell (tuned16's 13 around each pole, 0.31 degrees wide)
    // needs this: one block per edge left its rows 1 and 241 4.6e-7 deg (2.6e-6 of the mean)
    // too high, FS264's rows up to 5.5e-9 (measured against the test's clipped cells).
    const double dist = std::fabs(det) / std::max(length(ab), 1e-300);  // sine of it
    const int pieces = static_cast<int>(std::clamp(std::ceil(length(b - a) / dist), 1.0, 64.0));
    for (int p = 0; p < pieces; ++p)
      for (size_t n = 0; n < kNode8.size(); ++n) {
        const double s = (p + (kNode8[n] + 1) / 2) / pieces;
        const Vec3 q = (1 - s) * a + s * b;
        const double qq = dot(q, q), c = dot(site, q);
        const double sinQ = std::sqrt(std::max(0.0, qq - c * c));  // |site x q|
        const double R = smallAtan(sinQ / c);
        const double invQ = 1 / std::sqrt(qq);
        const double w = kWeight8[n] / (2 * pieces) * det / (qq - c * c);
        error += w * (sinQ * invQ - R * c * invQ);
        area += w * (1 - c * invQ);
      }
  }
  return {error, area};
}

CoderGeometry nearestGeometry(const DirectionCodec& codec, const RingCode& ring,
                              DirectionScheme scheme) {
  CoderGeometry g = ringRows(codec, ring, scheme);
  // Each cell's vertices, a fixed number of slots per cell (one allocation, not 65536).
  const auto vertices =
      std::make_unique_for_overwrite<VertexSlot[]>(size_t{ring.codeCount()} * kMaxVertices);
  std::vector<uint8_t> vertexCount(ring.codeCount(), 0);
  ring.forEachVoronoiVertex([&](Vec3 v, uint32_t k) {
    if (vertexCount[k] == kMaxVertices)
      throw std::logic_error("Voronoi cell with too many vertices");
    vertices[size_t{k} * kMaxVertices + vertexCount[k]++] = {v.x, v.y, v.z};
    RowGeometry& row = g.rows[ring.rowOf(k)];
    row.maxErrorDeg = std::max(row.maxErrorDeg, angleDeg(v, codec.decode(k)));
  });

  finishGeometry(g);
  double errorSum = 0, areaSum = 0;
  for (RowGeometry& row : g.rows) {
    double error = 0, area = 0;
    for (uint32_t j = 0; j < row.lngCount; ++j) {
      const uint32_t k = row.latBase + j;
      const auto [e, a] = voronoiIntegrals(
          ring.decodeTrig(k), std::span(vertices.get() + size_t{k} * kMaxVertices, vertexCount[k]));
      error += e;
      area += a;
    }
    row.meanErrorDeg = error / area * kDegPerRad;
    row.cellAreaSr = area / row.lngCount;
    errorSum += error;
    areaSum += area;
  }
  g.meanErrorDeg = errorSum / areaSum * kDegPerRad;
  return g;
}

// A ring code's rows from a table (scheme_geometry_tables.h): `rows` all of them, or with
// `southHalf` rows 0 .. L/2 - 1 of a code symmetric about the equator. nullopt when the table
// does not fit the code.
std::optional<CoderGeometry> tabulatedRing(const DirectionCodec& codec, const RingCode& ring,
                                           DirectionScheme scheme,
                                           std::span<const tables::RingRow> rows, bool southHalf) {
  CoderGeometry g = ringRows(codec, ring, scheme);
  const int L = ring.rowCount();
  if (southHalf ? L != 2 * static_cast<int>(rows.size()) || !ring.symmetric()
                : L != static_cast<int>(rows.size()))
    return std::nullopt;
  auto rowOf = [&](const RowGeometry& row) -> const tables::RingRow& {
    return rows[static_cast<size_t>(southHalf ? std::min(row.row, L - 1 - row.row) : row.row)];
  };
  for (RowGeometry& row : g.rows) {
    const tables::RingRow& t = rowOf(row);
    if (t.lngCount != row.lngCount) return std::nullopt;
    row.maxErrorDeg = t.maxErrorDeg;
    row.meanErrorDeg = t.meanErrorDeg;
  }
  finishGeometry(g);
  double errorSum = 0, areaSum = 0;
  for (RowGeometry& row : g.rows) {
    row.cellAreaSr = rowOf(row).cellAreaSr;
    errorSum += row.meanErrorDeg * row.cellAreaSr * row.lngCount;
    areaSum += row.cellAreaSr * row.lngCount;
  }
  g.meanErrorDeg = errorSum / areaSum;
  return g;
}

// oct24 (octahedral.h): its cells are not in rows, so the rows are 1-degree latitude strips.
// Per strip: the codes whose decoded direction lies in it, the exact worst case over the cells
// that reach into it (octahedralRoundedMaxErrorByLatitude), and the mean error sampled on
// kOctMeanSamples spherical Fibonacci directions (y = 1 - (2i + 1)/N, longitude 2 pi i / phi:
// equal area, so each strip gets samples in proportion to its area; 2^22 leave the sphere's
// mean within about 1e-4 relative of the exact integral, the polar strips' within a few %).
constexpr uint32_t kOctMeanSamples = 1u << 22;

CoderGeometry octahedralGeometry(const OctahedralCodec& codec) {
  constexpr int kStrips = 180;
  CoderGeometry g;
  g.codec = codec.name();
  g.scheme = DirectionScheme::oct24;
  g.codesDefined = codec.codeCount();
  g.rowsAreLatitudeStrips = true;
  g.meanHow = "sampled: " + std::to_string(kOctMeanSamples) + " spherical Fibonacci directions";
  auto stripOf = [](Vec3 u) {
    return std::clamp(static_cast<int>(latitudeDeg(u) + 90), 0, kStrips - 1);
  };
  const std::vector<double> stripMax =
      octahedralRoundedMaxErrorByLatitude(codec.bitsPerAxis(), kStrips);
  std::vector<uint32_t> codes(kStrips, 0);
  std::vector<double> errorSum(kStrips, 0), samples(kStrips, 0);
  constexpr uint32_t kBlock = 4096;
  std::vector<uint32_t> in(kBlock);
  std::vector<Vec3> out(kBlock), dirs(kBlock);
  for (uint64_t first = 0; first < codec.codeCount(); first += kBlock) {
    const size_t n = std::min<uint64_t>(kBlock, codec.codeCount() - first);
    for (size_t i = 0; i < n; ++i) in[i] = static_cast<uint32_t>(first + i);
    codec.decodeMany(std::span(in.data(), n), std::span(out.data(), n));
    for (size_t i = 0; i < n; ++i) ++codes[stripOf(out[i])];
  }
  const double goldenFraction = (std::sqrt(5.0) - 1) / 2;
  for (uint32_t first = 0; first < kOctMeanSamples; first += kBlock) {
    for (uint32_t i = 0; i < kBlock; ++i) {
      const double k = first + i;
      const double y = 1 - (2 * k + 1) / kOctMeanSamples, r = std::sqrt(1 - y * y);
      const double lng = 2 * kPi * (k * goldenFraction - std::floor(k * goldenFraction));
      dirs[i] = {r * std::cos(lng), y, r * std::sin(lng)};
    }
    codec.encodeMany(dirs, in);
    codec.decodeMany(in, out);
    for (uint32_t i = 0; i < kBlock; ++i) {
      const int strip = stripOf(dirs[i]);
      errorSum[strip] += angleDeg(dirs[i], out[i]);
      samples[strip] += 1;
    }
  }
  for (int k = 0; k < kStrips; ++k) {
    RowGeometry row;
    row.row = row.rowCode = k;
    row.latLoDeg = k - 90.0;
    row.latHiDeg = k - 89.0;
    row.latDeg = k - 89.5;
    row.lngCount = codes[k];
    row.maxErrorDeg = stripMax[k];
    row.meanErrorDeg = samples[k] ? errorSum[k] / samples[k] : 0;
    g.rows.push_back(row);
  }
  finishGeometry(g);
  // The sphere's mean from all samples at once (each the same area), not the strips' rounding.
  double total = 0, count = 0;
  for (int k = 0; k < kStrips; ++k) total += errorSum[k], count += samples[k];
  g.meanErrorDeg = total / count;
  return g;
}

}  // namespace

namespace {

// The scheme (scheme.h) one of whose coders is `codecName`, or nullptr.
const SchemeInfo* schemeOfCoder(std::string_view codecName) {
  for (const SchemeInfo& s : kSchemes)
    if (!codecName.empty() && (s.coders[0] == codecName || s.coders[1] == codecName)) return &s;
  return nullptr;
}

}  // namespace

std::optional<CoderGeometry> computeCoderGeometry(std::string_view codecName) {
  const SchemeInfo* scheme = schemeOfCoder(codecName);
  if (!scheme) return std::nullopt;
  if (scheme->id == DirectionScheme::legacy)
    return legacyGeometry(codecName == schemeCoder(scheme->id, LegacyDecode::edge)
                              ? LegacyDecode::edge
                              : LegacyDecode::centre);
  const DirectionCodec* codec = findCodec(codecName);
  if (!codec) return std::nullopt;
  if (auto* oct = dynamic_cast<const OctahedralCodec*>(codec)) return octahedralGeometry(*oct);
  RingEncoder encoder = RingEncoder::nearest;
  const RingCode* ring = ringCodeOf(*codec, &encoder);
  if (!ring) return std::nullopt;
  if (encoder == RingEncoder::rounding) return roundingGeometry(*codec, *ring);
  return nearestGeometry(*codec, *ring, scheme->id);
}

const CoderGeometry* coderGeometry(std::string_view codecName) {
  static std::mutex lock;
  static std::map<std::string, std::unique_ptr<CoderGeometry>, std::less<>> built;
  std::lock_guard guard(lock);
  if (auto it = built.find(codecName); it != built.end()) return it->second.get();
  std::optional<CoderGeometry> g;
  if (codecName == "legacy-edge") g = legacyGeometry(LegacyDecode::edge, tables::kLegacyEdge);
  if (codecName == "legacy-centre") g = legacyGeometry(LegacyDecode::centre, tables::kLegacyCentre);
  if (codecName == defaultCoder(DirectionScheme::fs264))
    if (const DirectionCodec* codec = findCodec(codecName))
      g = tabulatedRing(*codec, fs264RingCode(), DirectionScheme::fs264, tables::kFs264NearestSouth,
                        true);
  if (codecName == defaultCoder(DirectionScheme::tuned16))
    if (const DirectionCodec* codec = findCodec(codecName))
      g = tabulatedRing(*codec, tuned16RingCode(), DirectionScheme::tuned16, tables::kTuned16,
                        false);
  if (!g) g = computeCoderGeometry(codecName);
  if (!g) return nullptr;
  auto [it, added] =
      built.emplace(std::string(codecName), std::make_unique<CoderGeometry>(std::move(*g)));
  return it->second.get();
}

}  // namespace povcodec
