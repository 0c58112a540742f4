#include "povcodec/codecs/octahedral.h"

#include <algorithm>
#include <array>
#include <map>
#include <mutex>
#include <stdexcept>

namespace povcodec {

namespace {

double chord2(Vec3 a, Vec3 b) {
  const Vec3 d = a - b;
  return dot(d, d);
}

}  // namespace

namespace {

// Calls visit(centre, points, n) for every rounding cell with k_u, k_v >= 0 (the map, the grid
// and the rounding are symmetric under u -> -u and v -> -v, so those cells, the ones on the
// axes included, whole, cover every case): its decoded centre and the n square points whose
// images bound its error (octahedral.h: corners, and where the edges cross the map's pieces).
template <class Visit>
void visitRoundedCells(int bitsPerAxis, Visit visit) {
  const int m = (1 << (bitsPerAxis - 1)) - 1;
  const double invM = 1.0 / m;
  std::array<OctPoint, 32> pts;
  for (int ku = 0; ku <= m; ++ku) {
    const double u0 = std::max(-1.0, (ku - 0.5) * invM), u1 = std::min(1.0, (ku + 0.5) * invM);
    for (int kv = 0; kv <= m; ++kv) {
      const double v0 = std::max(-1.0, (kv - 0.5) * invM), v1 = std::min(1.0, (kv + 0.5) * invM);
      const Vec3 centre = octahedralGridDirection(ku, kv, m);
      size_t n = 0;
      pts[n++] = {u0, v0}, pts[n++] = {u0, v1}, pts[n++] = {u1, v0}, pts[n++] = {u1, v1};
      // Where the cell's edges cross the lines between the map's projective pieces.
      auto inU = [&](double u) { return u >= u0 && u <= u1; };
      auto inV = [&](double v) { return v >= v0 && v <= v1; };
      if (inU(0)) pts[n++] = {0, v0}, pts[n++] = {0, v1};
      if (inV(0)) pts[n++] = {u0, 0}, pts[n++] = {u1, 0};
      for (double su : {-1.0, 1.0})
        for (double sv : {-1.0, 1.0}) {
          // su * u + sv * v = 1
          for (double u : {u0, u1}) {
            const double v = (1 - su * u) * sv;
            if (inV(v)) pts[n++] = {u, v};
          }
          for (double v : {v0, v1}) {
            const double u = (1 - sv * v) * su;
            if (inU(u)) pts[n++] = {u, v};
          }
        }
      // Where the lines meet each other inside the cell.
      for (OctPoint q :
           {OctPoint{0, 0}, OctPoint{0, 1}, OctPoint{1, 0}, OctPoint{0, -1}, OctPoint{-1, 0}})
        if (inU(q.u) && inV(q.v)) pts[n++] = q;
      visit(centre, pts.data(), n);
    }
  }
}

double chordToDeg(double chord2) {
  return 2 * std::asin(std::sqrt(chord2) / 2) * kDegPerRad;
}

}  // namespace

double octahedralRoundedMaxErrorDeg(int bitsPerAxis) {
  // Remembered per size: the rtn and precise codecs of one size share it.
  static std::mutex mutex;
  static std::map<int, double> known;
  std::lock_guard lock(mutex);
  if (auto it = known.find(bitsPerAxis); it != known.end()) return it->second;
  double worst = 0;  // squared chord
  visitRoundedCells(bitsPerAxis, [&](Vec3 centre, const OctPoint* pts, size_t n) {
    for (size_t i = 0; i < n; ++i)
      worst = std::max(worst, chord2(centre, octahedralUnproject(pts[i])));
  });
  return known[bitsPerAxis] = chordToDeg(worst);
}

std::vector<double> octahedralRoundedMaxErrorByLatitude(int bitsPerAxis, int strips) {
  std::vector<double> worst(strips, 0);  // squared chords
  const double perDeg = strips / 180.0;
  auto stripOf = [&](Vec3 p) {
    const double lat = std::atan2(p.y, std::hypot(p.x, p.z)) * kDegPerRad;
    return std::clamp(static_cast<int>((lat + 90) * perDeg), 0, strips - 1);
  };
  visitRoundedCells(bitsPerAxis, [&](Vec3 centre, const OctPoint* pts, size_t n) {
    double cell = 0;
    int lo = stripOf(centre), hi = lo;
    for (size_t i = 0; i < n; ++i) {
      const Vec3 p = octahedralUnproject(pts[i]);
      cell = std::max(cell, chord2(centre, p));
      const int s = stripOf(p);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
    for (int s = lo; s <= hi; ++s) worst[s] = std::max(worst[s], cell);
  });
  for (double& w : worst) w = chordToDeg(w);
  return worst;
}

const OctahedralCodec& oct24Codec() {
  static const OctahedralCodec codec(kOct24BitsPerAxis, OctahedralEncode::rtn);
  return codec;
}

OctahedralCodec::OctahedralCodec(int bitsPerAxis, OctahedralEncode how)
    : bitsPerAxis_(bitsPerAxis), how_(how) {
  if (bitsPerAxis < 2 || bitsPerAxis > 12)
    throw std::invalid_argument("octahedral: bits per axis must be 2..12");
  const uint32_t m = (1u << (bitsPerAxis - 1)) - 1;
  levels_ = 2 * m + 1;
  m_ = m;
  mInt_ = int32_t(m);
  // floor(code * magic / 2^40) = floor(code / L) for code < 2^24: magic = 2^40 / L + e, e < 1,
  // adds less than 2^24 / 2^40 = 2^-16 to code / L, whose fraction is at most 1 - 1/L and
  // 1/L >= 1/8191 > 2^-16.
  divMagic_ = ((uint64_t(1) << 40) + levels_ - 1) / levels_;
  invalidCode_ = encodeRounded(octahedralProject({1, 0, 0}));
}

uint32_t OctahedralCodec::encodePrecise(Vec3 d, OctPoint p) const {
  // floor(a * M) + M: a * M + M lies in [0, 2M], so truncation is floor.
  const uint32_t i0 = uint32_t(p.u * m_ + m_), j0 = uint32_t(p.v * m_ + m_);
  const uint32_t last = levels_ - 1;
  uint32_t best = 0;
  double bestCos = -2;
  // d need not be unit length: cosines times |d| rank the same (encodeOne scaled it safely).
  for (uint32_t i = i0; i <= std::min(i0 + 1, last); ++i)
    for (uint32_t j = j0; j <= std::min(j0 + 1, last); ++j) {
      const Vec3 e = octahedralGridDirection(int32_t(i) - mInt_, int32_t(j) - mInt_, mInt_);
      const double c = dot(e, d);
      if (c > bestCos) bestCos = c, best = i * levels_ + j;
    }
  return best;
}

std::string OctahedralCodec::name() const {
  return "oct" + std::to_string(bitsPerAxis_) +
         (how_ == OctahedralEncode::rtn ? "-rtn" : "-precise");
}

std::string OctahedralCodec::summary() const {
  return "octahedral " + std::to_string(bitsPerAxis_) + ":" + std::to_string(bitsPerAxis_) +
         " snorm, " +
         (how_ == OctahedralEncode::rtn ? "rounded" : "best of the 4 floor/ceil codes") +
         " (Cigolle et al., JCGT 2014)";
}

ErrorBound OctahedralCodec::maxError() const {
  std::call_once(boundOnce_,
                 [&] { roundedBoundDeg_ = octahedralRoundedMaxErrorDeg(bitsPerAxis_); });
  if (how_ == OctahedralEncode::rtn)
    return {roundedBoundDeg_, true, "farthest vertex of every cell from its decoded centre"};
  return {roundedBoundDeg_, false,
          "the rounding encoder's exact bound (it is one of the four candidates); the true "
          "maximum is lower"};
}

}  // namespace povcodec
