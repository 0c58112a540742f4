// FS264 (bugs.povray.org task 264) and the FS family: tables and the public 16-bit API. The
// machinery (encoders, decoders, exact bounds) is ring_code.cpp; the table's construction and
// its source are in fs264.h.
#include "povcodec/codecs/fs264.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "povcodec/codec.h"
#include "ring_code_private.h"

namespace povcodec {

namespace {

// LngCount for rows 113 .. 224 (the equator's north neighbour up to the last row below the
// pole), as fsRingTable(226, 65536) builds it; 32767 codes. Row 225 (pole) holds 1, and row r
// below the equator equals row 225 - r. Fixed here so the format never depends on a libm.
constexpr std::array<uint16_t, 112> kFs264North = {
    458, 457, 457, 457, 457, 456, 456, 455, 454, 454, 453, 452, 451, 449, 448, 447, 445, 444, 442,
    441, 439, 437, 435, 433, 431, 429, 427, 424, 422, 419, 417, 414, 411, 408, 405, 402, 399, 396,
    393, 390, 386, 383, 379, 376, 372, 368, 364, 361, 357, 353, 348, 344, 340, 336, 331, 327, 322,
    318, 313, 309, 304, 299, 294, 289, 284, 279, 274, 269, 264, 259, 253, 248, 242, 237, 232, 226,
    220, 215, 209, 203, 198, 192, 186, 180, 174, 168, 163, 157, 151, 144, 138, 132, 126, 120, 114,
    108, 101, 95,  89,  83,  76,  70,  64,  57,  51,  45,  38,  32,  26,  19,  13,  6};

// Row latitudes of an FS table: the north half by the seed's lat_r = (r/(L-1) - 0.5) pi, the
// south half their exact negatives (so the table is exactly mirror-symmetric).
std::vector<double> fsLatitudes(int L) {
  std::vector<double> lat(L);
  for (int r = L / 2; r < L; ++r) lat[r] = (static_cast<double>(r) / (L - 1) - 0.5) * kPi;
  for (int r = 0; r < L / 2; ++r) lat[r] = -lat[L - 1 - r];
  return lat;
}

Fs264Table buildFs264Table() {
  Fs264Table t;
  const std::vector<double> lat = fsLatitudes(kFs264LatCount);
  for (int r = 0; r < kFs264LatCount; ++r) {
    const int north = std::max(r, kFs264LatCount - 1 - r);  // 113 .. 225
    t.lngCount[r] = north == kFs264LatCount - 1 ? 1 : kFs264North[north - kFs264LatCount / 2];
    t.latitude[r] = lat[r];
  }
  uint32_t base = 0;
  for (int r = 0; r < kFs264LatCount; ++r) {
    t.latBase[r] = static_cast<uint16_t>(base);
    base += t.lngCount[r];
  }
  if (base != kFs264CodeCount) throw std::logic_error("FS264 table does not sum to 65536");
  return t;
}

RingTable fs264RingTable() {
  const Fs264Table& f = fs264Table();
  RingTable t;
  t.latitude.assign(f.latitude.begin(), f.latitude.end());
  t.lngCount.assign(f.lngCount.begin(), f.lngCount.end());
  return t;
}

const std::shared_ptr<const RingCode>& fs264Shared() {
  static const std::shared_ptr<const RingCode> code = std::make_shared<RingCode>(fs264RingTable());
  return code;
}

}  // namespace

const Fs264Table& fs264Table() {
  static const Fs264Table table = buildFs264Table();
  return table;
}

const RingCode& fs264RingCode() {
  static const RingCode& code = *fs264Shared();  // no shared_ptr copy (two atomics) per call
  return code;
}

uint16_t fs264Encode(Vec3 d) {
  return static_cast<uint16_t>(fs264RingCode().encodeNearest(d));
}
uint16_t fs264EncodeSeed(Vec3 d) {
  return static_cast<uint16_t>(fs264RingCode().encodeRounding(d));
}
Vec3 fs264Decode(uint16_t code) {
  return fs264RingCode().decodeF32(code);
}
Vec3 fs264DecodeTrig(uint16_t code) {
  return fs264RingCode().decodeTrig(code);
}

int fsLatCount(int bits) {
  const double x = std::ldexp(1.0, bits);  // 2^bits
  return 2 * static_cast<int>(std::lround(std::sqrt(x) * std::sqrt(kPi) / 4));
}

RingTable fsRingTable(int L, uint64_t codeCount) {
  if (L < 4 || L % 2 != 0 || codeCount < uint64_t(L) || codeCount % 2 != 0)
    throw std::invalid_argument("FS table: need an even row count >= 4 and an even code count");
  RingTable t;
  t.latitude = fsLatitudes(L);
  t.lngCount.assign(L, 1);
  // The north interior rows L/2 .. L-2 share (codeCount - 2) / 2 codes in proportion to
  // cos(lat): Hamilton apportionment, ties to the lower row (fs264.h).
  const uint64_t share = (codeCount - 2) / 2;
  std::vector<int> rows;
  double sumCos = 0;
  for (int r = L / 2; r <= L - 2; ++r) {
    rows.push_back(r);
    sumCos += std::cos(t.latitude[r]);
  }
  const double c = share / sumCos;
  std::vector<double> frac(L, 0.0);
  uint64_t given = 0;
  for (int r : rows) {
    const double ideal = c * std::cos(t.latitude[r]);
    const double fl = std::floor(ideal);
    t.lngCount[r] = static_cast<uint32_t>(fl);
    frac[r] = ideal - fl;
    given += t.lngCount[r];
  }
  std::vector<int> order = rows;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return frac[a] > frac[b]; });
  for (uint64_t i = 0; i < share - given; ++i) ++t.lngCount[order[i]];
  for (int r = 0; r < L / 2; ++r) t.lngCount[r] = t.lngCount[L - 1 - r];
  return t;
}

