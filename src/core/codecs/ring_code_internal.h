// What the ring_code*.cpp files share and nothing else needs: small helpers and the lazily built
// decode tables. Private to the codec library (not installed).
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

#include "ring_code_private.h"

namespace povcodec {
namespace ring_internal {

constexpr double kTwoPi = 2 * kPi;
constexpr double kHalfPi = kPi / 2;

// Angle between two directions, radians, accurate for tiny angles (see angleDeg in vec3.h).
inline double angleRad(Vec3 a, Vec3 b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

inline Vec3 latLngDirection(double lat, double lng) {
  const double c = std::cos(lat);
  return {c * std::cos(lng), std::sin(lat), c * std::sin(lng)};
}

// j mod n; the encoders only ever pass -1 .. n+1, which takes no division.
inline uint32_t wrap(int64_t j, uint32_t n) {
  const int64_t nn = n;
  if (j < 0) j += nn;
  if (j >= nn) j -= nn;
  if (j < 0 || j >= nn) j = ((j % nn) + nn) % nn;
  return static_cast<uint32_t>(j);
}

// cos(x): Taylor to x^14 for |x| <= 1.1 (error < 3e-13), libm beyond (rows of < 6 codes).
inline double cosNear(double x) {
  const double x2 = x * x;
  if (x2 > 1.21) return std::cos(x);
  return 1 + x2 * (-1.0 / 2 +
                   x2 * (1.0 / 24 +
                         x2 * (-1.0 / 720 +
                               x2 * (1.0 / 40320 +
                                     x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600 +
                                                                  x2 * (-1.0 / 87178291200.0)))))));
}

// floor for |t| < 2^62, without a libm call (baseline x86-64 has no SSE4.1 roundsd).
inline int64_t floorToInt(double t) {
  const int64_t i = static_cast<int64_t>(t);
  return i - (t < static_cast<double>(i));
}

}  // namespace ring_internal

// Decode tables for the stored hemisphere (rows >= northRow_; the whole sphere when the table is
// not symmetric). Each is built on first use.

template <class T>
struct RingCode::Hemisphere {
  std::atomic<const T*> ready{nullptr};  // data.data() once built (std::call_once costs a
  std::mutex building;                   // thread-local set-up on every call in libstdc++)
  std::vector<T> data;                   // 3 per stored code
};

struct RingCode::HemisphereTables {
  Hemisphere<double> f64;
  Hemisphere<float> f32;
  Hemisphere<int16_t> i16;
  Hemisphere<int8_t> i8;
};

}  // namespace povcodec
