// What `povcodec info` reports about a map, gathered in one streaming pass.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "povcodec/error.h"
#include "povcodec/format/kd_tree_check.h"
#include "povcodec/format/map_reader.h"

namespace povcodec {

struct SectionInfo {
  uint64_t count = 0;
  std::array<float, 3> min{}, max{};      // bounding box of the finite locations
  uint64_t nonFiniteLocations = 0;        // NaN or infinite coordinates (read, but warned about)
  double fluxMin = 0, fluxMax = 0;        // over the r, g, b channels of the photons with flux
  uint64_t zeroFlux = 0;                  // exponent 0: no flux
  uint64_t zeroExponentWithMantissa = 0;  // exponent 0 but mantissas set: decodes as no flux
  uint64_t distinctCodes = 0;             // distinct direction codes
  uint64_t undefinedLegacyCodes = 0;      // legacy codes POV-Ray never writes
  uint64_t undefinedOct24Codes = 0;       // oct24 codes from 4095^2 up (no direction)
  KdTreeReport kdTree;
};

struct MapInfo {
  std::string path;
  uint64_t fileSize = 0;  // bytes read, for pipes
  MapLayout layout;
  SectionInfo surface, media;
  uint64_t distinctCodes = 0;           // over both sections
  uint64_t distinctUndefinedCodes = 0;  // of those, legacy codes POV-Ray never writes
  std::vector<std::string> warnings;
};

Result<MapInfo> mapInfo(const std::string& path, const ReadOptions& options = {});

}  // namespace povcodec
