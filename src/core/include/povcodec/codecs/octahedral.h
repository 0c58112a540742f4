// Octahedral directions (Cigolle, Donow, Evangelakos, Mara, McGuire, Meyer, "A Survey of
// Efficient Representations for Independent Unit Vectors", JCGT 3(2), 2014, section 3.2 and
// listings 1 to 6).
//
// Map: project d onto the octahedron |x| + |y| + |z| = 1 and look at it along the pole. With
// povcodec's Y pole the paper's (x, y, z) is our (x, z, y):
//   p = (x, z) / (|x| + |y| + |z|)                                    upper hemisphere, y > 0
//   p = ((1 - |p.z|) * signNotZero(p.x), (1 - |p.x|) * signNotZero(p.y))   y <= 0: fold the
//       lower half over the diagonals, so the whole sphere fills the square [-1, 1]^2
// with signNotZero(a) = a >= 0 ? +1 : -1 (so -0.0 counts as positive, as in the paper).
// Inverse: v = (p.x, 1 - |p.x| - |p.y|, p.y), unfolded the same way when v.y < 0, normalised.
// A code's point is on the grid, so its decode does the inverse in integers up to the length
// (octahedralGridDirection): the same direction, with fewer roundings.
//
// Quantisation, the paper's snorm convention with B bits per axis: M = 2^(B-1) - 1 levels on each
// side of 0, so 2^B - 1 levels per axis (255 for B = 8; the bit pattern -2^(B-1) is never
// used). Axis value a in [-1, 1] becomes the integer k = round(a * M) in [-M, M]; the code is
//   code = (k_x + M) * (2M + 1) + (k_z + M),       in [0, (2M + 1)^2)
// (a mixed-radix index, so every code below codeCount() is a valid direction).
//  - rtn: k = round half up of a * M (floor(a * M + 0.5); ties are a measure-zero set).
//  - precise: the paper's listing 6: try the four codes floor/ceil(a * M) on each axis and keep
//    the one whose decoded direction is nearest d (largest cosine). Never worse than rtn, which is
//    one of the four.
//
// Valid range: any finite non-zero vector (the projection is scale-free; vectors whose
// |x|+|y|+|z| would overflow or underflow are normalised first). Failure points, handled:
//  - NaN, infinite or zero input: invalidInputCode(), the code of +X (like legacy's code 0).
//  - exact -Y: p = (0, 0) folds to (1, 1), a corner; the four corners all decode to -Y.
//  - the equator (y = 0) and the fold: both formulas agree there, so no seam in the code.
//  - codes >= codeCount() decode as invalidInputCode() does (+X).
// Error bound (rtn): exact, from the cell geometry: on each of the eight triangles of the square
// the map is projective, so a cell's image is a spherical polygon with great-circle edges and its
// farthest point from the decoded centre is a vertex (a cell corner or where a cell edge crosses
// u = 0, v = 0 or |u| + |v| = 1). octahedralRoundedMaxErrorDeg() visits every cell.
//
// The map scheme oct24 (format/photon_map.h, bytes 17-19 of a photon record): 12 bits per axis
// with the rounding encoder, oct12-rtn. M = 2047, 4095 levels per axis, codes
// 0 .. 4095^2 - 1 = 16769024 (99.95% of the 24-bit space; codes above decode as +X). Its decode
// is the inverse above and one square root, no table, and its worst case is exact (0.05938 deg,
// against FS264's 0.569): README "bench" has the measured choice against the precise encoder
// and the FS ring code at 24 bits.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

#include "povcodec/codec.h"

