// Ring codes, the exact geometry: the rounding encoder's worst case (cell corners), the Voronoi
// vertices of the nearest encoder's cells, and the exact worst case of every encoder/decoder
// pair from them (ring_code.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "povcodec/codecs/ring_code.h"
#include "ring_code_internal.h"

namespace povcodec {

using namespace ring_internal;

// ---------------------------------------------------------------------------------------------
// Exact worst cases (ring_code.h). Each candidate point v is scored against the codes it may
// belong to; a code counts when no code is closer to v than it (within 1e-14 in score, i.e.
// ~1e-12 rad), since v is then in the closure of its cell and the error there is a supremum.

namespace {

constexpr int kDecoders = 6;
constexpr std::array<RingDecoder, kDecoders> kAllDecoders = {
    RingDecoder::trig,     RingDecoder::tableF64, RingDecoder::tableF32,
    RingDecoder::tableI16, RingDecoder::tableI8,  RingDecoder::tableI8Renormalised};

struct WorstTracker {
  std::vector<RingDecoder> decoders;
  std::vector<RingWorstCase> worst;
  void add(const RingCode& ring, Vec3 v, uint32_t code) {
    for (size_t i = 0; i < decoders.size(); ++i) {
      const double e = angleRad(v, ring.decode(decoders[i], code));
      if (e > worst[i].maxDeg) worst[i] = {e, v, code};  // radians until finish()
    }
  }
  void finish() {
    for (auto& w : worst) w.maxDeg *= kDegPerRad;
  }
};

}  // namespace

double RingCode::computeRoundingMaxError() const {
  // The trig decoder's cells are rotations of one another within a row: one code per row.
  const int L = rowCount();
  double worst = 0;
  for (int r = 0; r < L; ++r) {
    const double lo = r == 0 ? -kHalfPi : (lat_[r - 1] + lat_[r]) / 2;
    const double hi = r == L - 1 ? kHalfPi : (lat_[r] + lat_[r + 1]) / 2;
    const Vec3 p = centreOf(r, 0);
    if (cosLat_[r] == 0) {
      worst = std::max(worst, kHalfPi - std::fabs(lat_[r] > 0 ? lo : hi));
      continue;
    }
    const double lng = (offset_[r] / count_[r] - 0.5) * kTwoPi, h = kPi / count_[r];
    for (double phi : {lo, hi})
      for (double l : {lng - h, lng + h})
        worst = std::max(worst, angleRad(latLngDirection(phi, l), p));
  }
  return worst;
}

void RingCode::forEachVoronoiVertex(
    const std::function<void(Vec3 vertex, uint32_t code)>& visit) const {
  const int L = rowCount();
  const auto lat = latitude();
  const auto count = lngCount();
  const auto base = latBase();
  auto offset = [&](int r) { return lngOffset().empty() ? 0.0 : lngOffset()[r]; };
  // The sites: the nearest encoder's definition (ring_code.h) scores the trig centres. Only
  // rows r - 1 .. r + 1 are held (window[q - r + 1]), so memory stays a few rows' worth at any
  // code count (fs24: 2^24 codes).
  std::array<std::vector<Vec3>, 3> window;
  auto fill = [&](std::vector<Vec3>& sites, int q) {
    sites.clear();
    if (q < 0 || q >= L) return;
    for (uint32_t j = 0; j < count[q]; ++j) sites.push_back(decodeTrig(base[q] + j));
  };
  fill(window[1], 0);
  fill(window[2], 1);
  int windowRow = 0;
  auto centre = [&](int q, uint32_t j) { return window[q - windowRow + 1][j]; };
  const double limitCos = std::cos(2 * roundingMaxErrorRad() + 1e-9);
  const double vertexCos = std::cos(roundingMaxErrorRad() + 1e-9);

  // A circumcentre is a vertex of the cells of those of its codes that no code beats (ties
  // within 1e-14 in score count as equal, for co-circular codes); otherwise of none.
  auto vertex = [&](Vec3 v, std::array<uint32_t, 3> triple, std::array<Vec3, 3> sites) {
    const uint32_t nearest = encodeNearest(v);
    const double best = score(v, decodeTrig(nearest));
    for (size_t i = 0; i < 3; ++i)
      if (triple[i] == nearest || score(v, sites[i]) >= best - 1e-14) visit(v, triple[i]);
  };
  for (int r = 0; r < L; ++r) {
    if (r > 0) {
      std::rotate(window.begin(), window.begin() + 1, window.end());
      fill(window[2], r + 1);
      windowRow = r;
    }
    const uint32_t n = count[r];
    if (n < 2) continue;
    for (int q : {r - 1, r + 1}) {
      if (q < 0 || q >= L) continue;
      const int64_t nq = count[q];
      for (uint32_t j = 0; j < n; ++j) {
        const uint32_t jb = (j + 1) % n;
        const Vec3 a = centre(r, j), b = centre(r, jb);
        auto apex = [&](uint32_t k) {
          const Vec3 c = centre(q, k);
          const Vec3 nrm = cross(b - a, c - a);
          const double len = length(nrm);
          if (len == 0) return;
          Vec3 v = (1.0 / len) * nrm;
          if (dot(v, a) < 0) v = -1.0 * v;
          // A Voronoi vertex is at most Eseed from its codes (ring_code.h): most triples are
          // farther apart than that, and cost no search.
          if (dot(v, a) < vertexCos) return;
          vertex(v, {base[r] + j, base[r] + jb, base[q] + k}, {a, b, c});
        };
        // Row q's codes by longitude distance from a, both ways, until beyond 2 Eseed.
        const double lngA = ((j + offset(r)) / n - 0.5) * 2 * kPi;
        const int64_t k0 =
            static_cast<int64_t>(std::floor(nq * (lngA / (2 * kPi) + 0.5) - offset(q) + 0.5));
        auto wrapped = [&](int64_t k) { return static_cast<uint32_t>(((k % nq) + nq) % nq); };
        for (int64_t s = 0; s < nq; ++s) {
          const uint32_t k = wrapped(k0 + s);
          if (s >= 2 && dot(a, centre(q, k)) < limitCos) break;
          apex(k);
        }
        for (int64_t s = 1; s < nq; ++s) {
          const uint32_t k = wrapped(k0 - s);
          if (s >= 2 && dot(a, centre(q, k)) < limitCos) break;
          apex(k);
        }
      }
    }
  }
  // A ring whose end row holds several codes has a vertex on the pole itself: the pole's score
  // is -sin(lat) (south) or sin(lat) (north), highest for every code of the end row alike.
  for (int r : {0, L - 1}) {
    if (count[r] < 2) continue;
    const Vec3 pole{0, lat[r] > 0 ? 1.0 : -1.0, 0};
    const uint32_t nearest = encodeNearest(pole);
    const double best = score(pole, decodeTrig(nearest));
    for (uint32_t j = 0; j < count[r]; ++j)
      if (score(pole, decodeTrig(base[r] + j)) >= best - 1e-14) visit(pole, base[r] + j);
  }
}

RingWorstCase RingCode::exactMaxError(RingEncoder e, RingDecoder dec) const {
  const bool nearest = e != RingEncoder::rounding;
  const size_t slot = (nearest ? kDecoders : 0) + static_cast<size_t>(dec);
  std::lock_guard<std::mutex> lock(worstMutex_);
  if (worstCache_[slot]) return *worstCache_[slot];

  // Up to 2^16 codes every decoder in one pass (its tables are small); beyond, just `dec`.
  WorstTracker track;
  if (codeCount_ <= (1u << 16))
    track.decoders.assign(kAllDecoders.begin(), kAllDecoders.end());
  else
    track.decoders = {dec};
  track.worst.assign(track.decoders.size(), RingWorstCase{});
  const int L = rowCount();

  if (!nearest) {
    // Rounding: a cell is the rectangle [lo, hi] x [lng - pi/n, lng + pi/n]; along its edges
    // the distance to any point is largest at an end (ring_code.h), so at a corner. A pole cell
    // is a cap: its farthest point from p is on the rim opposite p, colat(rim) + colat(p) away.
    for (int r = 0; r < L; ++r) {
      const double lo = r == 0 ? -kHalfPi : (lat_[r - 1] + lat_[r]) / 2;
      const double hi = r == L - 1 ? kHalfPi : (lat_[r] + lat_[r + 1]) / 2;
      const uint32_t n = count_[r];
      for (uint32_t j = 0; j < n; ++j) {
        const uint32_t code = base_[r] + j;
        if (cosLat_[r] == 0) {
          const double rim = lat_[r] > 0 ? lo : hi;
          for (size_t i = 0; i < track.decoders.size(); ++i) {
            const Vec3 p = decode(track.decoders[i], code);
            const Vec3 pole{0, sinLat_[r], 0};
            const double err = (kHalfPi - std::fabs(rim)) + angleRad(p, pole);
            const double lngP = (p.x == 0 && p.z == 0) ? 0.0 : std::atan2(p.z, p.x);
            if (err > track.worst[i].maxDeg)
              track.worst[i] = {err, latLngDirection(rim, lngP + kPi), code};
          }
          continue;
        }
        const double lng = ((j + offset_[r]) / n - 0.5) * kTwoPi, h = kPi / n;
        for (double phi : {lo, hi})
          for (double l : {lng - h, lng + h}) track.add(*this, latLngDirection(phi, l), code);
      }
    }
  } else {
    forEachVoronoiVertex([&](Vec3 v, uint32_t k) { track.add(*this, v, k); });
  }
  track.finish();
  for (size_t i = 0; i < track.decoders.size(); ++i)
    worstCache_[(nearest ? kDecoders : 0) + static_cast<size_t>(track.decoders[i])] =
        track.worst[i];
  return *worstCache_[slot];
}

}  // namespace povcodec
