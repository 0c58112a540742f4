// Horizon safety (issue 28): whether a scheme keeps a direction near the horizon on the side of
// it that the direction came from.
//
// POV-Ray's surface gather (Trace::ComputePhotonDiffuseLight, docs/format.md) drops a photon
// whose decoded direction d has N.d below a small epsilon: on a floor (N = +Y) a photon that
// arrived from just above the horizon but decodes to y <= 0 is lost, and the floor renders
// darker where light skims it. A scheme with a code row at latitude 0 (legacy's theta byte 0,
// the first tuned16 table's row 121) decodes every direction within half a row of the horizon
// to exactly y = 0; a rounding grid with a level on y = 0 (oct24's fold, |u| + |v| = 1) does it
// in a thinner band, and may round across it.
//
// The measure: of directions whose elevation (angle to the plane y = 0) is below bandDeg and
// not zero, the share whose decoded direction has y = 0 or y of the other sign. Every scheme of
// this project has its pole on Y (codec.h), so the pole axis's equator plane is the horizon;
// a scheme with another pole would be measured on its own equator as well.
//
// The directions (horizonDirections): a spherical Fibonacci set (Keinert et al. 2015) confined
// to the band, uniform in area: y_i = sin(band) (2 (i + 1/2) / n - 1), longitude i times the
// golden ratio. Deterministic; no y is 0 (n even, the set is symmetric about y = 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "povcodec/codec.h"
#include "povcodec/vec3.h"

namespace povcodec {

inline constexpr double kHorizonBandDeg = 1.0;
inline constexpr size_t kHorizonDirections = size_t{1} << 18;

// `count` (made even) directions with 0 < |elevation| < bandDeg, unit length.
std::vector<Vec3> horizonDirections(size_t count = kHorizonDirections,
                                    double bandDeg = kHorizonBandDeg);

struct HorizonSafety {
  double bandDeg = kHorizonBandDeg;
  uint64_t directions = 0;  // inputs in the band (y != 0)
  uint64_t zeroY = 0;       // decoded to y == 0 exactly
  uint64_t wrongSide = 0;   // decoded to y of the other sign
  double reachDeg = 0;      // largest elevation of an input that failed; 0 when none did

  uint64_t failures() const { return zeroY + wrongSide; }
  double share() const { return directions ? double(failures()) / double(directions) : 0; }
  // Counts one input (any finite non-zero vector; outside the band or with y == 0 it is not
  // counted) and its decoded direction.
  void add(Vec3 input, Vec3 decoded, uint64_t count = 1);
  void merge(const HorizonSafety& other);
};

// The elevation of d above (> 0) or below (< 0) the horizon y = 0, degrees.
double elevationDeg(Vec3 d);

// `codec` on horizonDirections(count, bandDeg), in batches.
HorizonSafety horizonSafety(const DirectionCodec& codec, double bandDeg = kHorizonBandDeg,
                            size_t count = kHorizonDirections);

}  // namespace povcodec
