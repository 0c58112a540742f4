// Smith, Petrova & Schaefer, "Encoding Normal Vectors using Optimized Spherical Coordinates",
// Computers & Graphics 36(5), 2012 (the paper linked in bugs.povray.org task 264's comments),
// as a ring code (ring_code.h) next to FS264.
//
// N_phi rings at polar angles phi_j = j pi / (N_phi - 1), j = 0 .. N_phi-1, measured from a
// pole (ring j is our row j from the south pole, latitude phi_j - pi/2). Ring j holds
//   N_theta(j) = ceil( pi / arccos( (cos eps - cos phi_j cos(phi_j + d))
//                                   / (sin phi_j sin(phi_j + d)) ) ),   d = pi / (2 (N_phi - 1))
// codes (1 on the poles), computed on the half j <= (N_phi-1)/2 and mirrored, the equator ring
// included: arccos(...) is the longitude half-width at which the ring's cell corner on the
// equator side, at phi_j + d, is exactly eps away, so rounding to the nearest ring and then the
// nearest longitude never errs by more than eps.
//
// 16 bits: eps = 0.562432 degrees and N_phi = 227 give exactly 65536 codes (checked in
// smith_test; 0.562431 gives 65538 and 0.562433 gives 65534, so eps is pinned to 6 digits).
// Guaranteed max error 0.5624 degrees for the paper's rounding encoder; the registry's smith16
// uses the nearest encoder (ring_code.h), like fs264-nearest, so the two compare as tables.
// Odd N_phi puts a ring on the equator: the stored hemisphere is rows 113 .. 226.
#pragma once

#include <memory>

#include "povcodec/codecs/ring_code.h"

namespace povcodec {

inline constexpr int kSmith16Rings = 227;
inline constexpr double kSmith16EpsDeg = 0.562432;

RingTable smithRingTable(int nPhi, double epsDeg);
const RingCode& smith16RingCode();

// smith16: nearest encoder, double hemisphere table.
std::unique_ptr<DirectionCodec> makeSmith16Codec();

}  // namespace povcodec
