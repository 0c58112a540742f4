#include "povcodec/analysis/map_info.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

#include "povcodec/analysis/code_space.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/format/convert.h"

namespace povcodec {

namespace {

constexpr size_t kChunkRecords = 1 << 14;

struct SectionScan {
  SectionInfo info;
  // Which codes occur: one bit per code of the scheme (8 KiB; 2 MiB for oct24's 24 bits).
  std::vector<uint64_t> codes;
  bool anyFinite = false;
  bool anyFlux = false;

  // Takes in the figures of records that come after this scan's in the file. The strict
  // comparisons keep the earlier of equal values (a -0 and a +0), as one pass would.
  void merge(const SectionScan& later) {
    const SectionInfo& l = later.info;
    if (later.anyFinite) {
      for (int a = 0; a < 3; ++a) {
        if (!anyFinite || l.min[a] < info.min[a]) info.min[a] = l.min[a];
        if (!anyFinite || l.max[a] > info.max[a]) info.max[a] = l.max[a];
      }
      anyFinite = true;
    }
    if (later.anyFlux) {
      if (!anyFlux || l.fluxMin < info.fluxMin) info.fluxMin = l.fluxMin;
      if (!anyFlux || l.fluxMax > info.fluxMax) info.fluxMax = l.fluxMax;
      anyFlux = true;
    }
    info.nonFiniteLocations += l.nonFiniteLocations;
    info.zeroFlux += l.zeroFlux;
    info.zeroExponentWithMantissa += l.zeroExponentWithMantissa;
    info.undefinedLegacyCodes += l.undefinedLegacyCodes;
    info.undefinedOct24Codes += l.undefinedOct24Codes;
    for (size_t i = 0; i < codes.size(); ++i) codes[i] |= later.codes[i];
  }

  // The chunk's records (as stored, byte order e) into the section's figures. One loop per
  // scheme and byte order, so that neither is tested per record (10^8 times on a large map).
  void addMany(std::span<const PhotonRecord> records, Endian e, DirectionScheme scheme) {
    const bool native =
        e == (std::endian::native == std::endian::little ? Endian::little : Endian::big);
    switch (scheme) {
      case DirectionScheme::legacy:
        return native ? scan<DirectionScheme::legacy, true>(records, e)
                      : scan<DirectionScheme::legacy, false>(records, e);
      case DirectionScheme::oct24:
        return native ? scan<DirectionScheme::oct24, true>(records, e)
                      : scan<DirectionScheme::oct24, false>(records, e);
      default:  // fs264 and tuned16 store their codes alike
        return native ? scan<DirectionScheme::fs264, true>(records, e)
                      : scan<DirectionScheme::fs264, false>(records, e);
    }
  }

