// tune_ring_table: the search that found the tuned16 ring table (tuned16.h), and the report
// committed as docs/tuned16.txt (and, with --equator-row, tuned16-v1's, docs/tuned16-v1.txt):
//
//   tune_ring_table > docs/tuned16.txt          (--cpp: also the initialisers for tuned16.cpp)
//
// stdout is the report: every candidate evaluated, the chosen table and its exact figures. It
// is deterministic (no clock, no random numbers, no threads): the same build prints the same
// bytes. (Another libm could move the last digits of a latitude and so, conceivably, a choice.)
// Progress and the run time go to stderr. Single-threaded; about 30 s of CPU on one core here
// (the 14 beam searches of stages A and B, 2 to 3 s each).
//
// The problem. A ring code (ring_code.h; the idea is Smith, Petrova & Schaefer 2012's) puts n_r
// equally spaced codes on each latitude row r. We want 2^16 codes whose worst case under the
// nearest encoder (the covering radius: the farthest Voronoi vertex from its code) is as small
// as possible while the mean over uniform directions stays at or below FS264's. No 65536 points
// do better than the hexagonal covering, sqrt(8 pi / (3 sqrt 3 N)) = 0.4922 degrees, every cell a
// regular hexagon of area 4 pi / N (Kershner 1939 in the plane; L. Fejes Toth's bound on the
// sphere agrees to first order in 1/N). For the mean, no cell of area 4 pi / N has a lower mean
// distance than a disc, 0.2984 degrees; the regular hexagon, the best polygon (Fejes Toth's
// moment theorem, in the plane), has 0.2993.
//
// What the structure allows, and what the search exploits:
//  - Two adjacent rows with the same count, offsets half a cell apart, form a staggered strip:
//    its Voronoi vertices are (g^2 + s^2/4) / (2g) from their codes (s the spacing along the
//    row, g the row gap), 0.577 s for the hexagonal g = sqrt(3)/2 s.
//  - Rows with different counts drift in phase against each other; with coprime counts every
//    relative phase occurs somewhere along the strip, the worst (about lined-up codes,
//    rectangular cells, sqrt(s^2 + g^2) / 2) included, so such a "transition" strip must be
//    narrower. When the counts share a large factor (400 -> 350 = 50 x 8 -> 50 x 7) the strip is
//    50 copies of one short pattern whose few phases can miss the worst: at 32 degrees and the
//    same gap, 400 -> 350 gives 0.4966 where 349 and 351 give 0.512.
//  - A band of equal counts cannot go on for ever: s shrinks as cos(lat), so its rows spread
//    apart (taller cells) until a transition resets the spacing; near the poles every row is
//    its own band.
//
// The search:
//  1. Beam search from the equator to the pole, one row at a time, for a target worst case R
//     and a price lambda per code. A partial table scores
//       (integral of the error over the strips built so far) + lambda * codes
//       + (the cap still to cover) x (the best error-plus-price rate of ideal cells),
//     so that the lowest score is the lowest mean for its number of codes. From each partial
//     table: the same count again, staggered (offset + 1/2); a transition to a count whose
//     spacing is 0.85 .. 1.15 times the ideal cell's side (5 values), or that shares a factor
//     >= 8 with the current count (offsets 0 and 1/2 then); the pole (one code at 90 degrees);
//     or, within R of the pole, an empty cap. Each candidate row goes to the latitude with the
//     lowest score among those keeping its strip's worst case <= R (golden section below the
//     highest such latitude) and ring_code.h's condition that the rounding encoder's worst case
//     Eseed stays below the smallest row gap. Tables are mirror-symmetric (the hemisphere decode
//     tables need it) with an even number of rows: no row on the equator, so a direction keeps
//     the side of the horizon it came from (a row at latitude 0 decodes every direction within
//     half a row gap of the horizon to exactly horizontal, which POV-Ray's gather then drops
//     from a floor: issue 28). The two rows astride the equator are mirror images, lined up
//     (rectangular cells): the search starts from a pair (a, n0), n0 = 400 .. 560 codes, at the
//     highest a keeping their strip's worst case <= R, and at 97% and 94% of it; the next row
//     goes to 3a, so that row 0 sits in the middle of its latitude cell [0, 2a], as FS264's
//     first row does (0.4 degrees in 0 .. 0.8): a row below the middle decodes the directions
//     just above the horizon too flat, and POV-Ray weighs a photon grazing a floor by about its
//     elevation (docs/render-impact.md). With
//     --equator-row it searches as it did for the first tuned16 table (tuned16-v1, kept for
//     reading old maps): a row on the equator of 400 .. 470 codes (even: the total is then even).
//     Beam width 4: the 4 best partial tables with distinct last rows go on at each step.
//  2. Stage A: the smallest R at which the fewest-codes price (lambda = 1.3e-6 rad sr per code)
//     finds a table of <= 65536 codes whose mean, scaled to 65536 codes by sqrt(codes / 65536),
//     is <= FS264's (recomputed here, 0.3019 to 4 digits): bisection, 9 halvings between
//     0.4925 degrees (just above the hexagonal bound) and 0.5200 (reachable).
//  3. Stage B: at that R, tables of exactly 65536 codes (a last row takes whatever the rows
//     before it leave, on the latitude grid that completes the table with the least error), for
//     lambda = 6, 8, 10, 13 x 1e-7; the lowest mean is the table.
//
// Exactness: the worst case of a strip is its farthest Voronoi vertex: each edge between two
// neighbours in a row, with the code of the other row whose circumcircle through the edge is
// empty (the candidate whose circumcentre is farthest toward the edge's row). docs/ring-code.md
// shows these triangles are all of the Delaunay triangulation once Eseed < the row gap (checked).
// The mean integrates the distance exactly over the Voronoi cells: each cell splits at its edges'
// midpoints into right spherical triangles (code P, edge midpoint M, vertex V); in polar
// coordinates about P the distance integrates to the integral over the angle of
// sin R - R cos R, R(theta) = atan(tan|PM| / cos theta), analytic in theta, so Gauss-Legendre
// converges fast: 4 nodes in the search (within 4e-7 degrees of the mean), 12 for the figures
// reported (the same as 32 nodes to 1e-12). The report checks itself: the cells' areas add to
// 4 pi, the max equals RingCode::exactMaxError's, and the mean agrees with 2^22 spherical
// Fibonacci directions through RingCode::encodeNearest.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <optional>
#include <vector>

