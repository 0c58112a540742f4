// The photon map file format (docs/format.md, from POV-Ray's PhotonSortingTask::save/load):
//   int32 surfaceCount, surfaceCount x 20-byte records, int32 mediaCount, mediaCount x records,
// native-endian, no header. povcodec appends a 32-byte trailer (trailer.h) to what it writes;
// POV-Ray's loader ignores bytes after the media section.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "povcodec/format/scheme.h"

namespace povcodec {

// One record exactly as on disk (struct Photon in POV-Ray's photons.h). Kept as raw bytes so
// that location, colour, info and padding survive a conversion bit for bit.
struct PhotonRecord {
  float loc[3];          // bytes 0-11: where the photon landed (file byte order)
  uint8_t rgbe[4];       // bytes 12-15: flux, RGBE with exponent bias 250
  uint8_t info;          // byte 16: kd-tree split axis 0 = X, 1 = Y, 2 = Z
  uint8_t direction[3];  // bytes 17-19: the direction, in its scheme's CodeLayout (scheme.h)
};
static_assert(sizeof(PhotonRecord) == 20, "the on-disk record is 20 bytes");

inline constexpr uint64_t kRecordBytes = 20;
inline constexpr uint64_t kCountBytes = 4;

enum class Section { surface, media };
std::string_view sectionName(Section s);

// Inline: convert runs them once per record (10 million times on a 10M-photon map). The layouts
// are scheme.h's.
inline uint32_t readDirectionCode(DirectionScheme s, const PhotonRecord& r) {
  return getDirectionCode(schemeInfo(s).layout, r.direction);
}

// Writes the low 16 bits of `code` (24 for oct24); legacy's padding byte 19 is written 0, so that
// the output is reproducible.
inline void writeDirectionCode(DirectionScheme s, uint32_t code, PhotonRecord& r) {
  const CodeLayout layout = schemeInfo(s).layout;
  putDirectionCode(layout, code, r.direction);
  if (layout == CodeLayout::legacyAngles) r.direction[2] = 0;
}

// The map's byte order. POV-Ray writes native order; a map from a big-endian machine has
// byte-swapped counts and floats.
enum class Endian { little, big };
std::string_view endianName(Endian e);

// 2^(e - 258) for e = 1..255, and 0 for e = 0 (POV-Ray's photonRgbe2colour: an exponent of 0
// is black, otherwise channel * ldexp(1, e - (250 + 8))). Every entry is exact: the exponents
// -257..-3 are far inside the normal range of a double, so m * kRgbeScale[e] is the very double
// std::ldexp(m, e - 258) gives (an ldexp by a power of two of a small integer is exact), and m * 0
// is +0 as before. The table replaces the libm call: info needs three per photon (20% of its time
// on a 10M-photon map).
inline constexpr std::array<double, 256> kRgbeScale = [] {
  std::array<double, 256> t{};
  double p = 0x1p-257;  // e = 1
  for (int e = 1; e < 256; ++e, p *= 2) t[e] = p;
  return t;
}();

// Flux of one channel from RGBE (docs/format.md: m * 2^(e - 258), 0 when e == 0).
inline double rgbeChannel(uint8_t mantissa, uint8_t exponent) {
  return static_cast<double>(mantissa) * kRgbeScale[exponent];
}

}  // namespace povcodec
