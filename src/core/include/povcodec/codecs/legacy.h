// POV-Ray 3.7's photon direction: two truncated signed bytes (docs/format.md, from
// PhotonTrace::addSurfacePhoton and PhotonMediaFunction::addMediaPhoton).
//
//   r     = sqrt(x^2 + z^2)
//   theta = acos(r),     negated when y < 0      latitude,  -pi/2 .. pi/2
//   phi   = acos(x / r), negated when z < 0      longitude from +X toward +Z, -pi .. pi
//   bytes = (signed char)(theta * 127.0 / M_PI), (signed char)(phi * 127.0 / M_PI)
//
// C truncation toward zero: codes theta -63..63, phi -127..127 (+-127 only on the -X seam);
// code 0 covers a cell twice as wide as the others. The 16-bit code is
// (uint8 theta) << 8 | (uint8 phi).
//
// Decoders:
//  - edge:   POV-Ray's own: angle = code * pi / 127, the cell's edge nearest zero. Biased toward
//            the equator and +X.
//  - centre: the middle of the truncation cell (for the last latitude cell, 63, the middle of
//            [63, 63.5] * pi / 127, which ends at the pole). Halves the mean error of a transcode.
//
// Where POV-Ray is undefined, povcodec is not:
//  - exactly on the pole (r = 0) POV-Ray casts NaN to a char; here phi = 0.
//  - r rounding above 1 would make acos NaN; here it is clamped to 1.
//  - NaN, infinite or zero input encodes as code 0 (theta 0, phi 0: +X).
//  - code -128, which POV-Ray never writes, decodes as -127 (POV-Ray would read before its table).
//
// Exact worst case, both decoders: the double-width cell at theta = phi = 0 spans
// (-d, d) x (-d, d) with d = pi/127 and is decoded at its centre, so its corners lie
// acos(cos^2 d) = 2.0044 degrees away (a supremum: the corners are not in the cell).
#pragma once

#include <array>
#include <cstdint>

#include "povcodec/codec.h"

namespace povcodec {

enum class LegacyDecode { edge, centre };

struct LegacyAngles {
  int8_t theta;  // byte 17
  int8_t phi;    // byte 18
};

// POV-Ray's encoding, bit for bit (for a unit vector; others are normalised first).
LegacyAngles legacyEncodeAngles(Vec3 d);
Vec3 legacyDecodeAngles(LegacyAngles a, LegacyDecode how);

inline uint16_t legacyCode(LegacyAngles a) {
  return static_cast<uint16_t>((static_cast<uint8_t>(a.theta) << 8) | static_cast<uint8_t>(a.phi));
}
inline LegacyAngles legacyAngles(uint32_t code) {
  return {static_cast<int8_t>(static_cast<uint8_t>(code >> 8)),
          static_cast<int8_t>(static_cast<uint8_t>(code))};
}

// The code space POV-Ray uses: 127 latitudes x 253 longitudes (phi -126..126). The seam values
// phi = +-127 occur only exactly on the -X meridian and are not counted here (producesCode()
// accepts them).
inline constexpr uint64_t kLegacyCodesDefined = 127 * 253;

// The codec decodes by table: theta and phi are separate bytes, so the cos and sin of the 256
// values of each are computed once (legacyDecodeAngles' own expressions) and a decode is two
// products; the result is legacyDecodeAngles' bit for bit (a test compares all 65536 codes).
// convert tabulates the whole code space per run, 65536 trigonometric decodes otherwise.
class LegacyCodec final : public CodecBase<LegacyCodec> {
 public:
  explicit LegacyCodec(LegacyDecode how);

  std::string name() const override;
  std::string summary() const override;
  int bits() const override { return 16; }
  uint64_t codeCount() const override { return kLegacyCodesDefined; }
  bool producesCode(uint32_t code) const override;
  ErrorBound maxError() const override;

  uint32_t encodeOne(Vec3 d) const { return legacyCode(legacyEncodeAngles(d)); }
  Vec3 decodeOne(uint32_t code) const {
    const uint8_t t = static_cast<uint8_t>(code >> 8), p = static_cast<uint8_t>(code);
    const double c = cosTheta_[t];
    return {c * cosPhi_[p], sinTheta_[t], c * sinPhi_[p]};
  }

 private:
  LegacyDecode how_;
  // Indexed by the byte as stored (uint8 of the signed value).
  std::array<double, 256> cosTheta_, sinTheta_, cosPhi_, sinPhi_;
};

}  // namespace povcodec
