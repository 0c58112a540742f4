// Spherical Fibonacci directions (Keinert, Innmann, Sanger, Stamminger, "Spherical Fibonacci
// Mapping", ACM TOG 34(6), 2015: equation 2 for the points, algorithm 1 / listing 1 for the
// inverse).
//
// Points, i = 0 .. n-1, golden ratio PHI = (1 + sqrt 5) / 2, with povcodec's Y pole (the
// paper's z is our y, its (x, y) our (x, z)):
//   phi_i = 2 pi * frac(i * (PHI - 1))            longitude, from +X toward +Z
//   y_i   = 1 - (2i + 1) / n                       so i = 0 is next to +Y, n-1 next to -Y
//   d_i   = (cos phi_i * s_i, y_i, sin phi_i * s_i),   s_i = sqrt(1 - y_i^2)
// Inverse (encode): the paper's lattice trick. Pick the Fibonacci level k from the latitude,
//   k = max(2, floor(log(n pi sqrt5 (1 - y^2)) / log(PHI^2))),   F0 = Fib(k), F1 = Fib(k+1)
// whose index steps F0 and F1 span the local lattice in (phi, y): B = [[dphi(F0), dphi(F1)],
// [-2 F0 / n, -2 F1 / n]]; the cell corner c = floor(B^-1 (phi, y - y_0)); the four lattice points
// c + {0,1}^2 give four indices (from their y alone, reflected at the poles); the nearest of
// the four in 3-D distance is the code.
//
// Precision (why the naive form gives wrong points): frac(i * (PHI - 1)) in single precision
// has i * 0.618 ~ 40503 for n = 65536, where a float keeps 2^-8 of fraction: longitude errors
// up to 0.7 degrees, points up to 0.8 degrees off, as much as the point spacing: 7.6% of the
// float "points" lie nearer another point than their own.
// Here everything is double, frac() is the paper's madfrac, fma(a, b, -floor(a * b)) (the
// product kept exact before the subtraction), and near the poles s_i is computed from exact
// integers, sqrt((2i + 1)(2n - 2i - 1)) / n, not from 1 - y^2 (which cancels); the latitude
// term of k uses x^2 + z^2 rather than 1 - y^2 for the same reason. tests/unit/stability_test.cpp
// shows the float form failing and this one agreeing with a long-double reference.
//
// Valid range: any finite non-zero vector (normalised first). Failure points, handled:
//  - NaN, infinite or zero input: invalidInputCode(), the code nearest +X.
//  - the poles (y = +-1, longitude undefined): k = 2 there and the four candidates are the
//    first / last points; atan2(+-0, x) is +-0 or +-pi, both fine.
//  - codes >= n decode as code % n (the low 16 bits for n = 65536).
// Error bound: exact: the largest Voronoi-cell radius over all n points
// (sphericalFibonacciCoveringRadiusDeg). It holds because the encoder returns the nearest point;
// fibonacci_test checks that against brute force. For n = 65536 it is 0.6106 degrees, at the
// corners of the cells next to the poles (points 1, 2, 4 and their mirrors); all other cells
// are below 0.575, so uniform samples seldom see the maximum.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "povcodec/codec.h"

namespace povcodec {

inline constexpr double kGoldenRatio = 1.61803398874989484820;

// Point i of n (the decode formula above), in double with the stable forms.
Vec3 sphericalFibonacciPoint(uint32_t i, uint32_t n);
// Largest distance from any direction to its nearest of the n points (the largest Voronoi cell's
// circumradius), in degrees. Exact up to rounding: each cell is clipped out of its neighbours'
// bisectors in the gnomonic projection at its point, where those bisectors are straight lines.
// About n * 2300 dot products (0.2 s for n = 65536).
double sphericalFibonacciCoveringRadiusDeg(uint32_t n);
// The corners of point i's Voronoi cell (the directions farthest from any point: where the
// encoder has to choose between three), by the same clipping.
std::vector<Vec3> sphericalFibonacciCellVertices(uint32_t i, uint32_t n);

enum class FibonacciDecode { formula, table };

class SphericalFibonacciCodec final : public CodecBase<SphericalFibonacciCodec> {
 public:
  SphericalFibonacciCodec(uint32_t n, FibonacciDecode how);

  std::string name() const override;
  std::string summary() const override;
  int bits() const override;
  uint64_t codeCount() const override { return n_; }
  uint32_t invalidInputCode() const override { return invalidCode_; }
  ErrorBound maxError() const override;

  uint32_t encodeOne(Vec3 d) const;
  Vec3 decodeOne(uint32_t code) const {
    code %= n_;
    if (how_ == FibonacciDecode::formula) return sphericalFibonacciPoint(code, n_);
    return points()[code];
  }

 private:
  // The inverse mapping's lattice at level k: B and B^-1 depend only on k and n, so they are
  // made once here instead of once per direction (the paper's formulas, same results).
  struct Level {
    double b10 = 0, b11 = 0;                    // second row of B: -2 Fib(k) / n, -2 Fib(k+1) / n
    double i00 = 0, i01 = 0, i10 = 0, i11 = 0;  // B^-1
  };
  static constexpr int kMaxLevel = 40;  // Fib(41) > 2^32: beyond any n

  uint32_t index(Vec3 unit) const;

  uint32_t n_;
  FibonacciDecode how_;
  std::array<Level, kMaxLevel + 1> levels_;
  uint32_t invalidCode_;
  // Table variant: the formula's points, 1.5 MiB for n = 65536, for decode and for the
  // encoder's four candidates. Built on first use, so that commands which never use this codec
  // (convert, info) do not pay for it.
  const Vec3* points() const {
    const Vec3* t = points_.load(std::memory_order_acquire);
    return t ? t : buildPoints();
  }
  const Vec3* buildPoints() const;
  mutable std::once_flag tableOnce_;
  mutable std::vector<Vec3> table_;
  mutable std::atomic<const Vec3*> points_{nullptr};
  mutable std::once_flag boundOnce_;
  mutable double boundDeg_ = 0;
};

}  // namespace povcodec