namespace povcodec {

enum class OctahedralEncode { rtn, precise };

// A point of the square [-1, 1]^2.
struct OctPoint {
  double u = 0, v = 0;
};

// Exact largest angular error of the rtn encoder with bitsPerAxis bits per axis, in degrees
// (every cell's vertices; about 4^bitsPerAxis / 4 cells, 0.1 s for 12 bits).
double octahedralRoundedMaxErrorDeg(int bitsPerAxis);

// The same per latitude strip: strips of 180 / `strips` degrees from the south pole, each the
// largest error over the cells that reach into it (a cell's latitudes taken from the vertices
// above and its centre; its great-circle edges can bulge beyond them by a few 1e-7 degrees at 12
// bits). Same cost as octahedralRoundedMaxErrorDeg; the largest entry equals it.
std::vector<double> octahedralRoundedMaxErrorByLatitude(int bitsPerAxis, int strips);

namespace octahedral_detail {
// (1 - |b|) * signNotZero(a), without a branch: a + 0.0 turns -0.0 into +0.0.
inline double folded(double a, double b) {
  return std::copysign(1.0 - std::fabs(b), a + 0.0);
}
// when ? a : b, bit for bit and without a branch (the hemisphere is a coin toss: a branch
// would mispredict half the time).
inline double select(bool when, double a, double b) {
  const uint64_t m = -uint64_t(when);
  return std::bit_cast<double>((std::bit_cast<uint64_t>(a) & m) |
                               (std::bit_cast<uint64_t>(b) & ~m));
}
}  // namespace octahedral_detail

// The projection of d with s = |x| + |y| + |z| already known to be safe to invert.
inline OctPoint octahedralProjectScaled(Vec3 d, double s) {
  const double inv = 1.0 / s;
  const double u = d.x * inv, v = d.z * inv;
  const bool upper = d.y > 0;
  return {octahedral_detail::select(upper, u, octahedral_detail::folded(u, v)),
          octahedral_detail::select(upper, v, octahedral_detail::folded(v, u))};
}

// The square point of d; d finite and non-zero.
inline OctPoint octahedralProject(Vec3 d) {
  double s = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  if (!(s > 1e-300 && s < 1e300)) {  // 1/s would overflow, or s did
    d = normalized(d);
    s = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  }
  return octahedralProjectScaled(d, s);
}

// The unit direction of a square point (the map's inverse; any point of [-1, 1]^2).
inline Vec3 octahedralUnproject(OctPoint p) {
  const double y = 1.0 - std::fabs(p.u) - std::fabs(p.v);
  const bool lower = y < 0;
  const double x = octahedral_detail::select(lower, octahedral_detail::folded(p.u, p.v), p.u);
  const double z = octahedral_detail::select(lower, octahedral_detail::folded(p.v, p.u), p.v);
  const double inv = 1.0 / std::sqrt(x * x + y * y + z * z);
  return {x * inv, y * inv, z * inv};
}

// The unit direction of the grid point (a / m, b / m), a and b integers in [-m, m], m <= 46340
// (the unfolded vector has |x| + |y| + |z| = m, so its squared length is at most m^2, which
// then fits an int32; the codecs' 12 bits give m = 2047):
// octahedralUnproject of that point, computed so that only the length is rounded. Unfolded, the
// point's vector is (a, m - |a| - |b|, b) / m, every coordinate an integer over m, so the sum of
// squares is exact as an integer; one square root and one division give the reciprocal length,
// and each coordinate is one product. A decoder that has to give these vectors bit for bit
// (POV-Ray's, built with -ffast-math) has no floating-point sum or difference it could reorder.
inline Vec3 octahedralGridDirection(int32_t a, int32_t b, int32_t m) {
  const int32_t y = m - std::abs(a) - std::abs(b);
  // The fold of the lower half, signNotZero as in octahedral_detail::folded.
  const int32_t x = y < 0 ? (a >= 0 ? m - std::abs(b) : std::abs(b) - m) : a;
  const int32_t z = y < 0 ? (b >= 0 ? m - std::abs(a) : std::abs(a) - m) : b;
  const double inv = 1.0 / std::sqrt(double(x * x + y * y + z * z));
  return {x * inv, y * inv, z * inv};
}

class OctahedralCodec final : public CodecBase<OctahedralCodec> {
 public:
  // bitsPerAxis 2 .. 12 (codes below 2^24).
  OctahedralCodec(int bitsPerAxis, OctahedralEncode how);

  std::string name() const override;
  std::string summary() const override;
  int bits() const override { return 2 * bitsPerAxis_; }
  int bitsPerAxis() const { return bitsPerAxis_; }
  uint64_t codeCount() const override { return uint64_t(levels_) * uint64_t(levels_); }
  uint32_t invalidInputCode() const override { return invalidCode_; }
  ErrorBound maxError() const override;

  uint32_t encodeOne(Vec3 d) const {
    double s = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
    if (!(s > 1e-300 && s < 1e300)) [[unlikely]] {  // NaN, infinite, zero or extreme
      if (!isEncodable(d)) return invalidCode_;
      d = normalized(d);
      s = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
    }
    const OctPoint p = octahedralProjectScaled(d, s);
    return how_ == OctahedralEncode::rtn ? encodeRounded(p) : encodePrecise(d, p);
  }
  Vec3 decodeOne(uint32_t code) const {
    if (code >= codeCount()) code = invalidCode_;
    // code / levels_ by multiplication: exact for every code below 2^24 (see the constructor).
    const uint32_t i = uint32_t((uint64_t(code) * divMagic_) >> 40), j = code - i * levels_;
    return octahedralGridDirection(int32_t(i) - mInt_, int32_t(j) - mInt_, mInt_);
  }

 private:
  uint32_t encodeRounded(OctPoint p) const {
    // a * M + M + 0.5 lies in [0.5, 2M + 0.5]: truncation is floor, so this rounds half up.
    const uint32_t i = uint32_t(p.u * m_ + (m_ + 0.5));
    const uint32_t j = uint32_t(p.v * m_ + (m_ + 0.5));
    return i * levels_ + j;
  }
  uint32_t encodePrecise(Vec3 d, OctPoint p) const;

  int bitsPerAxis_;
  OctahedralEncode how_;
  uint32_t levels_;  // 2M + 1
  double m_;         // M = 2^(bits-1) - 1
  int32_t mInt_;     // the same M, for octahedralGridDirection
  uint32_t invalidCode_;
  uint64_t divMagic_;  // ceil(2^40 / levels_)
  mutable std::once_flag boundOnce_;
  mutable double roundedBoundDeg_ = 0;
};

// oct24, the map scheme (see the header comment): oct12-rtn under a fixed name, for renderers.
inline constexpr int kOct24BitsPerAxis = 12;
inline constexpr uint32_t kOct24CodeCount = 4095u * 4095u;
// +X, what NaN, infinite and zero input encode to: u = 1, v = 0 (the fold side, y = 0 is not
// y > 0), so i = 4094, j = 2047.
inline constexpr uint32_t kOct24InvalidInputCode = 4094u * 4095u + 2047u;
// The codec, built on first use (the registry's oct12-rtn is an equal object).
const OctahedralCodec& oct24Codec();
inline uint32_t oct24Encode(Vec3 d) {
  return oct24Codec().encodeOne(d);
}
inline Vec3 oct24Decode(uint32_t code) {
  return oct24Codec().decodeOne(code);
}

}  // namespace povcodec