  template <DirectionScheme kScheme, bool kNative>
  void scan(std::span<const PhotonRecord> records, Endian e) {
    // Locals, so the running figures stay in registers across the loop.
    SectionInfo s = info;
    bool finite = anyFinite, flux = anyFlux;
    uint64_t* bits = codes.data();
    for (const PhotonRecord& r : records) {
      float loc[3];
      if constexpr (kNative)
        std::memcpy(loc, r.loc, sizeof loc);
      else
        photonLocation(r, e, loc);
      if (std::isfinite(loc[0]) && std::isfinite(loc[1]) && std::isfinite(loc[2])) {
        for (int a = 0; a < 3; ++a) {
          if (!finite || loc[a] < s.min[a]) s.min[a] = loc[a];
          if (!finite || loc[a] > s.max[a]) s.max[a] = loc[a];
        }
        finite = true;
      } else {
        ++s.nonFiniteLocations;
      }
      if (r.rgbe[3] == 0) {
        ++s.zeroFlux;
        if (r.rgbe[0] | r.rgbe[1] | r.rgbe[2]) ++s.zeroExponentWithMantissa;
      } else {
        // The three channels share the exponent, and m * 2^(e - 258) is exact and strictly
        // increasing in m (photon_map.h), so the smallest and largest mantissa give the
        // smallest and largest channel: two scalings per photon instead of three, same doubles.
        const uint8_t lo = std::min({r.rgbe[0], r.rgbe[1], r.rgbe[2]});
        const uint8_t hi = std::max({r.rgbe[0], r.rgbe[1], r.rgbe[2]});
        const double vmin = rgbeChannel(lo, r.rgbe[3]);
        const double vmax = rgbeChannel(hi, r.rgbe[3]);
        if (!flux || vmin < s.fluxMin) s.fluxMin = vmin;
        if (!flux || vmax > s.fluxMax) s.fluxMax = vmax;
        flux = true;
      }
      const uint32_t code = readDirectionCode(kScheme, r);
      bits[code >> 6] |= uint64_t{1} << (code & 63);
      if constexpr (kScheme == DirectionScheme::legacy)
        s.undefinedLegacyCodes += isUndefinedLegacyCode(static_cast<uint16_t>(code));
      if constexpr (kScheme == DirectionScheme::oct24)
        s.undefinedOct24Codes += code >= kOct24CodeCount;
    }
    info = s;
    anyFinite = finite;
    anyFlux = flux;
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
  say(s.undefinedOct24Codes, "oct24 direction codes above the last direction (decoded as +X)");
}

}  // namespace

Result<MapInfo> mapInfo(const std::string& path, const ReadOptions& options) {
  POVCODEC_ASSIGN_OR_RETURN(auto reader, MapReader::open(path, options));
  MapInfo info;
  info.path = path;
  const MapLayout& layout = reader.layout();
  // From a regular file of 2^20 records or more, two threads (MapReader::readAll), split at
  // the surface section's root: worker 0 checks the root's left subtree, worker 1 the root,
  // its right subtree and the media section, each also taking the other figures of its
  // records; the two checks are joined at the root (KdTreeCheck::joinAtRoot: a subtree is
  // checked as a tree of its own length) and the figures merged in file order. Otherwise one
  // pass on this thread. Each thread's check and figures cost about the same per record, so
  // on two cores info takes about half the time (tools/bench_convert.sh).
  const uint64_t surfaceCount = layout.surfaceCount;
  const bool split = reader.readsInParallel(2) && surfaceCount >= 3;
  const uint64_t root = surfaceCount > 0 ? (surfaceCount - 1) >> 1 : 0;
  struct Worker {
    SectionScan scans[2];
    std::optional<KdTreeCheck> kd[2];  // per section, from the worker's first record of it
    float rootLoc[3] = {0, 0, 0};      // worker 1 of a split: the surface root
    uint8_t rootInfo = 0;
  };
  Worker workers[2];
  for (Worker& w : workers)
    for (SectionScan& scan : w.scans) scan.codes.assign(codeSpaceSize(layout.scheme) / 64, 0);
  const Endian endian = layout.endian;
  const DirectionScheme scheme = layout.scheme;
  POVCODEC_RETURN_IF_ERROR(reader.readAll(
      split ? 2 : 1, kChunkRecords,
      [&](int w, const Chunk& chunk, std::span<const PhotonRecord> records) {
        Worker& me = workers[w];
        const int section = chunk.section == Section::surface ? 0 : 1;
        me.scans[section].addMany(records, endian, scheme);
        std::span<const PhotonRecord> tree = records;
        if (split && section == 0 && w == 1 && chunk.first == root) {
          photonLocation(records[0], endian, me.rootLoc);
          me.rootInfo = records[0].info;
          tree = records.subspan(1);
        }
        if (!me.kd[section])
          me.kd[section].emplace(section == 1 ? *layout.mediaCount
                                 : !split     ? surfaceCount
                                 : w == 0     ? root
                                              : surfaceCount - 1 - root);
        me.kd[section]->addMany(tree, endian);
      },
      split ? root : 0));
  SectionScan scans[2] = {std::move(workers[0].scans[0]), std::move(workers[0].scans[1])};
  KdTreeReport trees[2];
  auto report = [](std::optional<KdTreeCheck>& kd) {
    if (!kd) kd.emplace(0);
    return kd->finish();
  };
  if (split) {
    for (int section = 0; section < 2; ++section) scans[section].merge(workers[1].scans[section]);
    if (!workers[0].kd[0]) workers[0].kd[0].emplace(0);
    if (!workers[1].kd[0]) workers[1].kd[0].emplace(0);
    trees[0] = KdTreeCheck::joinAtRoot(*workers[0].kd[0], workers[1].rootLoc, workers[1].rootInfo,
                                       *workers[1].kd[0]);
    trees[1] = report(workers[1].kd[1]);
  } else {
    trees[0] = report(workers[0].kd[0]);
    trees[1] = report(workers[0].kd[1]);
  }
  info.layout = layout;
  for (int s = 0; s < 2; ++s) {
    SectionInfo& si = s == 0 ? info.surface : info.media;
    si = scans[s].info;
    si.count = s == 0 ? layout.surfaceCount : layout.mediaCount.value_or(0);
    for (uint64_t w : scans[s].codes) si.distinctCodes += std::popcount(w);
    si.kdTree = trees[s];
    warnSection(si, s == 0 ? Section::surface : Section::media, info.warnings);
  }
  for (size_t i = 0; i < scans[0].codes.size(); ++i) {
    const uint64_t w = scans[0].codes[i] | scans[1].codes[i];
    info.distinctCodes += std::popcount(w);
    if (layout.scheme == DirectionScheme::legacy)  // codes POV-Ray never writes, counted apart
      for (uint64_t bits = w; bits; bits &= bits - 1)
        info.distinctUndefinedCodes +=
            isUndefinedLegacyCode(static_cast<uint16_t>(64 * i + std::countr_zero(bits)));
  }
  info.fileSize =
      layout.fileSize.value_or(8 + kRecordBytes * (info.surface.count + info.media.count) +
                               (layout.trailer ? kTrailerBytes : 0));
  return info;
}

}  // namespace povcodec
