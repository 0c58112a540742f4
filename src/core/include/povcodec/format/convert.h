// Map conversion: re-encode every photon's direction in another scheme, keeping everything
// else (record order = the kd-tree, location, colour, info byte) bit for bit.
//
// From a 16-bit scheme the whole conversion is a fixed function of the source code: it is
// tabulated once (65536 decodes and encodes) and each photon costs one table lookup. From oct24
// (2^24 codes, a table would be 64 MiB and 16.8M encodes) each photon's code is decoded and
// encoded, a chunk at a time through the codecs' batch forms.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "povcodec/codec.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/error.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/map_writer.h"

namespace povcodec {

struct ConvertOptions {
  DirectionScheme to = DirectionScheme::fs264;
  ReadOptions read;
  LegacyDecode legacyDecode = LegacyDecode::centre;  // how legacy codes are read
  RingEncoder encoder = RingEncoder::nearest;        // how FS264 codes are made
  Durability durability = Durability::sync;          // wait for the disk (map_writer.h)
  bool noClobber = false;                            // refuse an existing OUT (output_file.h)
  // A legacy OUT ends where POV-Ray's own map ends: no trailer, since a map without one is
  // read as legacy, so legacy -> fs264 -> legacy can give back POV-Ray's bytes. True keeps the
  // trailer (and its body CRC) on a legacy OUT too; every other scheme always has it.
  bool legacyTrailer = false;
  // Called as records are translated (records done, records in the map), one call at a time,
  // from the thread that did them; not called where the count is not known in advance (a map
  // on a stream). The command's progress bar.
  std::function<void(uint64_t, uint64_t)> progress;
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
  // Legacy codes POV-Ray never writes (theta beyond +-63, or -128), or oct24 codes from
  // 4095^2 up: converted by the documented decode (legacy.h, octahedral.h), and counted so the
  // user hears of them.
  uint64_t undefinedSourceCodes = 0;
  bool fromExact = false;  // the directions came from ConvertOptions::exact
};

// The coder convert reads or writes scheme s with: the codec of scheme.h's schemeCoder.
const DirectionCodec& schemeCodec(DirectionScheme s, LegacyDecode legacyDecode,
                                  RingEncoder encoder);

// table[source code] = target code, for a 16-bit source scheme (65536 entries); empty when the
// source is oct24 (translateCodes then does the same code by code).
std::vector<uint32_t> buildTranslation(DirectionScheme from, DirectionScheme to,
                                       LegacyDecode legacyDecode, RingEncoder encoder);
// The same into `table` (its size the source's code count, 65536; from a 16-bit scheme only).
void buildTranslation(DirectionScheme from, DirectionScheme to, LegacyDecode legacyDecode,
                      RingEncoder encoder, std::span<uint32_t> table);

// out[i] = target code of in[i] (out.size() >= in.size()), whatever the source: the code itself
// when from == to, else the target's encode of the source's decode (what the table holds).
void translateCodes(DirectionScheme from, DirectionScheme to, LegacyDecode legacyDecode,
                    RingEncoder encoder, std::span<const uint32_t> in, std::span<uint32_t> out);

// Converts IN to OUT ("-" for standard input or output). OUT is written atomically
// (map_writer.h); IN is never modified. OUT naming the same file as IN or as the exact file
// (ConvertOptions::exact) is refused.
// On a direct OUT (a pipe, FIFO or device) the last chunk of records is held back until the
// whole input, trailer and body CRC included, has been read and checked: a conversion that
// fails leaves a stream whose counts promise more records than follow, which povcodec and
// POV-Ray's loader (photonsortingtask.cpp, Load: a short fread fails the load) both reject.
Result<ConvertReport> convertMap(const std::string& in, const std::string& out,
                                 const ConvertOptions& options);

// Legacy codes outside what POV-Ray 3.7 produces.
inline bool isUndefinedLegacyCode(uint16_t code) {
  const auto a = legacyAngles(code);
  return a.theta < -63 || a.theta > 63 || a.phi == -128;
}

}  // namespace povcodec