#include "codecs/ring_code_private.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/ring_code.h"
#include "povcodec/codecs/smith.h"
#include "povcodec/vec3.h"

namespace {

using povcodec::kDegPerRad;
using povcodec::kPi;
using povcodec::RingCode;
using povcodec::RingTable;
using povcodec::Vec3;

constexpr double kHalfPi = kPi / 2, kTwoPi = 2 * kPi;
constexpr int64_t kTargetCodes = 65536;

double angleRad(Vec3 a, Vec3 b) {
  return std::atan2(povcodec::length(povcodec::cross(a, b)), povcodec::dot(a, b));
}

// ---------------------------------------------------------------------------------------------
// Geometry of rows and strips

// One row of the north half: latitude (radians), count, offset in cells (ring_code.h).
struct Row {
  double lat = 0;
  uint32_t n = 1;
  double off = 0;
};

// A row's codes as ring_code.h decodes them: lng(j) = ((j + o) / n - 0.5) 2 pi.
struct RowSites {
  double sinLat = 0, cosLat = 1;
  uint32_t n = 1;
  double off = 0;
  bool pole = false;
  explicit RowSites(const Row& r) : n(r.n), off(r.off) {
    if (std::fabs(r.lat) == kHalfPi) {
      pole = true;
      sinLat = r.lat > 0 ? 1 : -1;
      cosLat = 0;
    } else {
      sinLat = std::sin(r.lat);
      cosLat = std::cos(r.lat);
    }
  }
  Vec3 site(int64_t j) const {
    if (pole) return {0.0, sinLat, 0.0};
    const double lng = ((static_cast<double>(j) + off) / n - 0.5) * kTwoPi;
    return {cosLat * std::cos(lng), sinLat, cosLat * std::sin(lng)};
  }
};

// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre recurrence).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int m) : x(m), w(m) {
    for (int i = 0; i < m; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (m + 0.5)), dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= m; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = m * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      x[i] = (1 - z) / 2;
      w[i] = 1 / ((1 - z * z) * dp * dp);
    }
  }
};

// sin r - r cos r (the integral of rho sin rho) and 1 - cos r, by their series for small r.
double polarError(double r) {
  if (r > 0.1) return std::sin(r) - r * std::cos(r);
  const double r2 = r * r;
  return r2 * r * (1.0 / 3 - r2 * (1.0 / 30 - r2 * (1.0 / 840 - r2 * (1.0 / 45360))));
}
double polarArea(double r) {
  if (r > 0.1) return 1 - std::cos(r);
  const double r2 = r * r;
  return r2 * (0.5 - r2 * (1.0 / 24 - r2 * (1.0 / 720 - r2 * (1.0 / 40320))));
}

struct Integral {
  double error = 0;  // of the distance to the cell's code, rad sr
  double area = 0;   // sr
};

// Right spherical triangle: code P, right angle at M (|PM| = d), vertex V (|MV| = |h|, h < 0
// when V lies beyond M on the far side: it then cancels part of the neighbouring piece).
Integral rightTriangle(double d, double h, const GaussLegendre& gl) {
  const double sign = h < 0 ? -1.0 : 1.0;
  const double theta = std::atan(std::tan(std::fabs(h)) / std::sin(d));
  const double td = std::tan(d);
  Integral out;
  for (size_t i = 0; i < gl.x.size(); ++i) {
    const double rho = std::atan(td / std::cos(theta * gl.x[i]));
    out.error += gl.w[i] * polarError(rho);
    out.area += gl.w[i] * polarArea(rho);
  }
  out.error *= sign * theta;
  out.area *= sign * theta;
  return out;
}

Vec3 circumcentre(Vec3 p, Vec3 q, Vec3 c) {
  Vec3 v = povcodec::normalized(povcodec::cross(q - p, c - p));
  if (povcodec::dot(v, p) < 0) v = -1.0 * v;
  return v;
}

// Edge (x, y) of a Delaunay triangle with third vertex z and circumcentre v: the two right
// triangles (x, M, v) and (y, M, v), congruent, one in each code's cell.
void addEdge(Vec3 x, Vec3 y, Vec3 z, Vec3 v, const GaussLegendre& gl, Integral& acc) {
  const Vec3 nrm = povcodec::cross(x, y);
  double h = angleRad(povcodec::normalized(x + y), v);
  if ((povcodec::dot(nrm, v) < 0) != (povcodec::dot(nrm, z) < 0)) h = -h;
  const Integral p = rightTriangle(angleRad(x, y) / 2, h, gl);
  acc.error += 2 * p.error;
  acc.area += 2 * p.area;
}

struct StripFigures {
  double maxRad = 0;  // farthest Voronoi vertex from its codes
  Integral sum;       // over the strip's Delaunay triangles' pieces of cells
};

