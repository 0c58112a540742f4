// Adversarial inputs for every codec (`povcodec bench --stability`): the places where direction
// formulas divide by zero, take acos of 1 + epsilon, meet a seam or lose their sign.
//
// Families of valid input (finite, non-zero) and what each cell checks, for every input:
//  - the code is one the codec produces (producesCode(): below codeCount() for dense codes)
//    and below 2^bits(), the same on a second encode;
//  - the decode has unit length within 1e-6;
//  - the angular error (against the normalised input) is within maxError().maxDeg + 1e-7 deg.
// Families of invalid input (NaN, infinities, zero): the code equals invalidInputCode(), the same
// on a second encode, and decodes to a unit vector.
//
// Valid families:
//   poles     exactly +Y and -Y (with +0 and -0 in x and z)
//   pole-ulp  one ulp off each pole: y = 1 -+ ulp, or x or z = +-ulp(1), +-2^-1074
//   seam      x < 0 with z = +0 and z = -0 (the longitude seam at -X), at several latitudes
//   signed-0  every sign of zero: the six axes with each sign of their two zeros, and
//             (+-0.6, +-0.8) in each pair of components with a signed zero in the third
//   axes      the six axes, twelve edge and eight corner diagonals (octahedral face points)
//   tiny      directions scaled by 1e-30 and 1e-300
//   huge      directions scaled by 1e30, 1e300 and DBL_MAX
//   denormal  components that are subnormal (alone, or next to normal ones)
//   edges     generic cell edges: pairs of nearby random directions with different codes,
//             bisected down to adjacent doubles; both sides are checked (works for any codec)
//   cells     codec-specific boundaries, from a hook per kind of codec: octahedral rounding
//             ties, the fold and the axes of the square; spherical Fibonacci Voronoi corners
//             (the farthest points from any code); snorm8x3 rounding ties; legacy latitude and
//             longitude truncation edges; ring codes (fs264-*, fs12 .. fs24, smith16, tuned16)
//             their longitude edges (the seam too), row-to-row edges and cell corners, and for
//             the nearest encoders up to 2^16 codes Voronoi vertices; float3 its float rounding
//             ties. A codec without a hook has no inputs there ("-"); `bench --stability`
//             names such cells rather than call the matrix a pass.
//   random    uniform random directions (a baseline)
// Invalid families: nan, +inf, -inf, zero.
#pragma once

#include <string>
#include <vector>

#include "povcodec/analysis/bench.h"
#include "povcodec/error.h"

namespace povcodec {

struct StabilityFamily {
  std::string name;
  bool valid = true;  // valid input (checked against the bound) or invalid (checked for code)
  std::vector<Vec3> inputs;
};

// The families that do not depend on the codec (all but "edges" and "cells", whose inputs
// are made per codec), in matrix column order.
std::vector<StabilityFamily> genericStabilityFamilies();
// Every family name, in matrix column order.
std::vector<std::string> stabilityFamilyNames();

struct StabilityCell {
  size_t inputs = 0;  // 0: not applicable to this codec
  size_t failures = 0;
  double worstDeg = 0;  // largest angular error seen (valid families)
  std::string failure;  // the first failure: what and on which input
  bool pass() const { return failures == 0; }
  // "ok", "-" (not applicable) or a short reason ("err 2.1>2.0", "length", "range", ...).
  std::string brief() const;
};

struct StabilityRow {
  std::string codec;
  double lengthTolerance = 1e-6;     // the codec's DirectionCodec::lengthTolerance()
  std::vector<StabilityCell> cells;  // one per family, in stabilityFamilyNames() order
};

struct StabilityReport {
  std::vector<std::string> families;
  std::vector<bool> familyValid;
  std::vector<StabilityRow> rows;
  bool validInputsPass() const;
  bool allPass() const;
  // Valid-input cells with no inputs (a codec without a hook for that family), as
  // "codec: family"; allPass() says nothing about them.
  std::vector<std::string> notRun() const;
};

// The named codecs (empty: all of benchCodecNames()); an unknown name is an Error.
Result<StabilityReport> runStability(const std::vector<std::string>& codecs);
StabilityReport runStability(const std::vector<const BenchCodec*>& codecs);

// Codec-specific boundary directions for the "cells" family (empty when there is no hook).
std::vector<Vec3> cellBoundaryInputs(const BenchCodec& codec);

// Directions on both sides of cell edges, found by bisection (the "edges" family).
std::vector<Vec3> edgeInputs(const BenchCodec& codec, size_t pairs, uint64_t seed);

}  // namespace povcodec
