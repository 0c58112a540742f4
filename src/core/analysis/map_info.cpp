#include "povcodec/analysis/map_info.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

#include "povcodec/analysis/code_space.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/format/convert.h"
#include "povcodec/io/work_behind.h"

namespace povcodec {

namespace {

constexpr size_t kChunkRecords = 1 << 14;

struct SectionScan {
  SectionInfo info;
  // Which codes occur: one bit per code of the scheme (8 KiB; 2 MiB for oct24's 24 bits).
  std::vector<uint64_t> codes;
  std::optional<KdTreeCheck> kd;
  bool anyFinite = false;
  bool anyFlux = false;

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
  auto reader = MapReader::open(path, options);
  if (!reader) return povcodec::unexpected(reader.error());
  MapInfo info;
  info.path = path;
  const MapLayout& layout = reader->layout();
  SectionScan scans[2];
  for (SectionScan& scan : scans) scan.codes.assign(codeSpaceSize(layout.scheme) / 64, 0);
  scans[0].kd.emplace(layout.surfaceCount);
  // The kd-tree check of each chunk runs on a second thread while this one reads the next
  // chunk and takes its other figures: the two cost about the same per record, so on two
  // cores info takes about half the time (tools/bench_convert.sh). Chunk k is read into buffer
  // k % kBuffers once the check of chunk k - kBuffers is done; the checks run in file order.
  constexpr size_t kBuffers = 3;
  std::array<std::vector<PhotonRecord>, kBuffers> buffers;
  std::array<uint64_t, kBuffers> lastCheck{};
  const Endian endian = layout.endian;
  // Declared after what its tasks use: destroyed (joined) first on every way out.
  WorkBehind behind;
  for (size_t k = 0;; ++k) {
    const size_t b = k % kBuffers;
    if (k >= kBuffers) behind.waitFor(lastCheck[b]);
    std::vector<PhotonRecord>& buffer = buffers[b];
    if (buffer.empty()) buffer.resize(kChunkRecords);
    auto chunk = reader->next(buffer);
    if (!chunk) return povcodec::unexpected(chunk.error());
    if (chunk->count == 0) break;
    SectionScan& scan = scans[chunk->section == Section::surface ? 0 : 1];
    if (!scan.kd) scan.kd.emplace(*layout.mediaCount);
    const std::span<const PhotonRecord> records(buffer.data(), chunk->count);
    KdTreeCheck* kd = &*scan.kd;
    lastCheck[b] = behind.post([kd, records, endian]() -> Result<void> {
      kd->addMany(records, endian);
      return {};
    });
    scan.addMany(records, layout.endian, layout.scheme);
  }
  if (auto done = behind.drain(); !done) return povcodec::unexpected(done.error());
  if (!scans[1].kd) scans[1].kd.emplace(0);
  info.layout = layout;
  for (int s = 0; s < 2; ++s) {
    SectionInfo& si = s == 0 ? info.surface : info.media;
    si = scans[s].info;
    si.count = s == 0 ? layout.surfaceCount : layout.mediaCount.value_or(0);
    for (uint64_t w : scans[s].codes) si.distinctCodes += std::popcount(w);
    si.kdTree = scans[s].kd->finish();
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
