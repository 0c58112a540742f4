// Three signed bytes, x, y, z (24 bits): the alternative Simon proposed in the FS264 discussion
// (POV-Ray bug tracker, task 264, 27 March 2013: "char[3] = (x, y, z) ... you need
// normalization after conversion"). Cigolle et al., JCGT 2014, call it snorm 8:8:8 ("xyz").
//
//   encode: c_a = round(127 * a) for a = x, y, z of the normalised d;  c_a in -127..127
//   code  = uint8(c_x) | uint8(c_y) << 8 | uint8(c_z) << 16            (two's complement bytes)
//   decode: (c_x, c_y, c_z) / |(c_x, c_y, c_z)|                          (renormalised)
//
// Rounding is half away from zero. Not every 24-bit code is produced: a unit vector's largest
// component is at least 1/sqrt3, so (0, 0, 0) and vectors far from length 127 never are.
//
// Valid range: any finite non-zero vector (normalised first). Failure points, handled:
//  - NaN, infinite or zero input: invalidInputCode(), (127, 0, 0) = +X.
//  - decode of a byte -128 reads it as -127 (the snorm convention); of (0, 0, 0), +X; bits
//    above 24 are ignored.
// Error bound: an upper bound, not the exact maximum: the rounding moves 127 d by at most half
// the cube's diagonal, sqrt3 / 2, and |127 d| = 127, so the angle is at most asin(sqrt3 / 254).
// The sampled maximum comes close (0.387 degrees on 2 million uniform directions, bound 0.3907).
#pragma once

#include <cmath>
#include <cstdint>

#include "povcodec/codec.h"

namespace povcodec {

class SnormCodec final : public CodecBase<SnormCodec> {
 public:
  std::string name() const override { return "snorm8x3"; }
  std::string summary() const override;
  int bits() const override { return 24; }
  uint64_t codeCount() const override { return uint64_t(1) << 24; }
  uint32_t invalidInputCode() const override { return 127; }
  ErrorBound maxError() const override;

  uint32_t encodeOne(Vec3 d) const {
    const double n2 = dot(d, d);
    if (n2 > 0.25 && n2 < 4) [[likely]]  // also false for NaN and infinities
      d = (127 / std::sqrt(n2)) * d;
    else if (isEncodable(d))
      d = 127 * normalized(d);
    else
      return invalidInputCode();
    return byte(d.x) | byte(d.y) << 8 | byte(d.z) << 16;
  }
  Vec3 decodeOne(uint32_t code) const {
    const double x = component(code), y = component(code >> 8), z = component(code >> 16);
    const double n2 = x * x + y * y + z * z;
    if (n2 == 0) return {1, 0, 0};
    const double inv = 1 / std::sqrt(n2);
    return {x * inv, y * inv, z * inv};
  }

 private:
  // a in [-127, 127]: round half away from zero, as a two's complement byte.
  static uint32_t byte(double a) { return uint8_t(int8_t(int(a + std::copysign(0.5, a)))); }
  static double component(uint32_t bits) {
    const int c = int8_t(uint8_t(bits));
    return c < -127 ? -127 : c;
  }
};

}  // namespace povcodec
