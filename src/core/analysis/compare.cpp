#include "povcodec/analysis/compare.h"

#include <algorithm>
#include <cstring>

#include "povcodec/codec.h"

namespace povcodec {

namespace {

constexpr size_t kChunkRecords = 1 << 15;

const DirectionCodec& decoderFor(DirectionScheme s, LegacyDecode how) {
  return *findCodec(coderName(s, how, RingEncoder::nearest));
}

// A scheme's worst case: its coder's with this legacy decode, the larger of the two encoders'.
double worstCaseDeg(DirectionScheme s, LegacyDecode legacyDecode) {
  double deg = 0;
  for (RingEncoder e : {RingEncoder::nearest, RingEncoder::rounding})
    deg = std::max(deg, findCodec(schemeCoder(s, legacyDecode, e))->maxError().maxDeg);
  return deg;
}

}  // namespace

ReencodeTolerance reencodeTolerance(DirectionScheme a, DirectionScheme b,
                                    LegacyDecode legacyDecode) {
  ReencodeTolerance t;
  t.aDeg = worstCaseDeg(a, legacyDecode);
  t.bDeg = worstCaseDeg(b, legacyDecode);
  t.deg = t.aDeg + t.bDeg;
  return t;
}

Result<CompareReport> compareMaps(const std::string& a, const std::string& b,
                                  const CompareOptions& options) {
  POVCODEC_ASSIGN_OR_RETURN(auto ra, MapReader::open(a, options.a));
  POVCODEC_ASSIGN_OR_RETURN(auto rb, MapReader::open(b, options.b));
  CompareReport report;
  report.schemeA = ra.layout().scheme;
  report.schemeB = rb.layout().scheme;
  report.bands.resize(options.bands.size());
  const DirectionCodec& decA = decoderFor(report.schemeA, options.legacyDecode);
  const DirectionCodec& decB = decoderFor(report.schemeB, options.legacyDecode);
  const Endian ea = ra.layout().endian, eb = rb.layout().endian;

  std::vector<PhotonRecord> bufA(kChunkRecords), bufB(kChunkRecords);
  bool aligned = ra.layout().surfaceCount == rb.layout().surfaceCount;
  for (;;) {
    // Both maps are read to the end even when they differ: their own faults come first.
    POVCODEC_ASSIGN_OR_RETURN(auto ca, ra.next(bufA));
    POVCODEC_ASSIGN_OR_RETURN(auto cb, rb.next(bufB));
    if (ca.count == 0 && cb.count == 0) break;
    if (ca.count != cb.count || ca.section != cb.section) aligned = false;
    if (!aligned) continue;
    for (size_t i = 0; i < ca.count; ++i) {
      const PhotonRecord &pa = bufA[i], &pb = bufB[i];
      float la[3], lb[3];
      photonLocation(pa, ea, la);
      photonLocation(pb, eb, lb);
      if (std::memcmp(la, lb, sizeof la) != 0) ++report.locationsDiffer;
      if (std::memcmp(pa.rgbe, pb.rgbe, 4) != 0) ++report.coloursDiffer;
      if (pa.info != pb.info) ++report.infoDiffer;
      const uint32_t codeA = readDirectionCode(report.schemeA, pa);
      const uint32_t codeB = readDirectionCode(report.schemeB, pb);
      if (codeA != codeB) ++report.codesDiffer;
      const Vec3 da = decA.decode(codeA), db = decB.decode(codeB);
      const double deg = angleDeg(da, db);
      report.bands[options.bands.bandOf(latitudeDeg(da))].add(deg);
      report.overall.add(deg);
    }
  }
  report.surfaceA = ra.layout().surfaceCount;
  report.surfaceB = rb.layout().surfaceCount;
  report.mediaA = ra.layout().mediaCount.value_or(0);
  report.mediaB = rb.layout().mediaCount.value_or(0);
  report.sameCounts =
      aligned && report.surfaceA == report.surfaceB && report.mediaA == report.mediaB;
  if (!report.sameCounts) report.locationsDiffer = report.coloursDiffer = report.infoDiffer = 0;
  if (!report.samePhotons()) {
    report.bands.assign(options.bands.size(), ErrorFigures{});
    report.overall = {};
  }
  return report;
}

}  // namespace povcodec
