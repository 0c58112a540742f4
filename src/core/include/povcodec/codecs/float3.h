// The reference: the direction as three IEEE floats (96 bits), what a photon record would hold
// if it stored the direction like its location.
//
//   encode: (float) of each component of the normalised d (round to nearest)
//   decode: the floats widened to double, as they are (no renormalisation)
//
// Not a DirectionCodec and not in the registry: its code is 96 bits and DirectionCodec's is 32.
// bench and stability treat it as one more row (named "float3") through the same measurement
// code, templated on the code type.
//
// Valid range: any finite non-zero vector. NaN, infinite or zero input encodes as +X (1, 0, 0).
// decode takes any three floats and widens them; it does not check them (no float triple is
// out of range, and this type never reads untrusted bytes).
// Error bound: an upper bound: rounding moves each component by at most 2^-24 of itself, so the
// vector by at most 2^-24 of its length: the angle is at most asin(2^-24 / (1 - 2^-24)), and
// the length is within 2^-24 of 1.
#pragma once

#include <cmath>
#include <span>
#include <string>

#include "povcodec/codec.h"

namespace povcodec {

struct Float3 {
  float x = 0, y = 0, z = 0;
  bool operator==(const Float3&) const = default;
};

class Float3Reference {
 public:
  using Code = Float3;

  std::string name() const { return "float3"; }
  std::string summary() const;
  int bits() const { return 96; }
  Float3 invalidInputCode() const { return {1, 0, 0}; }
  ErrorBound maxError() const;

  Float3 encode(Vec3 d) const {
    if (!isEncodable(d)) return invalidInputCode();
    const double n2 = dot(d, d);
    d = (n2 > 0.25 && n2 < 4) ? (1 / std::sqrt(n2)) * d : normalized(d);
    return {float(d.x), float(d.y), float(d.z)};
  }
  Vec3 decode(Float3 c) const { return {c.x, c.y, c.z}; }

  void encodeMany(std::span<const Vec3> in, std::span<Float3> out) const {
    for (size_t i = 0; i < in.size(); ++i) out[i] = encode(in[i]);
  }
  void decodeMany(std::span<const Float3> in, std::span<Vec3> out) const {
    for (size_t i = 0; i < in.size(); ++i) out[i] = decode(in[i]);
  }
};

}  // namespace povcodec