namespace {

RingCodecSpec fsSpec(std::string name, std::string summary, RingEncoder e, RingDecoder d) {
  RingCodecSpec s;
  s.name = std::move(name);
  s.summary = std::move(summary);
  s.bits = 16;
  s.encoder = e;
  s.decoder = d;
  return s;
}

}  // namespace

std::vector<std::unique_ptr<DirectionCodec>> makeFs264Codecs() {
  const auto code = fs264Shared();
  const std::string src = "FS264 (bugs.povray.org task 264) 16-bit ring code, ";
  std::vector<std::unique_ptr<DirectionCodec>> v;
  v.push_back(makeRingCodec(
      code, fsSpec("fs264-nearest", src + "nearest code, float hemisphere table (default)",
                   RingEncoder::nearest, RingDecoder::tableF32)));
  v.push_back(makeRingCodec(code, fsSpec("fs264-seed", src + "the seed's encoder, float table",
                                         RingEncoder::rounding, RingDecoder::tableF32)));
  v.push_back(makeRingCodec(code, fsSpec("fs264-trig", src + "nearest code, cos/sin decoder",
                                         RingEncoder::nearest, RingDecoder::trig)));
  v.push_back(makeRingCodec(code, fsSpec("fs264-table-f64", src + "nearest code, double table",
                                         RingEncoder::nearest, RingDecoder::tableF64)));
  v.push_back(makeRingCodec(
      code, fsSpec("fs264-table-i16", src + "nearest code, int16 table (x32767), renormalised",
                   RingEncoder::nearest, RingDecoder::tableI16)));
  v.push_back(makeRingCodec(
      code, fsSpec("fs264-table-i8",
                   src + "nearest code, int8 table (x127) not renormalised: length off by up to "
                         "6.2e-3, outside codec.h's 1e-6 by design",
                   RingEncoder::nearest, RingDecoder::tableI8)));
  v.push_back(makeRingCodec(
      code, fsSpec("fs264-table-i8n", src + "nearest code, int8 table (x127), renormalised",
                   RingEncoder::nearest, RingDecoder::tableI8Renormalised)));
  return v;
}

// Exact worst cases of the nearest encoder beyond 2^18 codes, from RingCode::exactMaxError
// (seconds each, too slow for a first call of maxError()); the disabled test
// Fs264Registry.DISABLED_TabulatedFamilyBounds recomputes them.
constexpr double kFs20MaxDeg = 0.141245039, kFs22MaxDeg = 0.070662534, kFs24MaxDeg = 0.035302193;

std::vector<std::unique_ptr<DirectionCodec>> makeFsFamilyCodecs() {
  std::vector<std::unique_ptr<DirectionCodec>> v;
  for (int bits : {12, 14, 18, 20, 22, 24}) {
    const int L = fsLatCount(bits);
    auto code = std::make_shared<RingCode>(fsRingTable(L, uint64_t{1} << bits));
    // Up to 2^18 codes the double hemisphere table (<= 3 MB); beyond, cos/sin per decode.
    const RingDecoder dec = bits <= 18 ? RingDecoder::tableF64 : RingDecoder::trig;
    RingCodecSpec s =
        fsSpec("fs" + std::to_string(bits),
               "FS264's construction at " + std::to_string(bits) + " bits (" + std::to_string(L) +
                   " rows), nearest code, " + (bits <= 18 ? "double table" : "cos/sin decoder"),
               RingEncoder::nearest, dec);
    s.bits = bits;
    if (bits >= 20) {
      s.tabulatedMaxDeg = bits == 20 ? kFs20MaxDeg : bits == 22 ? kFs22MaxDeg : kFs24MaxDeg;
      s.tabulatedHow =
          "farthest Voronoi vertex from its code, tabulated from RingCode::exactMaxError";
    }
    v.push_back(makeRingCodec(std::move(code), std::move(s)));
  }
  return v;
}

}  // namespace povcodec