// The strip between row a (below) and row b (above). Its Delaunay triangles: each edge between
// neighbours of one row with its apex in the other row, the code whose circumcircle through the
// edge is empty, i.e. whose circumcentre lies farthest toward the edge's row (circles through
// two points of a row are nested on the other side). The apex is one of the two codes either
// side of the edge's mid-longitude; four are tried. A rotation by 2 pi / gcd(n_a, n_b) maps both
// rows onto themselves, so one period is computed. gl null: the worst case only.
StripFigures evaluateStrip(const Row& rowA, const Row& rowB, const GaussLegendre* gl) {
  const RowSites a(rowA), b(rowB);
  StripFigures st;
  const uint32_t period = (a.pole || b.pole) ? 1 : std::gcd(a.n, b.n);
  std::vector<Vec3> own, other;
  auto side = [&](const RowSites& r, const RowSites& q, bool up) {
    if (r.pole || r.n < 2) return;
    const uint32_t m = r.n / period;
    own.resize(m + 1);
    for (uint32_t j = 0; j <= m; ++j) own[j] = r.site(j);
    const bool single = q.pole || q.n == 1;
    auto firstK = [&](uint32_t j) {  // first of the four apex candidates for edge j
      const double mid = (j + 0.5 + r.off) / r.n;
      return static_cast<int64_t>(std::floor(q.n * mid - q.off)) - 1;
    };
    const int64_t kLo = single ? 0 : firstK(0);
    const int64_t kHi = single ? 0 : firstK(m - 1) + 3;
    other.resize(kHi - kLo + 1);
    for (int64_t k = kLo; k <= kHi; ++k) other[k - kLo] = q.site(k);
    for (uint32_t j = 0; j < m; ++j) {
      const Vec3 p = own[j], pn = own[j + 1];
      Vec3 v{}, c = other[0];
      if (single) {
        v = circumcentre(p, pn, c);
      } else {
        double bestY = up ? 2 : -2;
        const int64_t k0 = firstK(j);
        for (int64_t k = k0; k <= k0 + 3; ++k) {
          const Vec3 ck = other[k - kLo], vk = circumcentre(p, pn, ck);
          if (up ? vk.y < bestY : vk.y > bestY) {
            bestY = vk.y;
            v = vk;
            c = ck;
          }
        }
      }
      st.maxRad = std::max(st.maxRad, angleRad(v, p));
      if (gl) {
        Integral acc;
        addEdge(p, pn, c, v, *gl, acc);
        addEdge(p, c, pn, v, *gl, acc);
        addEdge(pn, c, p, v, *gl, acc);
        st.sum.error += period * acc.error;
        st.sum.area += period * acc.area;
      }
    }
  };
  side(a, b, true);
  side(b, a, false);
  return st;
}

// The cap above a last row that is not a pole: every code of the row is equally far from the
// pole, which is a vertex of all their cells.
StripFigures evaluateCap(const Row& row, const GaussLegendre* gl) {
  const RowSites t(row);
  const Vec3 pole{0, 1, 0};
  StripFigures st;
  st.maxRad = kHalfPi - row.lat;
  if (!gl) return st;
  const Vec3 p = t.site(0), q = t.site(1);
  const Integral i =
      rightTriangle(angleRad(p, q) / 2, angleRad(povcodec::normalized(p + q), pole), *gl);
  st.sum.error = 2.0 * row.n * i.error;
  st.sum.area = 2.0 * row.n * i.area;
  return st;
}

// The rounding encoder's worst case over one row's cells, [lo, hi] in latitude (as
// RingCode::roundingMaxErrorRad computes it): ring_code.h needs every row's below the row gap.
double roundingCornerRad(const Row& r, double lo, double hi) {
  const RowSites s(r);
  if (s.pole) return kHalfPi - std::fabs(r.lat > 0 ? lo : hi);
  const Vec3 p = s.site(0);
  const double lng = (r.off / r.n - 0.5) * kTwoPi, h = kPi / r.n;
  double worst = 0;
  for (double phi : {lo, hi})
    for (double l : {lng - h, lng + h})
      worst = std::max(
          worst,
          angleRad({std::cos(phi) * std::cos(l), std::sin(phi), std::cos(phi) * std::sin(l)}, p));
  return worst;
}

// ---------------------------------------------------------------------------------------------
// Whole tables: the north half, mirrored to the south. rows[0] is either on the equator (the
// equator row, its own mirror: an odd row count) or north of it (its mirror image is a row of
// its own, lined up with it: an even row count, no code on the equator).

using Half = std::vector<Row>;

bool hasEquatorRow(const Half& h) {
  return h[0].lat == 0;
}

int64_t codeCount(const Half& h) {
  int64_t total = hasEquatorRow(h) ? h[0].n : 2 * int64_t{h[0].n};
  for (size_t k = 1; k < h.size(); ++k) total += 2 * int64_t{h[k].n};
  return total;
}

Row mirrored(const Row& r) {
  return {-r.lat, r.n, r.off};
}

double cellLow(const Half& h, size_t k) {
  if (k == 0) return hasEquatorRow(h) ? -h[1].lat / 2 : 0.0;
  return (h[k - 1].lat + h[k].lat) / 2;
}
double cellHigh(const Half& h, size_t k) {
  return k + 1 == h.size() ? kHalfPi : (h[k].lat + h[k + 1].lat) / 2;
}

RingTable fullTable(const Half& h) {
  RingTable t;
  const size_t first = hasEquatorRow(h) ? 1 : 0;
  for (size_t k = h.size(); k-- > first;) {
    t.latitude.push_back(-h[k].lat);
    t.lngCount.push_back(h[k].n);
    t.lngOffset.push_back(h[k].off);
  }
  for (const Row& r : h) {
    t.latitude.push_back(r.lat);
    t.lngCount.push_back(r.n);
    t.lngOffset.push_back(r.off);
  }
  return t;
}

struct TableFigures {
  int64_t codes = 0;
  double maxDeg = 0, meanDeg = 0, areaError = 0, eseedDeg = 0, minGapDeg = 0;
};

