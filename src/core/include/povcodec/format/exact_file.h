// The exact-direction file: each photon's direction before encoding, as the patched POV-Ray's
// `save_exact "FILE"` writes it beside its map, so that any scene (not only the light + mirror
// scenes scene_model.h explains) has an exact truth to measure stored, transcoded and fresh
// codes against (stats --exact), to re-encode from (convert --exact), and to render with
// (render --exact).
//
// Version 1, every field little-endian whatever the map's byte order:
//   0   char[8]   magic "PVCEXACT" (no NUL)
//   8   uint32    format version (1)
//   12  uint32    surface photon count
//   16  uint32    media photon count
//   20  uint32    location CRC: zlib's CRC-32 of bytes 0-11 (float x, y, z) of every record of
//                 the map, surface then media, exactly as in the map file (its own byte order)
//   24  8 bytes   reserved, 0
//   32  24 x n    n = surface + media records, in the saved map's record order (after POV-Ray's
//                 kd-tree balancing): double x, y, z of the unit direction POV-Ray hands its
//                 direction encoder (from the landing point back toward where the photon came
//                 from)
//   end-4 uint32  zlib's CRC-32 of every byte before it
//
// The location CRC and the counts tie the file to its map: ExactMatch checks both while the map
// is read with MapReader, so a file from another map (or another shoot of the same scene) is
// refused instead of measured.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "povcodec/error.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/io/output_file.h"
#include "povcodec/vec3.h"

namespace povcodec {

inline constexpr uint32_t kExactVersion = 1;
inline constexpr uint64_t kExactHeaderBytes = 32;
inline constexpr uint64_t kExactRecordBytes = 24;
inline constexpr uint64_t kExactCrcBytes = 4;
// A direction is a unit vector when |x^2 + y^2 + z^2 - 1| is at most this: POV-Ray normalises
// in double (about 1e-16 off); anything further is not what its encoder was given.
inline constexpr double kExactUnitTolerance = 1e-6;

struct ExactDirections {
  std::string path;  // the file read: for messages, and an input no output may replace
  uint32_t surfaceCount = 0;
  uint32_t mediaCount = 0;
  uint32_t locationCrc = 0;
  std::vector<Vec3> directions;  // surface then media, in the map's record order
};

// Reads and validates a whole file (24 bytes of memory per photon: 240 MB for 10^7). Refuses,
// one line naming the file: wrong magic, unknown version, reserved bytes not zero, a size that
// is not 32 + 24 n + 4 for the counts, a bad CRC-32, a direction that is not a finite unit vector.
Result<ExactDirections> readExactFile(const std::string& path);

// Writes a file by the rules of every output (io/output_file.h: whole or not at all): `xyz` holds 3
// x (surfaceCount + mediaCount) doubles, x, y, z per photon, surface then media. The C++ side of
// what the patched POV-Ray writes, and what tests and tools make exact files with. Directions are
// written as given (not checked).
Result<void> writeExactFile(const std::string& path, uint32_t surfaceCount, uint32_t mediaCount,
                            uint32_t locationCrc, std::span<const double> xyz,
                            const OutputRules& rules = {});

// The location CRC continued over `records` (start with 0): bytes 0-11 of each, as stored.
uint32_t locationCrcUpdate(uint32_t crc, std::span<const PhotonRecord> records);

// Ties an exact file to the map being read: hand it every chunk MapReader::next gives, in
// order. It gives each chunk's exact directions and checks, as soon as each is known, that the
// counts agree, and at the end (finish) that the location CRC does. Errors name the exact file
// and the map: "EXACT: holds ... photons, MAP has ...: not this map's exact-direction file".
class ExactMatch {
 public:
  ExactMatch(const ExactDirections& exact, std::string mapPath);

  // The counts the reader knows at open (the media count is unknown on a pipe until reached).
  Result<void> start(const MapLayout& layout);
  // The exact directions of the chunk's records, after adding their locations to the CRC.
  Result<std::span<const Vec3>> next(const Chunk& chunk, std::span<const PhotonRecord> records);
  // After the reader's last chunk: counts and location CRC.
  Result<void> finish();

 private:
  Unexpected<Error> countMismatch(uint64_t surface, uint64_t media) const;

  const ExactDirections* exact_;
  std::string mapPath_;
  uint64_t surface_ = 0, media_ = 0;  // records seen per section
  uint32_t crc_ = 0;
};

}  // namespace povcodec
