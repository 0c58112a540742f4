#include "povcodec/analysis/map_info.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "povcodec/format/convert.h"

namespace povcodec {

namespace {

constexpr size_t kChunkRecords = 1 << 16;

struct SectionScan {
  SectionInfo info;
  std::unique_ptr<std::bitset<65536>> codes = std::make_unique<std::bitset<65536>>();
  std::optional<KdTreeCheck> kd;
  bool anyFinite = false;
  bool anyFlux = false;

  void add(const PhotonRecord& r, Endian e, DirectionScheme scheme) {
    float loc[3];
    photonLocation(r, e, loc);
    if (std::isfinite(loc[0]) && std::isfinite(loc[1]) && std::isfinite(loc[2])) {
      for (int a = 0; a < 3; ++a) {
        if (!anyFinite || loc[a] < info.min[a]) info.min[a] = loc[a];
        if (!anyFinite || loc[a] > info.max[a]) info.max[a] = loc[a];
      }
      anyFinite = true;
    } else {
      ++info.nonFiniteLocations;
    }
    if (r.rgbe[3] == 0) {
      ++info.zeroFlux;
      if (r.rgbe[0] | r.rgbe[1] | r.rgbe[2]) ++info.zeroExponentWithMantissa;
    } else {
      // The three channels share the exponent, and m * 2^(e - 258) is exact and strictly
      // increasing in m (photon_map.h), so the smallest and largest mantissa give the smallest
      // and largest channel: two scalings per photon instead of three, same doubles.
      const uint8_t lo = std::min({r.rgbe[0], r.rgbe[1], r.rgbe[2]});
      const uint8_t hi = std::max({r.rgbe[0], r.rgbe[1], r.rgbe[2]});
      const double vmin = rgbeChannel(lo, r.rgbe[3]);
      const double vmax = rgbeChannel(hi, r.rgbe[3]);
      if (!anyFlux || vmin < info.fluxMin) info.fluxMin = vmin;
      if (!anyFlux || vmax > info.fluxMax) info.fluxMax = vmax;
      anyFlux = true;
    }
    const uint16_t code = readDirectionCode(scheme, r);
    codes->set(code);
    if (scheme == DirectionScheme::legacy && isUndefinedLegacyCode(code))
      ++info.undefinedLegacyCodes;
    kd->add(loc, r.info);
  }
};

void warnSection(const SectionInfo& s, Section which, std::vector<std::string>& w) {
  const std::string name(sectionName(which));
  auto say = [&](uint64_t n, const std::string& what) {
    if (n) w.push_back(name + ": " + std::to_string(n) + " " + what);
  };
  say(s.nonFiniteLocations, "photons with a NaN or infinite location");
  say(s.zeroExponentWithMantissa, "photons with RGBE exponent 0 but non-zero mantissas");
  say(s.kdTree.infoAbove2, "info bytes above 2 (not a kd-tree axis)");
  say(s.kdTree.leafNonZero, "kd-tree leaves with a non-zero info byte");
  say(s.kdTree.axisMismatches, "kd-tree nodes not split on their widest axis");
  say(s.undefinedLegacyCodes, "legacy direction codes that POV-Ray never writes");
}

}  // namespace

Result<MapInfo> mapInfo(const std::string& path, const ReadOptions& options) {
  auto reader = MapReader::open(path, options);
  if (!reader) return povcodec::unexpected(reader.error());
  MapInfo info;
  info.path = path;
  const MapLayout& layout = reader->layout();
  SectionScan scans[2];
  scans[0].kd.emplace(layout.surfaceCount);
  std::vector<PhotonRecord> buffer(kChunkRecords);
  for (;;) {
    auto chunk = reader->next(buffer);
    if (!chunk) return povcodec::unexpected(chunk.error());
    if (chunk->count == 0) break;
    SectionScan& scan = scans[chunk->section == Section::surface ? 0 : 1];
    if (!scan.kd) scan.kd.emplace(*layout.mediaCount);
    for (size_t i = 0; i < chunk->count; ++i) scan.add(buffer[i], layout.endian, layout.scheme);
  }
  if (!scans[1].kd) scans[1].kd.emplace(0);
  info.layout = layout;
  std::bitset<65536> all;
  for (int s = 0; s < 2; ++s) {
    SectionInfo& si = s == 0 ? info.surface : info.media;
    si = scans[s].info;
    si.count = s == 0 ? layout.surfaceCount : layout.mediaCount.value_or(0);
    si.distinctCodes = scans[s].codes->count();
    si.kdTree = scans[s].kd->finish();
    all |= *scans[s].codes;
    warnSection(si, s == 0 ? Section::surface : Section::media, info.warnings);
  }
  info.distinctCodes = all.count();
  if (layout.scheme == DirectionScheme::legacy)
    for (uint32_t c = 0; c < all.size(); ++c)
      info.distinctUndefinedCodes += all[c] && isUndefinedLegacyCode(static_cast<uint16_t>(c));
  info.fileSize =
      layout.fileSize.value_or(8 + kRecordBytes * (info.surface.count + info.media.count) +
                               (layout.trailer ? kTrailerBytes : 0));
  return info;
}

}  // namespace povcodec
