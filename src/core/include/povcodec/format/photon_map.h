// The photon map file format (docs/format.md, from POV-Ray's PhotonSortingTask::save/load):
//   int32 surfaceCount, surfaceCount x 20-byte records, int32 mediaCount, mediaCount x records,
// native-endian, no header. povcodec appends a 32-byte trailer (trailer.h) to what it writes;
// POV-Ray's loader ignores bytes after the media section.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace povcodec {

// One record exactly as on disk (struct Photon in POV-Ray's photons.h). Kept as raw bytes so
// that location, colour, info and padding survive a conversion bit for bit.
struct PhotonRecord {
  float loc[3];          // bytes 0-11: where the photon landed (file byte order)
  uint8_t rgbe[4];       // bytes 12-15: flux, RGBE with exponent bias 250
  uint8_t info;          // byte 16: kd-tree split axis 0 = X, 1 = Y, 2 = Z
  uint8_t direction[3];  // bytes 17-19: scheme-dependent (see DirectionScheme)
};
static_assert(sizeof(PhotonRecord) == 20, "the on-disk record is 20 bytes");

inline constexpr uint64_t kRecordBytes = 20;
inline constexpr uint64_t kCountBytes = 4;

enum class Section { surface, media };
std::string_view sectionName(Section s);

// How bytes 17-19 hold the direction.
//  legacy: byte 17 = signed char theta (latitude), byte 18 = signed char phi (longitude),
//          byte 19 = padding (POV-Ray leaves it uninitialised; povcodec writes 0).
//          As a 16-bit code: (uint8 theta) << 8 | (uint8 phi).
//  fs264:  byte 17 = 0, bytes 18-19 = the FS264 dirCode as little-endian uint16, where a POV-Ray
//          built with FS264 would keep it in place of the two angle bytes.
//  tuned16: the same layout as fs264, holding a tuned16 code (codecs/tuned16.h: povcodec's own
//          ring table with a smaller worst case than FS264's at the same cost to decode).
//  oct24:  bytes 17-19 = a 24-bit octahedral 12:12 code (codecs/octahedral.h, oct12-rtn), little-
//          endian: byte 17 the low byte, byte 19 the high one. It uses byte 19, the padding the
//          compiler adds to POV-Ray's 19-byte struct, so it costs no memory and no file size.
enum class DirectionScheme : uint32_t { legacy = 0, fs264 = 1, tuned16 = 2, oct24 = 3 };
std::string_view schemeName(DirectionScheme s);
bool parseScheme(std::string_view name, DirectionScheme* out);

// Bits of a scheme's direction code: 24 for oct24, 16 for the others.
inline int schemeCodeBits(DirectionScheme s) {
  return s == DirectionScheme::oct24 ? 24 : 16;
}

// Inline: convert runs them once per record (10 million times on a 10M-photon map).
inline uint32_t readDirectionCode(DirectionScheme s, const PhotonRecord& r) {
  if (s == DirectionScheme::legacy)
    return static_cast<uint32_t>((r.direction[0] << 8) | r.direction[1]);
  if (s == DirectionScheme::oct24)
    return r.direction[0] | (r.direction[1] << 8) | (static_cast<uint32_t>(r.direction[2]) << 16);
  return static_cast<uint32_t>(r.direction[1] | (r.direction[2] << 8));
}

// Writes the low 16 bits of `code` (24 for oct24).
inline void writeDirectionCode(DirectionScheme s, uint32_t code, PhotonRecord& r) {
  if (s == DirectionScheme::legacy) {
    r.direction[0] = static_cast<uint8_t>(code >> 8);  // theta
    r.direction[1] = static_cast<uint8_t>(code);       // phi
    r.direction[2] = 0;  // POV-Ray's uninitialised padding; zero so output is reproducible
  } else if (s == DirectionScheme::oct24) {
    r.direction[0] = static_cast<uint8_t>(code);
    r.direction[1] = static_cast<uint8_t>(code >> 8);
    r.direction[2] = static_cast<uint8_t>(code >> 16);
  } else {
    r.direction[0] = 0;
    r.direction[1] = static_cast<uint8_t>(code);
    r.direction[2] = static_cast<uint8_t>(code >> 8);
  }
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
