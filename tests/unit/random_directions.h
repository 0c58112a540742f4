// Directions for the ring-code tests (fs264, ring_code, tuned16): one deterministic generator,
// so that a seed names the same directions on every platform and in every test file, and the
// latitude/longitude direction they all build cell edges and corners from.
#pragma once

#include <cmath>
#include <cstdint>

#include "povcodec/vec3.h"

namespace povcodec::test {

// A small deterministic generator (the same numbers on every platform, unlike <random>'s
// distributions): a 64-bit LCG step and a murmur-style mix of its state.
struct Rng {
  uint64_t s;
  explicit Rng(uint64_t seed) : s(seed) {}
  uint64_t next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    uint64_t z = s;
    z = (z ^ (z >> 33)) * 0xff51afd7ed558ccdULL;
    return z ^ (z >> 33);
  }
  double unit() { return (next() >> 11) * 0x1p-53; }  // [0, 1)
  Vec3 direction() {                                  // uniform on the sphere
    const double y = 2 * unit() - 1, phi = 2 * kPi * unit(), r = std::sqrt(1 - y * y);
    return {r * std::cos(phi), y, r * std::sin(phi)};
  }
};

// A direction at latitude lat (radians) and longitude lng.
inline Vec3 latLng(double lat, double lng) {
  return {std::cos(lat) * std::cos(lng), std::sin(lat), std::cos(lat) * std::sin(lng)};
}

}  // namespace povcodec::test