// Strip s is rows s, s+1 of the half (the last is the cap when the half ends below the pole).
StripFigures evaluateHalfStrip(const Half& h, size_t s, const GaussLegendre* gl) {
  return s + 1 < h.size() ? evaluateStrip(h[s], h[s + 1], gl) : evaluateCap(h[s], gl);
}
size_t stripCount(const Half& h) {
  return h.back().lat == kHalfPi ? h.size() - 1 : h.size();
}

TableFigures evaluateTable(const Half& h, const GaussLegendre& gl) {
  TableFigures f;
  f.codes = codeCount(h);
  Integral sum;
  double maxRad = 0, eseed = 0, minGap = kPi;
  if (!hasEquatorRow(h)) {  // the strip astride the equator, its own mirror image
    const StripFigures st = evaluateStrip(mirrored(h[0]), h[0], &gl);
    maxRad = st.maxRad;
    sum = st.sum;
    minGap = 2 * h[0].lat;
  }
  for (size_t s = 0; s < stripCount(h); ++s) {
    const StripFigures st = evaluateHalfStrip(h, s, &gl);
    maxRad = std::max(maxRad, st.maxRad);
    sum.error += 2 * st.sum.error;  // and its mirror image
    sum.area += 2 * st.sum.area;
  }
  for (size_t k = 0; k < h.size(); ++k) {
    eseed = std::max(eseed, roundingCornerRad(h[k], cellLow(h, k), cellHigh(h, k)));
    if (k > 0) minGap = std::min(minGap, h[k].lat - h[k - 1].lat);
  }
  f.maxDeg = maxRad * kDegPerRad;
  f.meanDeg = sum.error / sum.area * kDegPerRad;
  f.areaError = sum.area / (4 * kPi) - 1;
  f.eseedDeg = eseed * kDegPerRad;
  f.minGapDeg = minGap * kDegPerRad;
  return f;
}

TableFigures evaluateRingCode(const RingCode& c, const GaussLegendre& gl) {
  // FS264 and Smith are symmetric; their north halves start at the equator row or, with an
  // even row count, at the first row north of it (the strip astride the equator is then its
  // own mirror image, counted once).
  const int L = c.rowCount();
  std::vector<Row> rows(L);
  for (int r = 0; r < L; ++r) rows[r] = {c.latitude()[r], c.lngCount()[r], c.lngOffset()[r]};
  TableFigures f;
  f.codes = c.codeCount();
  Integral sum;
  double maxRad = 0;
  for (int r = 0; r + 1 < L; ++r) {
    const StripFigures st = evaluateStrip(rows[r], rows[r + 1], &gl);
    maxRad = std::max(maxRad, st.maxRad);
    sum.error += st.sum.error;
    sum.area += st.sum.area;
  }
  f.maxDeg = maxRad * kDegPerRad;
  f.meanDeg = sum.error / sum.area * kDegPerRad;
  f.areaError = sum.area / (4 * kPi) - 1;
  f.eseedDeg = c.roundingMaxErrorRad() * kDegPerRad;
  f.minGapDeg = c.minRowGapRad() * kDegPerRad;
  return f;
}

// ---------------------------------------------------------------------------------------------
// Beam search (step 1 of the header)

struct Partial {
  Half rows;
  int64_t codes = 0;
  double eseed = 0, minGap = kPi, error = 0, score = 0;
  bool done = false;
};

class BeamSearch {
 public:
  // exactCodes: only tables of exactly that many codes complete (the last row takes the rest).
  // equatorRow: tables with a row on the equator (odd row count), else without (even).
  BeamSearch(double maxRad, double lambda, bool equatorRow,
             std::optional<int64_t> exactCodes = std::nullopt)
      : maxRad_(maxRad), lambda_(lambda), equatorRow_(equatorRow), exact_(exactCodes) {
    // The best rate (error + lambda * codes per steradian) for ideal cells of area A, whose mean
    // error is about 0.381 sqrt(A) (between the hexagon's 0.376 and the square's 0.383).
    rate_ = 1e300;
    for (double area = 0.5e-4; area < 5e-4; area *= 1.001) {
      const double r = 0.381 * std::sqrt(area) + lambda_ / area;
      if (r < rate_) {
        rate_ = r;
        idealArea_ = area;
      }
    }
  }

  std::vector<Partial> run() {
    std::vector<Partial> beam, completed;
    if (equatorRow_) {
      for (uint32_t n0 = kFirstEquatorCount; n0 <= kLastEquatorCount; n0 += 2) {
        Partial p;
        p.rows.push_back({0.0, n0, 0.0});
        p.codes = n0;
        p.score = score(p);
        beam.push_back(std::move(p));
      }
    } else {
      for (uint32_t n0 = kFirstPairCount; n0 <= kLastPairCount; n0 += 2)
        for (Partial& p : firstPair(n0)) beam.push_back(std::move(p));
    }
    while (!beam.empty()) {
      std::vector<Partial> next;
      for (const Partial& p : beam) expand(p, next);
      std::vector<Partial> active;
      for (Partial& c : next) {
        if (exact_ && (c.codes > *exact_ || (c.done && c.codes != *exact_))) continue;
        (c.done ? completed : active).push_back(std::move(c));
      }
      std::stable_sort(active.begin(), active.end(),
                       [](const Partial& x, const Partial& y) { return x.score < y.score; });
      beam.clear();
      for (Partial& c : active) {
        bool same = false;
        for (const Partial& b : beam)
          same |= b.rows.back().n == c.rows.back().n &&
                  std::fabs(b.rows.back().lat - c.rows.back().lat) < 1e-5;
        if (!same) beam.push_back(std::move(c));
        if (static_cast<int>(beam.size()) == kBeamWidth) break;
      }
    }
    return completed;
  }

