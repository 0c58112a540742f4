// Smith, Petrova & Schaefer 2012 as a ring code; the formula and its source are in smith.h.
#include "povcodec/codecs/smith.h"

#include <cmath>
#include <stdexcept>

#include "povcodec/codec.h"
#include "ring_code_private.h"

namespace povcodec {

RingTable smithRingTable(int nPhi, double epsDeg) {
  if (nPhi < 3) throw std::invalid_argument("Smith table: need >= 3 rings");
  const double eps = epsDeg / kDegPerRad;
  const double d = kPi / (2 * (nPhi - 1));
  RingTable t;
  t.latitude.resize(nPhi);
  t.lngCount.resize(nPhi);
  for (int j = 0; j <= (nPhi - 1) / 2; ++j) {
    const double phi = j * kPi / (nPhi - 1);  // from the pole
    uint32_t n = 1;
    if (j > 0) {
      const double c =
          (std::cos(eps) - std::cos(phi) * std::cos(phi + d)) / (std::sin(phi) * std::sin(phi + d));
      n = static_cast<uint32_t>(std::ceil(kPi / std::acos(c)));
    }
    t.lngCount[j] = t.lngCount[nPhi - 1 - j] = n;
  }
  // Latitudes as FS264's (r/(L-1) - 0.5) pi on the north half, negated on the south half.
  for (int r = nPhi / 2; r < nPhi; ++r)
    t.latitude[r] = (static_cast<double>(r) / (nPhi - 1) - 0.5) * kPi;
  for (int r = 0; r < nPhi / 2; ++r) t.latitude[r] = -t.latitude[nPhi - 1 - r];
  return t;
}

namespace {

std::shared_ptr<const RingCode> smith16Shared() {
  static const std::shared_ptr<const RingCode> code =
      std::make_shared<RingCode>(smithRingTable(kSmith16Rings, kSmith16EpsDeg));
  return code;
}

}  // namespace

const RingCode& smith16RingCode() {
  return *smith16Shared();
}

std::unique_ptr<DirectionCodec> makeSmith16Codec() {
  RingCodecSpec s;
  s.name = "smith16";
  s.summary =
      "Smith, Petrova & Schaefer 2012 optimized spherical coordinates, 16 bits (227 rings, "
      "eps 0.562432 deg), nearest code, double table";
  s.bits = 16;
  s.encoder = RingEncoder::nearest;
  s.decoder = RingDecoder::tableF64;
  return makeRingCodec(smith16Shared(), std::move(s));
}

}  // namespace povcodec
