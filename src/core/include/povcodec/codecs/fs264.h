// FS264: Christoph Lipka's proposal for POV-Ray's photon directions (bugs.povray.org task 264,
// "Improve precision of photon direction information"), a 16-bit ring code (ring_code.h):
//
//   LatCount = 226 rows (256 * sqrt(pi)/2 = 226.9, rounded to an even number), row r at
//     lat_r = (r / (LatCount-1) - 0.5) * pi                      (row 0 the south pole)
//   LngCount[r] ~ cos(lat_r) * pi * 65536 / (2 LatCount), "tweaked for optimum use of the code
//     space"; LatBase[r] = sum of LngCount[i], i < r;  dirCode = LatBase[latCode] + lngCode
//   seed encoder: latCode = (int)((LatCount-1) * (lat/pi + 0.5) + 0.5)
//                 lngCode = (int)(LC * (lng/(2 pi) + 0.5) + 0.5) % LC,  LC = LngCount[latCode]
//   decoding: a 2^15-entry list for one hemisphere, the other by mirroring y.
//
// The tweak, made exact here (fsRingTable): exactly 2^16 codes; one code at each pole; rows r
// and LatCount-1-r equal; every interior row within 1 of c * cos(lat_r), c chosen so the total
// is 2^16. Each hemisphere's 112 interior rows share (65536 - 2) / 2 = 32767 codes by
// largest-remainder (Hamilton) apportionment of c * cos(lat_r): every row gets floor(ideal),
// the remaining codes go one each to the rows with the largest fractional parts, ties to the
// lower row. (The rows rounded up and those rounded down differ by more than 5e-3 in fractional
// part, and no ideal is within 6e-4 of an integer, so no libm can change the result; the table
// is nevertheless fixed in fs264.cpp as constants, and a test rebuilds it.) Result: 458 codes
// in the rows next to the equator down to 6 in the rows next to each pole.
//
// The FS family: the same construction at other sizes: 2^bits codes, LatCount =
// 2^(bits/2) * sqrt(pi)/2 rounded to the nearest even number (fs12 .. fs24 in the registry).
//
// This header depends on the standard library, vec3.h and ring_code.h only, so a renderer can
// take fs264Encode / fs264Decode without the rest of povcodec.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "povcodec/codecs/ring_code.h"
#include "povcodec/vec3.h"

namespace povcodec {

inline constexpr int kFs264LatCount = 226;
inline constexpr uint32_t kFs264CodeCount = 65536;
// What NaN, infinite and zero input encodes to: code 0, the south pole (also what zero bytes
// decode to).
inline constexpr uint16_t kFs264InvalidInputCode = 0;

struct Fs264Table {
  int rowCount = kFs264LatCount;
  std::array<uint16_t, kFs264LatCount> lngCount{};  // LngCount[row], row 0 = south pole
  std::array<uint16_t, kFs264LatCount> latBase{};   // LatBase[row] = sum of earlier LngCount
  std::array<double, kFs264LatCount> latitude{};    // radians, lat_r above
};
const Fs264Table& fs264Table();

// The nearest code (ring_code.h: the fast encoder, bit-identical to the nearest definition).
// Any finite non-zero vector; NaN, infinite or zero gives kFs264InvalidInputCode.
uint16_t fs264Encode(Vec3 d);
// The seed's formulas to the letter (after normalising d).
uint16_t fs264EncodeSeed(Vec3 d);
// The default decoder: the seed's float hemisphere table. Unit length within 1e-7, within
// 5e-8 rad of fs264DecodeTrig.
Vec3 fs264Decode(uint16_t code);
// The reference: cos and sin in double.
Vec3 fs264DecodeTrig(uint16_t code);

// The ring code behind all of them (decoder variants, exact bounds, the table as uint32).
const RingCode& fs264RingCode();

// FS-family table with `codeCount` codes over `latCount` rows (latCount even, >= 4), built as
// described above. fsRingTable(226, 65536) equals fs264Table().
RingTable fsRingTable(int latCount, uint64_t codeCount);
// 2^(bits/2) * sqrt(pi)/2 rounded to the nearest even number (226 for 16 bits).
int fsLatCount(int bits);

// Registry entries, in bench order: fs264-nearest, fs264-seed, fs264-trig, fs264-table-f64,
// fs264-table-i16, fs264-table-i8, fs264-table-i8n; and fs12 .. fs24.
std::vector<std::unique_ptr<DirectionCodec>> makeFs264Codecs();
std::vector<std::unique_ptr<DirectionCodec>> makeFsFamilyCodecs();

}  // namespace povcodec