 private:
  static constexpr uint32_t kFirstEquatorCount = 400, kLastEquatorCount = 470;
  // Without an equator row: the two rows astride it are lined up (mirror images), so their strip
  // needs rows closer to the equator, or more codes, than a staggered one.
  static constexpr uint32_t kFirstPairCount = 400, kLastPairCount = 560;
  static constexpr int kBeamWidth = 4, kSpacingCandidates = 5;
  static constexpr uint32_t kMinSharedFactor = 8;
  static constexpr double kEseedMargin = 1e-7;  // rad, below the smallest gap

  double score(const Partial& p) const {
    const double rest = p.done ? 0 : rate_ * 2 * kTwoPi * (1 - std::sin(p.rows.back().lat));
    return p.error + lambda_ * static_cast<double>(p.codes) + rest;
  }

  double lowerEdge(const Partial& p, double newLat) const {  // the last row's cell, below
    const size_t k = p.rows.size() - 1;
    if (k == 0) return equatorRow_ ? -newLat / 2 : 0.0;
    return (p.rows[k - 1].lat + p.rows[k].lat) / 2;
  }

  // The first row of a table without an equator row, (a, n0) and its mirror (-a, n0): the
  // strip between them keeps its worst case <= R below a highest latitude a (bisection); the
  // beam starts from that one and from a little below it, so the next strip has room.
  std::vector<Partial> firstPair(uint32_t n0) const {
    auto fits = [&](double a) {
      const Row r{a, n0, 0.0};
      return evaluateStrip(mirrored(r), r, nullptr).maxRad <= maxRad_;
    };
    double lo = 0, hi = maxRad_;
    if (fits(hi)) return {};
    for (int i = 0; i < 40; ++i) ((fits((lo + hi) / 2)) ? lo : hi) = (lo + hi) / 2;
    std::vector<Partial> out;
    for (double f : {1.0, 0.97, 0.94}) {
      const Row r{lo * f, n0, 0.0};
      if (!(r.lat > 0)) continue;
      Partial p;
      p.rows.push_back(r);
      p.codes = 2 * int64_t{n0};
      p.minGap = 2 * r.lat;
      p.error = evaluateStrip(mirrored(r), r, &gl_).sum.error;  // its own mirror: once
      p.score = score(p);
      out.push_back(std::move(p));
    }
    return out;
  }

  bool feasible(const Partial& p, const Row& r) const {
    const Row& t = p.rows.back();
    const double gap = r.lat - t.lat;
    if (!(gap > 0)) return false;
    const double e = roundingCornerRad(t, lowerEdge(p, r.lat), (t.lat + r.lat) / 2);
    const double last = r.lat == kHalfPi ? gap / 2 : 0;  // the pole's own cap
    if (std::max({p.eseed, e, last}) >= std::min(p.minGap, gap) - kEseedMargin) return false;
    return evaluateStrip(t, r, nullptr).maxRad <= maxRad_;
  }

  Partial child(const Partial& p, const Row& r) const {
    Partial c = p;
    const Row& t = p.rows.back();
    c.eseed = std::max(p.eseed, roundingCornerRad(t, lowerEdge(p, r.lat), (t.lat + r.lat) / 2));
    c.minGap = std::min(p.minGap, r.lat - t.lat);
    c.error += 2 * evaluateStrip(t, r, &gl_).sum.error;
    c.rows.push_back(r);
    c.codes += 2 * int64_t{r.n};
    if (r.lat == kHalfPi) {
      c.eseed = std::max(c.eseed, (r.lat - t.lat) / 2);
      c.done = true;
    }
    c.score = score(c);
    return c;
  }

  // Without an equator row, the row after the first pair (a, -a) goes to 3a: row 0's cell is
  // then [0, 2a] with its code in the middle, as FS264's first rows sit in theirs (half a row
  // height above the equator). A row below the middle of its cell decodes the directions just
  // above the horizon too flat, and POV-Ray's gather, weighing a floor photon by its cosine
  // to the normal, renders them too dark (docs/render-impact.md, the horizon scene).
  std::optional<double> pinnedLatitude(const Partial& p) const {
    if (equatorRow_ || p.rows.size() != 1) return std::nullopt;
    return 3 * p.rows[0].lat;
  }

  // The largest feasible latitude for the next row (n, off), or nullopt: from 2R above down in
  // steps of R/10 to the first feasible one, then bisection.
  std::optional<double> highestLatitude(const Partial& p, uint32_t n, double off) const {
    const double base = p.rows.back().lat;
    double hi = std::min(kHalfPi - 1e-9, base + 2 * maxRad_);
    if (feasible(p, {hi, n, off})) return hi;
    double lo = -1;
    for (double g = hi - base - 0.1 * maxRad_; g > 0.25 * maxRad_; g -= 0.1 * maxRad_) {
      if (feasible(p, {base + g, n, off})) {
        lo = base + g;
        break;
      }
      hi = base + g;
    }
    if (lo < 0) return std::nullopt;
    for (int i = 0; i < 20; ++i) {
      const double mid = (lo + hi) / 2;
      (feasible(p, {mid, n, off}) ? lo : hi) = mid;
    }
    return lo;
  }

