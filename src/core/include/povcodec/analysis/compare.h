// `povcodec compare A B`: are two maps the same photons (a map and its conversion, say)?
// Records are compared pairwise in file order: counts, then locations, colours and info bytes
// bit for bit, then the angle between the two decoded directions, by latitude band of A's.
// When counts or locations differ the maps are not the same photons in the same order, and no
// angle is reported: an angle between unrelated photons means nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/analysis/stats.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/error.h"
#include "povcodec/format/map_reader.h"

namespace povcodec {

struct CompareOptions {
  ReadOptions a, b;
  LegacyDecode legacyDecode = LegacyDecode::centre;  // how legacy codes are read, both maps
  LatitudeBands bands = LatitudeBands::uniform(10);
};

struct CompareReport {
  DirectionScheme schemeA = DirectionScheme::legacy, schemeB = DirectionScheme::legacy;
  uint64_t surfaceA = 0, surfaceB = 0, mediaA = 0, mediaB = 0;
  bool sameCounts = false;
  // Records whose bytes differ (only when the counts agree). codesDiffer compares the raw
  // 16-bit codes, meaningful when both maps have the same scheme.
  uint64_t locationsDiffer = 0, coloursDiffer = 0, infoDiffer = 0, codesDiffer = 0;
  // Same photons in the same order: counts equal and every location identical.
  bool samePhotons() const { return sameCounts && locationsDiffer == 0; }
  // Angle between the decoded directions (only when samePhotons()).
  std::vector<ErrorFigures> bands;
  ErrorFigures overall;
};

// The largest angle a re-encode between schemes a and b can move a direction: the sum of the two
// schemes' exact worst cases (each coder's maxError, from its cell geometry; a ring-code scheme
// by the larger of its encoders', so a map converted with either is within it). What compare
// allows by default between a map and a conversion of it.
struct ReencodeTolerance {
  double deg = 0;
  double aDeg = 0, bDeg = 0;  // the two worst cases, a's and b's
};
ReencodeTolerance reencodeTolerance(DirectionScheme a, DirectionScheme b,
                                    LegacyDecode legacyDecode);

Result<CompareReport> compareMaps(const std::string& a, const std::string& b,
                                  const CompareOptions& options);

}  // namespace povcodec
