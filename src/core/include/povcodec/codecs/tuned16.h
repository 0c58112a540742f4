// tuned16: a 16-bit ring code (ring_code.h) whose rows, counts and offsets were searched for
// the smallest worst case under the nearest encoder, with the mean kept at or below FS264's
// (issue 8, item 3). Found by tools/tune_ring_table.cpp, whose header explains the search;
// docs/tuned16.txt is its output: every candidate it evaluated and this table.
//
// Exact figures (nearest encoder; degrees; the mean over uniform directions):
//   tuned16           max 0.498409 (0.498411 with the float table)   mean 0.300243
//   fs264-nearest     max 0.568874                                   mean 0.301947
//   smith16 (nearest) max 0.562227                                   mean 0.301910
//   any 2^16 codes    max >= 0.492223 (hexagonal covering)           mean >= 0.2984
// so 12.4% below FS264's worst case and 1.3% above the hexagonal covering, which no code can
// beat. The published 16-bit schemes: spherical Fibonacci 0.611 / 0.3029, octahedral (precise)
// 0.635 / 0.3136, Smith et al. 2012 0.5624 / 0.3036 (its own rounding encoder).
//
// The structure (243 rows, mirror-symmetric, row 121 on the equator, one code at each pole):
// bands of rows with equal counts, each row half a cell from its neighbours (offset 0 or 1/2),
// so that the codes sit on a staggered, nearly hexagonal lattice; the rows of a band spread
// apart as their spacing shrinks with cos(lat). Between bands the count drops by a ratio that
// keeps a large common factor, 400 -> 350 -> 300 -> 250 -> 200 -> 160 -> 128 -> ..., which
// makes the transition strip a short repeating pattern that avoids the worst phase (lined-up
// codes) a coprime pair of counts meets somewhere. North half, counts and first rows:
//   400 (the equator and 42 rows up, to 31.5 deg), 350 (32.1), 300 (42.0), 250 (51.9),
//   200 (59.5), 160 (66.2), 128 (71.5), 112, 96, 80, 70, 56, 48, 40, 32, 28, 22, 17, 13, pole.
// The latitudes are the search's, fixed in tuned16.cpp as exact doubles (docs/tuned16.txt
// lists them); ring_code.h's condition for the nearest encoders holds: Eseed 0.5740 < the
// smallest row gap 0.5763 degrees.
//
// Codes run row by row from the south pole (ring_code.h): code 0 is the south pole, which is
// also what NaN, infinite or zero input encodes to. Decoding: the float table of one hemisphere
// (2^15 + 200 entries), the other hemisphere by mirroring y, like fs264Decode.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "povcodec/codecs/ring_code.h"
#include "povcodec/vec3.h"

namespace povcodec {

inline constexpr int kTuned16RowCount = 243;
inline constexpr uint32_t kTuned16CodeCount = 65536;
inline constexpr uint16_t kTuned16InvalidInputCode = 0;
// RingCode::exactMaxError(nearest, trig) and the exact mean (docs/tuned16.txt), degrees.
inline constexpr double kTuned16MaxDeg = 0.498409;
inline constexpr double kTuned16MeanDeg = 0.300243;

struct Tuned16Table {
  int rowCount = kTuned16RowCount;
  std::array<uint16_t, kTuned16RowCount> lngCount{};  // codes per row, row 0 = south pole
  std::array<uint16_t, kTuned16RowCount> latBase{};   // sum of the earlier rows' counts
  std::array<double, kTuned16RowCount> latitude{};    // radians, south to north
  std::array<double, kTuned16RowCount> lngOffset{};   // cells: 0 or 0.5 (ring_code.h)
};
const Tuned16Table& tuned16Table();

// The same table for RingCode, and the ring code itself (decoders, exact bounds).
RingTable tuned16RingTable();
const RingCode& tuned16RingCode();

// The nearest code (ring_code.h's fast encoder); NaN, infinite or zero gives code 0.
uint16_t tuned16Encode(Vec3 d);
// The float hemisphere table; within 5e-8 rad of tuned16DecodeTrig.
Vec3 tuned16Decode(uint16_t code);
// cos and sin in double: the reference.
Vec3 tuned16DecodeTrig(uint16_t code);

// The registry entry of the same name: nearest encoder, float hemisphere table.
std::unique_ptr<DirectionCodec> makeTuned16Codec();

}  // namespace povcodec