  // The feasible child of (n, off) with the lowest score: golden section on
  // [base + 0.55 (top - base), top], top the highest feasible latitude.
  std::optional<Partial> bestChild(const Partial& p, uint32_t n, double off) const {
    auto at = [&](double lat) -> std::optional<Partial> {
      const Row r{lat, n, off};
      if (!feasible(p, r)) return std::nullopt;
      return child(p, r);
    };
    if (const std::optional<double> pinned = pinnedLatitude(p)) return at(*pinned);
    const std::optional<double> top = highestLatitude(p, n, off);
    if (!top) return std::nullopt;
    auto cost = [](const std::optional<Partial>& c) { return c ? c->score : 1e300; };
    constexpr double kGolden = 0.6180339887498949;
    double a = p.rows.back().lat + 0.55 * (*top - p.rows.back().lat), b = *top;
    double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
    std::optional<Partial> c1 = at(x1), c2 = at(x2), best = at(*top);
    for (int i = 0; i < 12; ++i) {
      if (cost(c1) < cost(c2)) {
        b = x2;
        x2 = x1;
        c2 = std::move(c1);
        x1 = b - kGolden * (b - a);
        c1 = at(x1);
      } else {
        a = x1;
        x1 = x2;
        c1 = std::move(c2);
        x2 = a + kGolden * (b - a);
        c2 = at(x2);
      }
    }
    for (std::optional<Partial>* c : {&c1, &c2})
      if (cost(*c) < cost(best)) best = std::move(*c);
    return best;
  }

  // Exact size: one more row holding all the codes left (less the pole's, when it ends at a pole
  // row; else it ends with an empty cap), at the latitude on a grid that completes the table
  // with the least error.
  void closeWithRest(const Partial& p, std::vector<Partial>& out) const {
    const int64_t rest = (*exact_ - p.codes) / 2;
    if (rest < 2 || rest > 400 || pinnedLatitude(p)) return;
    const double base = p.rows.back().lat;
    std::optional<Partial> best;
    for (bool pole : {true, false}) {
      const uint32_t n = static_cast<uint32_t>(pole ? rest - 1 : rest);
      for (int i = 1; i <= 64; ++i) {
        const double lat = std::min(base + 2 * maxRad_ * i / 64, kHalfPi - 1e-9);
        const Row r{lat, n, std::fmod(p.rows.back().off + 0.5, 1.0)};
        if (!feasible(p, r)) continue;
        Partial c = child(p, r);
        if (pole) {
          const Row top{kHalfPi, 1, 0.0};
          if (!feasible(c, top)) continue;
          c = child(c, top);
        } else {
          if (kHalfPi - lat > maxRad_) continue;
          const double e = roundingCornerRad(r, lowerEdge(c, 0), kHalfPi);
          if (std::max(c.eseed, e) >= c.minGap - kEseedMargin) continue;
          c.eseed = std::max(c.eseed, e);
          c.error += 2 * evaluateCap(r, &gl_).sum.error;
          c.done = true;
          c.score = score(c);
        }
        if (!best || c.score < best->score) best = std::move(c);
      }
    }
    if (best) out.push_back(std::move(*best));
  }

  void expand(const Partial& p, std::vector<Partial>& out) const {
    const Row& t = p.rows.back();
    // Close: a pole row, or an empty cap when the last row is within R of the pole.
    if (const Row pole{kHalfPi, 1, 0.0}; feasible(p, pole)) out.push_back(child(p, pole));
    if (p.rows.size() > 1 && kHalfPi - t.lat <= maxRad_) {
      const double e = roundingCornerRad(t, lowerEdge(p, 0), kHalfPi);
      if (std::max(p.eseed, e) < p.minGap - kEseedMargin) {
        Partial c = p;
        c.eseed = std::max(p.eseed, e);
        c.error += 2 * evaluateCap(t, &gl_).sum.error;
        c.done = true;
        c.score = score(c);
        out.push_back(std::move(c));
      }
    }
    if (exact_) closeWithRest(p, out);
    // Stagger: same count, half a cell over.
    if (auto c = bestChild(p, t.n, std::fmod(t.off + 0.5, 1.0))) out.push_back(std::move(*c));
    // Transitions.
    std::vector<uint32_t> counts;
    auto add = [&](uint32_t n) {
      if (n >= 1 && n < t.n && std::find(counts.begin(), counts.end(), n) == counts.end())
        counts.push_back(n);
    };
    const double circumference = kTwoPi * std::cos(t.lat), side = std::sqrt(idealArea_);
    for (int i = 0; i < kSpacingCandidates; ++i) {
      const double sigma = 0.85 + 0.3 * i / (kSpacingCandidates - 1);
      add(static_cast<uint32_t>(std::lround(circumference / (sigma * side))));
    }
    const double nLo = circumference / (1.15 * side), nHi = circumference / (0.85 * side);
    for (uint32_t d = kMinSharedFactor; d < t.n; ++d)
      if (t.n % d == 0 && t.n - d >= nLo && t.n - d <= nHi) add(t.n - d);
    for (uint32_t n : counts) {
      std::optional<Partial> best;
      for (double off : {0.0, 0.5}) {
        if (off != 0 && std::gcd(t.n, n) == 1) continue;  // a rotation of the same strip
        std::optional<Partial> c = bestChild(p, n, off);
        if (c && (!best || c->score < best->score)) best = std::move(c);
      }
      if (best) out.push_back(std::move(*best));
    }
  }

  double maxRad_, lambda_, rate_ = 0, idealArea_ = 0;
  bool equatorRow_;
  std::optional<int64_t> exact_;
  GaussLegendre gl_{4};
};

// ---------------------------------------------------------------------------------------------
// The outer search (step 2) and the report

struct Candidate {
  double targetDeg = 0, lambda = 0;
  int64_t bestScoreCodes = 0;  // the beam's best completed table, any size
  std::optional<Half> fit;     // its largest completed table with <= 65536 codes
  TableFigures figures;        // of `fit`
  double scaledMeanDeg = 0;    // figures.meanDeg * sqrt(codes / 65536)
};

