// Map conversion: re-encode every photon's direction in another scheme, keeping everything
// else (record order = the kd-tree, location, colour, info byte) bit for bit.
//
// A direction code is 16 bits, so the whole conversion is a fixed function of the source code:
// it is tabulated once (65536 decodes and encodes) and each photon costs one table lookup.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "povcodec/codecs/legacy.h"
#include "povcodec/error.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/map_writer.h"

namespace povcodec {

enum class Fs264Encoder { nearest, seed };

struct ConvertOptions {
  DirectionScheme to = DirectionScheme::fs264;
  ReadOptions read;
  LegacyDecode legacyDecode = LegacyDecode::centre;  // how legacy codes are read
  Fs264Encoder encoder = Fs264Encoder::nearest;      // how FS264 codes are made
  Durability durability = Durability::sync;          // wait for the disk (map_writer.h)
  // Set: every direction is a fresh encode of the photon's exact direction from this file
  // (what a POV-Ray with `to` would have stored), not a transcode of the stored code. The file
  // must belong to IN (counts, location CRC: exact_file.h), else OUT is not written.
  const ExactDirections* exact = nullptr;
};

struct ConvertReport {
  DirectionScheme from = DirectionScheme::legacy;
  DirectionScheme to = DirectionScheme::legacy;
  Endian endian = Endian::little;
  uint64_t surface = 0;
  uint64_t media = 0;
  // Legacy codes POV-Ray never writes (theta beyond +-63, or -128): converted by the documented
  // decode of legacy.h, and counted so the user hears of them.
  uint64_t undefinedSourceCodes = 0;
  bool fromExact = false;  // the directions came from ConvertOptions::exact
};

// table[source code] = target code.
std::vector<uint16_t> buildTranslation(DirectionScheme from, DirectionScheme to,
                                       LegacyDecode legacyDecode, Fs264Encoder encoder);

// Converts IN to OUT ("-" for standard input or output). OUT is written atomically
// (map_writer.h); IN is never modified. OUT naming the same file as IN is refused.
Result<ConvertReport> convertMap(const std::string& in, const std::string& out,
                                 const ConvertOptions& options);

// Legacy codes outside what POV-Ray 3.7 produces.
inline bool isUndefinedLegacyCode(uint16_t code) {
  const auto a = legacyAngles(code);
  return a.theta < -63 || a.theta > 63 || a.phi == -128;
}

}  // namespace povcodec
