// tuned16: a 16-bit ring code (ring_code.h) whose rows, counts and offsets were searched for
// the smallest worst case under the nearest encoder, with the mean kept at or below FS264's
// (issue 8, item 3). Found by tools/tune_ring_table.cpp, whose header explains the search;
// docs/tuned16.txt is its output: every candidate it evaluated and this table.
//
// The table has an even number of rows and none on the equator (issue 28): every direction
// keeps the side of the horizon it came from (horizon.h; tests/unit/horizon_test.cpp proves it
// over every cell), where a row at latitude 0 decodes every direction within half a row gap of
// the horizon to exactly horizontal, and POV-Ray's gather then drops those photons from a floor.
// And the first row sits in the middle of its latitude cell, as FS264's do: at a = 0.2860
// degrees, the next at 3a, so its cell is [0, 2a]. POV-Ray weighs a photon that grazes a floor
// by about its elevation, so a first row below the middle of its cell renders such light too
// dark (docs/render-impact.md, the horizon scene). The first tuned16 table had a row on the
// equator; it is kept as tuned16-v1 (below) to read maps written with it.
//
// Exact figures (nearest encoder; degrees; the mean over uniform directions):
//   tuned16           max 0.509850 (0.509852 with the float table)   mean 0.300748
//   tuned16-v1        max 0.498409 (0.498411)                        mean 0.300243
//   fs264-nearest     max 0.568874                                   mean 0.301947
//   smith16 (nearest) max 0.562227                                   mean 0.301910
//   any 2^16 codes    max >= 0.492223 (hexagonal covering)           mean >= 0.2984
// so 10.4% below FS264's worst case, 0.40% below its mean, and 3.6% above the hexagonal
// covering, which no code can beat. The published 16-bit schemes: spherical Fibonacci 0.611 /
// 0.3029, octahedral (precise) 0.635 / 0.3136, Smith et al. 2012 0.5624 / 0.3036 (its own
// rounding encoder).
//
// The structure (244 rows, mirror-symmetric, rows 121 and 122 at -+0.2860 degrees, one code at
// each pole): bands of rows with equal counts, each row half a cell from its neighbours (offset
// 0 or 1/2), so that the codes sit on a staggered, nearly hexagonal lattice; the rows of a band
// spread apart as their spacing shrinks with cos(lat). The two rows astride the equator are
// mirror images, so lined up (rectangular cells): they sit closer to it than a staggered pair
// would, and the next row is pinned at three times their latitude. Between bands the count
// drops by a ratio that keeps a large common factor, 385 -> 308 -> 231 -> 198 -> 165 -> 132,
// which makes the transition strip a short repeating pattern that avoids the worst phase
// (lined-up codes) a coprime pair of counts meets somewhere. North half, counts and first rows:
//   440 (0.29 deg, one row), 385 (0.86, 51 rows), 308 (38.2), 231 (52.9), 198 (60.1),
//   165 (65.4), 132 (70.7), 98, 78, 63, 48, 36, 28, 21, 15, 11, 7 (89.35), pole.
// The latitudes are the search's, fixed in tuned16.cpp as exact doubles (docs/tuned16.txt
// lists them); ring_code.h's condition for the nearest encoders holds: Eseed 0.5721 below the
// smallest row gap, the pair astride the equator's 0.5721 degrees (by the search's margin of
// 1e-7 rad).
//
// Codes run row by row from the south pole (ring_code.h): code 0 is the south pole, which is
// also what NaN, infinite or zero input encodes to. Decoding: the float table of one hemisphere
// (2^15 entries), the other hemisphere by mirroring y, like fs264Decode.
//
// tuned16-v1: the first table (243 rows, row 121 on the equator, covering +-0.356 degrees),
// docs/tuned16-v1.txt (tune_ring_table --equator-row). A map's trailer names its scheme by id and
// checksums its table (format/trailer.h): tuned16-v1 maps keep their id and checksum and are read
// (info, stats, compare, convert from it, POV-Ray's load_file) with this table; new maps are
// written with tuned16.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "povcodec/codecs/ring_code.h"
#include "povcodec/vec3.h"

namespace povcodec {

inline constexpr int kTuned16RowCount = 244;
inline constexpr int kTuned16V1RowCount = 243;
inline constexpr uint32_t kTuned16CodeCount = 65536;
inline constexpr uint16_t kTuned16InvalidInputCode = 0;
// RingCode::exactMaxError(nearest, trig) and the exact mean (docs/tuned16.txt,
// docs/tuned16-v1.txt), degrees.
inline constexpr double kTuned16MaxDeg = 0.509850;
inline constexpr double kTuned16MeanDeg = 0.300748;
inline constexpr double kTuned16V1MaxDeg = 0.498409;
inline constexpr double kTuned16V1MeanDeg = 0.300243;

struct Tuned16Table {
  int rowCount = 0;
  std::vector<uint16_t> lngCount;  // codes per row, row 0 = south pole
  std::vector<uint16_t> latBase;   // sum of the earlier rows' counts
  std::vector<double> latitude;    // radians, south to north
  std::vector<double> lngOffset;   // cells: 0 or 0.5 (ring_code.h)
};
const Tuned16Table& tuned16Table();
const Tuned16Table& tuned16V1Table();

// The same table for RingCode, and the ring codes themselves (decoders, exact bounds).
RingTable tuned16RingTable();
const RingCode& tuned16RingCode();
const RingCode& tuned16V1RingCode();

// The nearest code (ring_code.h's fast encoder); NaN, infinite or zero gives code 0.
uint16_t tuned16Encode(Vec3 d);
// The float hemisphere table; within 5e-8 rad of tuned16DecodeTrig.
Vec3 tuned16Decode(uint16_t code);
// cos and sin in double: the reference.
Vec3 tuned16DecodeTrig(uint16_t code);

// The registry entries of both tables: nearest encoder, float hemisphere table.
std::unique_ptr<DirectionCodec> makeTuned16Codec();
std::unique_ptr<DirectionCodec> makeTuned16V1Codec();

}  // namespace povcodec