Candidate runCandidate(double targetDeg, double lambda, bool equatorRow, bool exact,
                       const GaussLegendre& gl) {
  Candidate c;
  c.targetDeg = targetDeg;
  c.lambda = lambda;
  std::vector<Partial> done =
      BeamSearch(targetDeg / kDegPerRad, lambda, equatorRow,
                 exact ? std::optional<int64_t>(kTargetCodes) : std::nullopt)
          .run();
  const Partial* best = nullptr;
  const Partial* fit = nullptr;
  for (const Partial& p : done) {
    if (!best || p.score < best->score) best = &p;
    if (p.codes <= kTargetCodes &&
        (!fit || p.codes > fit->codes || (p.codes == fit->codes && p.score < fit->score)))
      fit = &p;
  }
  if (best) c.bestScoreCodes = best->codes;
  if (fit) {
    c.fit = fit->rows;
    c.figures = evaluateTable(fit->rows, gl);
    c.scaledMeanDeg = c.figures.meanDeg * std::sqrt(double(c.figures.codes) / kTargetCodes);
  }
  return c;
}

// 2^22 spherical Fibonacci directions (Keinert et al. 2015's point set, z_i = 1 - (2i+1)/N),
// the same for every table: a quasi-random check of the integrated mean.
double sampledMeanDeg(const RingCode& c) {
  constexpr int kCount = 1 << 22;
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double sum = 0;
  for (int i = 0; i < kCount; ++i) {
    const double y = 1 - (2.0 * i + 1) / kCount, r = std::sqrt(1 - y * y);
    const double f = i * golden, lng = kTwoPi * (f - std::floor(f));
    const Vec3 v{r * std::cos(lng), y, r * std::sin(lng)};
    sum += povcodec::angleDeg(v, c.decodeTrig(c.encodeNearest(v)));
  }
  return sum / kCount;
}

void printFigures(const char* name, const TableFigures& f) {
  std::printf("  %-8s %6lld codes  max %.6f  mean %.6f  Eseed %.4f  min gap %.4f\n", name,
              static_cast<long long>(f.codes), f.maxDeg, f.meanDeg, f.eseedDeg, f.minGapDeg);
}

void printCpp(const Half& h) {
  std::printf("\n# C++ initialiser for tuned16.cpp: the north half, row 0 %s\n",
              hasEquatorRow(h) ? "on the equator" : "the first north of it");
  std::printf("constexpr std::array<NorthRow, %zu> kNorth = {{\n", h.size());
  for (const Row& r : h)
    std::printf("    {%.17g, %u, %s},\n", r.lat, r.n, r.off != 0 ? "true" : "false");
  std::printf("}};\n");
}

// The bounds of the header for N codes: the regular hexagon of area 4 pi / N (circumradius R,
// apothem sqrt(3)/2 R; the mean over 12 right triangles) and the disc of that area (mean 2/3 of
// its radius).
void printBounds(const GaussLegendre& gl) {
  const double area = 4 * kPi / kTargetCodes;
  const double R = std::sqrt(2 * area / (3 * std::sqrt(3.0)));
  const Integral piece = rightTriangle(std::sqrt(3.0) / 2 * R, R / 2, gl);
  std::printf("# bounds for any 2^16 codes: max %.6f (hexagonal covering); mean %.6f (discs),\n",
              R * kDegPerRad, 2.0 / 3 * std::sqrt(area / kPi) * kDegPerRad);
  std::printf("# %.6f for regular hexagons\n", piece.error / piece.area * kDegPerRad);
}

}  // namespace

