// The trailer povcodec appends after the media section of every map it writes, so a converted
// file says what it holds without breaking POV-Ray's loader (which ignores trailing bytes).
//
// 32 bytes, all fields little-endian whatever the map's byte order:
//   0  char[8]  magic "PVCODEC\0"
//   8  uint32   format version (1)
//   12 uint32   direction scheme (DirectionScheme)
//   16 uint32   table checksum: CRC-32 of the scheme's row table (see schemeTableChecksum)
//   20 uint32   CRC-32 of the body: every byte of the file before the trailer
//   24 uint32   map byte order: 0 little, 1 big
//   28 uint32   CRC-32 of trailer bytes 0-27
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "povcodec/error.h"
#include "povcodec/format/crc32.h"
#include "povcodec/format/photon_map.h"

namespace povcodec {

inline constexpr uint64_t kTrailerBytes = 32;
inline constexpr uint32_t kTrailerVersion = 1;

struct Trailer {
  uint32_t version = kTrailerVersion;
  DirectionScheme scheme = DirectionScheme::legacy;
  uint32_t tableChecksum = 0;
  uint32_t bodyCrc = 0;
  Endian endian = Endian::little;
};

std::array<uint8_t, kTrailerBytes> serializeTrailer(const Trailer& t);

// True when the bytes begin with the trailer magic (so they are meant as a trailer).
bool looksLikeTrailer(const uint8_t* bytes, uint64_t size);

// Parses and validates a trailer found at byte `offset` of `path` (for error messages):
// magic, version, scheme, trailer CRC and table checksum. The body CRC is checked by the reader.
Result<Trailer> parseTrailer(const uint8_t* bytes, uint64_t size, const std::string& path,
                             uint64_t offset);

// The scheme's table checksum (scheme.h's SchemeInfo::tableChecksum), so a map converted with
// one table is not decoded with another.
uint32_t schemeTableChecksum(DirectionScheme s);

}  // namespace povcodec
