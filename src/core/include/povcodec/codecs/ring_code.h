// Ring codes: a direction is quantised to one of a set of latitude rows ("rings"), each holding
// equally spaced longitudes. FS264 (bugs.povray.org task 264, fs264.h), the FS family at other
// sizes, tuned16 (tuned16.h) and Smith, Petrova & Schaefer 2012, "Efficient and accurate
// spherical encoding of normals" (smith.h) are tables for this one structure. The proofs behind
// the fast nearest encoder and the exact worst cases are in docs/ring-code.md.
//
// Conventions (POV-Ray's, docs/format.md): Y is the pole; for a unit vector u
//   latitude  = atan2(u.y, sqrt(u.x^2 + u.z^2))   -pi/2 .. pi/2 (stable at the poles, unlike asin)
//   longitude = atan2(u.z, u.x)                    -pi .. pi, from +X toward +Z
//
// The table (RingTable): rows r = 0 .. L-1 from the south pole up, at strictly increasing
// latitudes lat[r]; row r holds n[r] = lngCount[r] codes, numbered row by row:
//   code = latBase[r] + j,  latBase[r] = n[0] + ... + n[r-1],  0 <= j < n[r]
// Code j of row r is the direction at latitude lat[r] and longitude (o[r] a per-row offset in
// cells, 0 unless a table asks for it)
//   lng(r, j) = ((j + o[r]) / n[r] - 0.5) * 2 pi      (j = 0, o = 0 is -pi, the -X seam)
// A row at latitude +-pi/2 is a pole: it holds exactly one code, decoded to exactly (0, +-1, 0).
//
// Encoders (RingEncoder). Valid input: any finite non-zero vector, normalised first (scale does
// not matter); NaN, infinite or zero input gives kRingInvalidInputCode = 0, the south pole.
//  - rounding, the seed's (FS264's formulas): nearest row, then nearest longitude in it,
//      latCode = (int)((L-1) * (lat/pi + 0.5) + 0.5)
//      lngCode = (int)(n * (lng/(2 pi) + 0.5) - o + 0.5) mod n
//    Error bound Eseed: the farthest corner of a latitude/longitude cell from its code.
//  - nearest: the code c whose trig-decoded direction maximises
//      score(u, c) = (u.x*c.x + u.y*c.y) + u.z*c.z       (in double, in that order)
//    ties to the lowest code. This definition over all codes is the specification; the fast
//    encoder returns exactly its code. Error bound: the farthest Voronoi vertex of any cell from
//    its code.
//  Both need Eseed below the smallest row gap (the constructor refuses a table otherwise;
//  FS264: 0.563 < 0.8 degrees): then only the two rows around a point can hold its nearest code.
//
// Decoders (RingDecoder): trig (cos/sin in double, the reference) and tables of one hemisphere
// mirrored for the other: double (identical to trig), float (within 5e-8 rad), int16 scaled by
// 32767 and renormalised (unit length within 1e-15), int8 scaled by 127 (length off by up to
// 6.2e-3) or renormalised. Any 32-bit value decodes: codes >= codeCount() decode like code 0;
// no decoder reads out of bounds.
//
// The exact worst case of each encoder and decoder (RingCode::exactMaxError, from the cell
// geometry): FS264 nearest 0.568874 degrees, tuned16 0.498409 (tuned16.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "povcodec/vec3.h"

namespace povcodec {

class DirectionCodec;
class RingCode;  // the ring code itself: private to the library (src/core/codecs)

inline constexpr uint32_t kRingInvalidInputCode = 0;

struct RingTable {
  std::vector<double> latitude;    // radians, strictly increasing, south to north
  std::vector<uint32_t> lngCount;  // codes per row, >= 1; exactly 1 on a pole row
  std::vector<double> lngOffset;   // per row, in cells of that row; empty means all 0
};

// rounding is the seed's encoder (FS264's formulas, fs264EncodeSeed, the codec fs264-seed), also
// spelled seed; nearest and nearestReference compute one function (the nearest code) two ways.
enum class RingEncoder { rounding, nearestReference, nearest, seed = rounding };
enum class RingDecoder { trig, tableF64, tableF32, tableI16, tableI8, tableI8Renormalised };

// Where the worst case of an encoder/decoder pair is, and how large it is.
struct RingWorstCase {
  double maxDeg = 0;  // supremum of the angle between an input and its decoded code
  Vec3 where;         // a point where it is reached (a cell corner or Voronoi vertex)
  uint32_t code = 0;  // the code that point encodes to (one of them, on a tie)
};

// A DirectionCodec over a ring code (the registry's ring codecs are all made here).
struct RingCodecSpec {
  std::string name;
  std::string summary;
  int bits = 16;
  RingEncoder encoder = RingEncoder::nearest;
  RingDecoder decoder = RingDecoder::trig;
  // When set, maxError() returns this (tabulated from exactMaxError, see the codec's file)
  // instead of computing the exact case on first call.
  std::optional<double> tabulatedMaxDeg;
  std::string tabulatedHow;
};
std::unique_ptr<DirectionCodec> makeRingCodec(std::shared_ptr<const RingCode> code,
                                              RingCodecSpec spec);
// The ring code (and, when `encoder` is given, the encoder) behind a codec makeRingCodec made;
// nullptr for any other codec. For the stability matrix's cell boundaries (stability.h).
const RingCode* ringCodeOf(const DirectionCodec& codec, RingEncoder* encoder = nullptr);

std::string ringEncoderName(RingEncoder e);
std::string ringDecoderName(RingDecoder d);

}  // namespace povcodec