int main(int argc, char** argv) {
  bool cpp = false, equatorRow = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cpp") == 0) {
      cpp = true;
    } else if (std::strcmp(argv[i], "--equator-row") == 0) {
      equatorRow = true;
    } else if (std::strcmp(argv[i], "--help") == 0) {
      std::printf(
          "usage: tune_ring_table [--cpp] > docs/tuned16.txt\n"
          "       tune_ring_table --equator-row [--cpp] > docs/tuned16-v1.txt   (the old table)\n");
      return 0;
    } else {
      std::fprintf(stderr, "tune_ring_table: unknown option %s (try --help)\n", argv[i]);
      return 2;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const GaussLegendre glSearch(4), glReport(12);

  const char* name = equatorRow ? "tuned16-v1" : "tuned16";
  std::printf("# %s: the 16-bit ring table of tuned16.h, found by tools/tune_ring_table.cpp\n",
              name);
  std::printf("# (whose header explains the search). Reproduce: tune_ring_table%s > docs/%s.txt\n",
              equatorRow ? " --equator-row" : "", name);
  std::printf(
      "# Angles in degrees. max: the farthest Voronoi vertex from its code (nearest encoder,\n");
  std::printf(
      "# trig decoder), the supremum of the error. mean: over uniform directions, the exact\n");
  std::printf(
      "# integral over the Voronoi cells (Gauss-Legendre in the polar angle about each code,\n");
  std::printf(
      "# 4 nodes in the search, 12 in the figures of the reference and chosen tables).\n\n");
  printBounds(glReport);
  std::printf("# reference tables, same evaluation\n");
  const TableFigures fs264 = evaluateRingCode(povcodec::fs264RingCode(), glReport);
  printFigures("fs264", fs264);
  printFigures("smith16", evaluateRingCode(povcodec::smith16RingCode(), glReport));
  const double meanLimit = std::floor(fs264.meanDeg * 1e4) / 1e4;  // FS264's, to 4 digits down
  std::printf("# mean limit %.4f (FS264's, rounded down)\n", meanLimit);

  std::printf("\n# candidates: beam search for target max R and price lambda (rad sr) per code\n");
  std::printf(
      "#   best: codes of the beam's best-score table; fit: its largest with <= 65536 codes\n");
  std::printf("#   (exactly 65536 in stage B), with its max and mean; scaled: that mean times\n");
  std::printf("#   sqrt(fit / 65536); ok: a fit with scaled <= the limit\n");
  std::printf("#   stage  R         lambda   best    fit     max       mean      scaled    ok\n");
  auto report = [&](const char* stage, const Candidate& c, bool ok) {
    if (c.fit)
      std::printf("    %-5s  %.6f  %.1e  %6lld  %6lld  %.6f  %.6f  %.6f  %s\n", stage, c.targetDeg,
                  c.lambda, static_cast<long long>(c.bestScoreCodes),
                  static_cast<long long>(c.figures.codes), c.figures.maxDeg, c.figures.meanDeg,
                  c.scaledMeanDeg, ok ? "yes" : "no");
    else
      std::printf("    %-5s  %.6f  %.1e  %6lld       -         -         -         -  no\n", stage,
                  c.targetDeg, c.lambda, static_cast<long long>(c.bestScoreCodes));
    std::fflush(stdout);
    std::fprintf(stderr, "  stage %s R %.6f lambda %.1e: %s (%.0f s)\n", stage, c.targetDeg,
                 c.lambda, ok ? "ok" : "no", seconds());
  };
  // Stage A (header, step 2).
  constexpr double kFewestCodesPrice = 13e-7;
  auto reachable = [&](double targetDeg) {
    const Candidate c = runCandidate(targetDeg, kFewestCodesPrice, equatorRow, false, glSearch);
    const bool ok = c.fit && c.scaledMeanDeg <= meanLimit;
    report("A", c, ok);
    return ok;
  };
  double lo = 0.4925, hi = 0.5200;
  if (!reachable(hi)) {
    std::fprintf(stderr, "tune_ring_table: no table at R = %.4f\n", hi);
    return 1;
  }
  for (int i = 0; i < 9; ++i) {
    const double mid = std::round((lo + hi) / 2 * 1e6) / 1e6;
    (reachable(mid) ? hi : lo) = mid;
  }
  // Stage B (step 3).
  std::optional<Half> table;
  for (double lambda : {6e-7, 8e-7, 10e-7, 13e-7}) {
    const Candidate c = runCandidate(hi, lambda, equatorRow, true, glSearch);
    const bool ok = c.fit && c.figures.meanDeg <= meanLimit;
    report("B", c, ok);
    if (ok && (!table || c.figures.meanDeg < evaluateTable(*table, glSearch).meanDeg))
      table = c.fit;
  }
  if (!table) {
    std::fprintf(stderr, "tune_ring_table: no table of exactly 65536 codes at R = %.6f\n", hi);
    return 1;
  }

  // The chosen table and its checks.
  const TableFigures figures = evaluateTable(*table, glReport);
  const RingCode code(fullTable(*table));
  const double exactTrig =
      code.exactMaxError(povcodec::RingEncoder::nearest, povcodec::RingDecoder::trig).maxDeg;
  const double exactF32 =
      code.exactMaxError(povcodec::RingEncoder::nearest, povcodec::RingDecoder::tableF32).maxDeg;
  std::printf("\n# chosen: the stage B table with the lowest mean (R = %.6f)\n", hi);
  printFigures(name, figures);
  std::printf("  against fs264: max %+.2f%%, mean %+.2f%%\n",
              100 * (figures.maxDeg / fs264.maxDeg - 1),
              100 * (figures.meanDeg / fs264.meanDeg - 1));
  std::printf("  %d rows (north half %zu with row 0 %s; pole rows %s), symmetric %s\n",
              code.rowCount(), table->size(),
              hasEquatorRow(*table) ? "on the equator" : "the first north of it",
              table->back().lat == kHalfPi ? "yes" : "no", code.symmetric() ? "yes" : "no");
  std::printf("  checks: cell areas sum to 4 pi within %.0e; the 4-node mean differs by %.0e;\n",
              std::fabs(figures.areaError) < 1e-14 ? 1e-14 : std::fabs(figures.areaError),
              std::fabs(evaluateTable(*table, glSearch).meanDeg - figures.meanDeg));
  std::printf("  RingCode::exactMaxError (nearest): trig decoder %.9f, float table %.9f;\n",
              exactTrig, exactF32);
  if (!hasEquatorRow(*table))
    std::printf("  no row on the equator: rows 0 and -0 at +-%.6f, lined up, strip max %.6f;\n",
                (*table)[0].lat * kDegPerRad,
                evaluateStrip(mirrored((*table)[0]), (*table)[0], nullptr).maxRad * kDegPerRad);
  std::printf("  mean over 2^22 spherical Fibonacci directions, encodeNearest: %.6f\n",
              sampledMeanDeg(code));

  std::printf("\n# the table, north half (the south mirrors it: row -k is row k at -lat)\n");
  std::printf(
      "#   row  lat(deg)    lat(rad, exact)         count  base   offset  gap(deg)  "
      "spacing   strip max\n");
  const int northRow = static_cast<int>(table->size()) - (hasEquatorRow(*table) ? 1 : 0);
  for (size_t k = 0; k < table->size(); ++k) {
    const Row& r = (*table)[k];
    // Row 0's gap: to its mirror image when there is no equator row.
    const double below = k ? (*table)[k - 1].lat : hasEquatorRow(*table) ? r.lat : -r.lat;
    const double gap = (r.lat - below) * kDegPerRad;
    const double spacing = r.lat == kHalfPi ? 0 : 360 * std::cos(r.lat) / r.n;
    const double stripMax =
        k < stripCount(*table) ? evaluateHalfStrip(*table, k, nullptr).maxRad * kDegPerRad : 0;
    std::printf("    %3zu  %10.6f  %-22.17g  %5u  %5u  %.1f     %.6f  %.6f  %.6f\n", k,
                r.lat * kDegPerRad, r.lat, r.n, code.latBase()[northRow + k], r.off, gap, spacing,
                stripMax);
  }
  if (cpp) printCpp(*table);
  std::fprintf(stderr, "tune_ring_table: %.0f s\n", seconds());
  return 0;
}
