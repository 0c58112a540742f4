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

#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/codecs/tuned16.h"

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
  if (s == DirectionScheme::tuned16) return "tuned16";
  if (s == DirectionScheme::oct24) return "oct12-rtn";
  return s == DirectionScheme::legacy ? "legacy-centre" : "fs264-nearest";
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
// other, so two cells give the whole row.
CoderGeometry legacyGeometry(LegacyDecode how) {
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
    r.maxErrorDeg = std::max(cellMaxErrorDeg(zero), cellMaxErrorDeg(one));
    const double integral = cellErrorIntegral(zero) + 252 * cellErrorIntegral(one);
    r.meanErrorDeg = integral / bandArea(r.latLoDeg, r.latHiDeg);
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

// The nearest encoder: Voronoi cells. As ring_code.h proves, their vertices are the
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

// fs264-nearest's rows 0 .. 112 (the south half; the north mirrors it) as nearestGeometry()
// computes them: LngCount, max, mean, mean cell area. The exact computation takes about 0.2 s,
// more than `stats` needs for a whole 10-million-photon map, so it is fixed here; the unit test
// recomputes every row (and prints this table anew should FS264 ever change), and
// coderGeometry() falls back to computing when the table's LngCount differ from FS264's.
struct TabulatedRow {
  uint32_t lngCount;
  double maxErrorDeg, meanErrorDeg, cellAreaSr;
};
constexpr std::array<TabulatedRow, 113> kFs264NearestSouth = {{
    {1, 0.461877714125, 0.280816065389, 0.000168834739881},
    {6, 0.568874260221, 0.302201717293, 0.000191346134843},
    {13, 0.568874222185, 0.301589059681, 0.00019014973193},
    {19, 0.562900395322, 0.302489772455, 0.000192569843217},
    {26, 0.556462821417, 0.300010645427, 0.000188977680899},
    {32, 0.554773233724, 0.301446736083, 0.000191177857146},
    {38, 0.558513473572, 0.302565915885, 0.000192787624372},
    {45, 0.560318768496, 0.301066543952, 0.000190597118145},
    {51, 0.562162523645, 0.301816419647, 0.000191723283636},
    {57, 0.562162287447, 0.302446799335, 0.000192635433745},
    {64, 0.559299275917, 0.30133924282, 0.000191022015771},
    {70, 0.558027671051, 0.301803284157, 0.000191721023538},
    {76, 0.559420577953, 0.302202885784, 0.000192306687926},
    {83, 0.560282306694, 0.301298361631, 0.000190994323196},
    {89, 0.561127949649, 0.301598540374, 0.000191453463772},
    {95, 0.561820739531, 0.302000576773, 0.000191993000383},
    {101, 0.561820745363, 0.302192258717, 0.000192287690501},
    {108, 0.559836867115, 0.301402789042, 0.000191153094156},
    {114, 0.553966393397, 0.301537617991, 0.000191376044074},
    {120, 0.554654563435, 0.301761626591, 0.000191676629157},
    {126, 0.555233935125, 0.301937761124, 0.000191912953085},
    {132, 0.555714309956, 0.30207122529, 0.000192092043578},
    {138, 0.556104329229, 0.302166328342, 0.000192219711417},
    {144, 0.560103788594, 0.302129559369, 0.00019219741948},
    {151, 0.560149916553, 0.301404600848, 0.000191171436248},
    {157, 0.560188124535, 0.301339456026, 0.000191113631709},
    {163, 0.560187873154, 0.301432712949, 0.00019121413745},
    {168, 0.560151553679, 0.302085016708, 0.000192137327586},
    {174, 0.556966630341, 0.302098770487, 0.000192130902498},
    {180, 0.556960459734, 0.30200083371, 0.000192000007695},
    {186, 0.556903062282, 0.301882166843, 0.000191841328109},
    {192, 0.556797675565, 0.301743873601, 0.000191656329609},
    {198, 0.560463460967, 0.301658789445, 0.00019152231689},
    {203, 0.561460510397, 0.302041817384, 0.000192076090925},
    {209, 0.561459825393, 0.30190282488, 0.000191869441986},
    {215, 0.561034340672, 0.301740856981, 0.000191634125601},
    {220, 0.560099799043, 0.30201275542, 0.000192035878254},
    {226, 0.560099724876, 0.30180532198, 0.000191739161197},
    {232, 0.560205269481, 0.30157809623, 0.000191417724155},
    {237, 0.560755954595, 0.301814635109, 0.000191752730198},
    {242, 0.560755948347, 0.30201637905, 0.000192039247475},
    {248, 0.560534340885, 0.30177926116, 0.000191688417748},
    {253, 0.560902173265, 0.301859910491, 0.000191829199601},
    {259, 0.560902246884, 0.3015822731, 0.0001914253736},
    {264, 0.560371249783, 0.301663499317, 0.000191550532117},
    {269, 0.560555525331, 0.30176968406, 0.00019169272664},
    {274, 0.560678161601, 0.30184460156, 0.000191793041081},
    {279, 0.560745126924, 0.301889409168, 0.000191853038209},
    {284, 0.560756131693, 0.301905191551, 0.000191874177769},
    {289, 0.560756964983, 0.301892966935, 0.000191857825522},
    {294, 0.560715464816, 0.301853692751, 0.000191805261359},
    {299, 0.560621421411, 0.301788270715, 0.000191717686603},
    {304, 0.560479841813, 0.30169755144, 0.000191596230591},
    {309, 0.56092953887, 0.301628887732, 0.000191491165798},
    {313, 0.560928844042, 0.301852401219, 0.00019181685426},
    {318, 0.561149352425, 0.301775293193, 0.000191687618678},
    {322, 0.56114974299, 0.301935919178, 0.000191928276976},
    {327, 0.561150240142, 0.301805046853, 0.000191727820962},
    {331, 0.561150641513, 0.301906172462, 0.000191888124355},
    {336, 0.560663190021, 0.301724498552, 0.000191620300196},
    {340, 0.559562275608, 0.301811596205, 0.000191749358416},
    {344, 0.559742712299, 0.301912078278, 0.000191883871513},
    {348, 0.560655805119, 0.301941170877, 0.000191934350221},
    {353, 0.560709122536, 0.301659505151, 0.000191533836871},
    {357, 0.560714211545, 0.301634837888, 0.000191512693155},
    {361, 0.560714089725, 0.301664230899, 0.000191540730014},
    {364, 0.560666029839, 0.301938417261, 0.000191930448028},
    {368, 0.559822348212, 0.301909662937, 0.000191880622297},
    {372, 0.559680515655, 0.301814249653, 0.000191752889867},
    {376, 0.560694215877, 0.301731734292, 0.000191631588153},
    {379, 0.561113040779, 0.301885470807, 0.000191859141701},
    {383, 0.561114371837, 0.30178720179, 0.000191706055721},
    {386, 0.561056814535, 0.3018825685, 0.000191855053988},
    {390, 0.561056075753, 0.301731005345, 0.000191630989474},
    {393, 0.560092743034, 0.301806856098, 0.00019174320256},
    {396, 0.560234000422, 0.30189104559, 0.000191855904878},
    {399, 0.560320080127, 0.3019462469, 0.000191929792604},
    {402, 0.560351122349, 0.3019728832, 0.00019196544125},
    {405, 0.56035185405, 0.301971373847, 0.000191963416464},
    {408, 0.560329105939, 0.301942134522, 0.000191924274441},
    {411, 0.560254821315, 0.30188557736, 0.000191848562327},
    {414, 0.560128593502, 0.301802111088, 0.000191736818595},
    {417, 0.561029911895, 0.301726939568, 0.000191626373352},
    {419, 0.561030723067, 0.301862146669, 0.000191827020622},
    {422, 0.560743940879, 0.301766967336, 0.000191680082783},
    {424, 0.560662211401, 0.301845001731, 0.000191803948193},
    {427, 0.560861708891, 0.301695711211, 0.000191584768808},
    {429, 0.56100748594, 0.301751670221, 0.000191669403231},
    {431, 0.561099038932, 0.301813390246, 0.000191752033791},
    {433, 0.561136138571, 0.301846751603, 0.000191796693188},
    {435, 0.561135800025, 0.301852006603, 0.000191803724588},
    {437, 0.561119161933, 0.301829411635, 0.000191773472096},
    {439, 0.561050119309, 0.301779227076, 0.000191706280763},
    {441, 0.560926179273, 0.301734722262, 0.000191637393732},
    {442, 0.560751278339, 0.301887490854, 0.000191860498652},
    {444, 0.560862843697, 0.301820309527, 0.000191752054515},
    {445, 0.561146986287, 0.301916208367, 0.000191898868567},
    {447, 0.561147429583, 0.301793796357, 0.000191716610959},
    {448, 0.560934758409, 0.301866039286, 0.000191822552604},
    {449, 0.561056930223, 0.301910295972, 0.000191890858294},
    {451, 0.561057199765, 0.301705734301, 0.000191598755977},
    {452, 0.560526871435, 0.30169424553, 0.000191592553001},
    {453, 0.560526833202, 0.301687334146, 0.000191583296528},
    {454, 0.561001273314, 0.302561620514, 0.000191569450196},
    {454, 0.56100178532, 0.302751656689, 0.000191842190648},
    {455, 0.560853130348, 0.30181437967, 0.000191753380125},
    {456, 0.5610034797, 0.302605204583, 0.000191627933072},
    {456, 0.561003769532, 0.302710345375, 0.000191786715229},
    {457, 0.560938232347, 0.30259856478, 0.000191620169395},
    {457, 0.561126525763, 0.303558153545, 0.000191736723386},
    {457, 0.561261211211, 0.303645816601, 0.000191848958573},
    {457, 0.561261400498, 0.302790781881, 0.000191890117374},
    {458, 0.560765880528, 0.302563204825, 0.000191575689623},
}};

std::optional<CoderGeometry> tabulatedFs264Nearest(const DirectionCodec& codec,
                                                   const RingCode& ring) {
  CoderGeometry g = ringRows(codec, ring, DirectionScheme::fs264);
  const int L = ring.rowCount();
  if (L != 2 * static_cast<int>(kFs264NearestSouth.size()) || !ring.symmetric())
    return std::nullopt;
  for (RowGeometry& row : g.rows) {
    const TabulatedRow& t = kFs264NearestSouth[std::min(row.row, L - 1 - row.row)];
    if (t.lngCount != row.lngCount) return std::nullopt;
    row.maxErrorDeg = t.maxErrorDeg;
    row.meanErrorDeg = t.meanErrorDeg;
  }
  finishGeometry(g);
  double errorSum = 0, areaSum = 0;
  for (RowGeometry& row : g.rows) {
    const TabulatedRow& t = kFs264NearestSouth[std::min(row.row, L - 1 - row.row)];
    row.cellAreaSr = t.cellAreaSr;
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

std::optional<CoderGeometry> computeCoderGeometry(std::string_view codecName) {
  if (codecName == "legacy-edge") return legacyGeometry(LegacyDecode::edge);
  if (codecName == "legacy-centre") return legacyGeometry(LegacyDecode::centre);
  if (codecName != "fs264-seed" && codecName != "fs264-nearest" && codecName != "tuned16" &&
      codecName != "oct12-rtn")
    return std::nullopt;
  const DirectionCodec* codec = findCodec(codecName);
  if (!codec) return std::nullopt;
  if (codecName == "oct12-rtn")
    return octahedralGeometry(dynamic_cast<const OctahedralCodec&>(*codec));
  if (codecName == "fs264-seed") return roundingGeometry(*codec, fs264RingCode());
  if (codecName == "tuned16")
    return nearestGeometry(*codec, tuned16RingCode(), DirectionScheme::tuned16);
  return nearestGeometry(*codec, fs264RingCode(), DirectionScheme::fs264);
}

const CoderGeometry* coderGeometry(std::string_view codecName) {
  static std::mutex lock;
  static std::map<std::string, std::unique_ptr<CoderGeometry>, std::less<>> built;
  std::lock_guard guard(lock);
  if (auto it = built.find(codecName); it != built.end()) return it->second.get();
  std::optional<CoderGeometry> g;
  if (codecName == "fs264-nearest")
    if (const DirectionCodec* codec = findCodec(codecName))
      g = tabulatedFs264Nearest(*codec, fs264RingCode());
  if (!g) g = computeCoderGeometry(codecName);
  if (!g) return nullptr;
  auto [it, added] =
      built.emplace(std::string(codecName), std::make_unique<CoderGeometry>(std::move(*g)));
  return it->second.get();
}

}  // namespace povcodec
