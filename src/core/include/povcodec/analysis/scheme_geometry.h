// The intrinsic error of the map schemes' coders, from the geometry of their cells (what
// `povcodec scheme` tabulates and `stats` prints beside a map's figures as the floor no
// converter can beat). Which codes a scheme uses at all is code_space.h.
//
// A coder is a code space with one encoder and decoder, named as in the codec registry:
// legacy-edge and legacy-centre (POV-Ray's truncating encoder, two decoders), fs264-seed (the
// seed's rounding encoder), fs264-nearest (the closest code) and tuned16 (the closest code,
// the only tuned16 coder in the registry and the one convert writes; its rounding encoder,
// worst case Eseed = 0.5740 deg by tuned16.h, is no codec and nothing writes it), and oct12-rtn
// (oct24's, rows replaced by latitude strips: see CoderGeometry). A coder's
// cell for a code is the set of directions it encodes to that code; its intrinsic error at a
// direction is the angle between the direction and the decoded code. For each row of the code
// space:
//  - strip: the latitudes the row's cells cover. Truncation and rounding cells are exact
//    latitude/longitude rectangles; for the nearest encoder (Voronoi cells) the strip is the
//    rounding encoder's, halfway between rows, and the figures below are over that strip.
//  - max: the exact supremum of the error over the row's cells, from their geometry: the
//    farthest rectangle corner from the decoded point (truncation, rounding; a rectangle has
//    no interior maximum of the distance to a point), or the farthest Voronoi vertex (nearest).
//  - mean: the mean error over the row's cells, uniform directions. Rectangles: Gauss-Legendre
//    quadrature graded toward the decoded point (where the error has its cone), accurate to
//    about 1e-7 relative. Voronoi cells: exact in polar coordinates about the code: a cell is a
//    fan of triangles (code, vertex, next vertex), and over a triangle the integral of the
//    distance rho is the integral over the fan angle of sin R - R cos R, R the distance to the
//    far edge (Gauss-Legendre in the angle, where everything is smooth). Distances are from the
//    cell's site, the trig centre, which the codec's decoder matches to 5e-8 rad.
//    The max, by contrast, is to the codec's own decoded direction: tuned16's float table
//    gives 0.498411 where the trig centres give tuned16.h's 0.498409 (kTuned16MaxDeg), as
//    RingCode::exactMaxError has it for each decoder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "povcodec/analysis/code_space.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/vec3.h"

namespace povcodec {

struct RowGeometry {
  int row = 0;          // 0 .. rows-1 from the south pole up
  int rowCode = 0;      // legacy: the theta byte (-63..63); FS264: latCode (= row)
  double latDeg = 0;    // decoded latitude of the row's codes
  double latLoDeg = 0;  // the row's strip
  double latHiDeg = 0;
  uint32_t lngCount = 0;    // codes in the row
  uint32_t latBase = 0;     // codes in the rows below
  double cellAreaSr = 0;    // mean cell area: strip area / lngCount
  double maxErrorDeg = 0;   // exact supremum over the row's cells
  double meanErrorDeg = 0;  // over the strip, uniform directions
};

// The intrinsic error over a range of latitudes.
struct IntrinsicError {
  double meanDeg = 0;  // mean over the range's area, uniform directions
  double maxDeg = 0;   // supremum over the cells that meet the range
};

struct CoderGeometry {
  std::string codec;  // registry name: legacy-edge, legacy-centre, fs264-seed, fs264-nearest,
                      // tuned16
  DirectionScheme scheme = DirectionScheme::legacy;
  uint64_t codesDefined = 0;
  std::vector<RowGeometry> rows;
  double maxErrorDeg = 0;   // over the sphere
  double meanErrorDeg = 0;  // over the sphere, uniform directions
  // oct12-rtn (oct24): the rows are 1-degree latitude strips, not the scheme's own (octahedral
  // cells are not in rows); each strip's max is exact over the cells reaching into it, the means
  // are sampled, meanHow says how. Empty meanHow: means integrated as above.
  bool rowsAreLatitudeStrips = false;
  std::string meanHow;

  double utilisation() const { return static_cast<double>(codesDefined) / codeSpaceSize(scheme); }
  // Strips are weighted by their overlap with [loDeg, hiDeg] (the mean within a strip is taken
  // as uniform in latitude); the max is over every row whose strip meets the range.
  IntrinsicError inRange(double loDeg, double hiDeg) const;
};

// Built on first use and kept for the program's lifetime: the rows of legacy-edge,
// legacy-centre, fs264-nearest and tuned16 are tabulated from computeCoderGeometry
// (scheme_geometry_tables.h; computed they took 20 ms to 0.2 s each, paid by every `stats`),
// fs264-seed's and oct12-rtn's computed. nullptr for a codec name without known cell geometry.
const CoderGeometry* coderGeometry(std::string_view codecName);
// The same computed from the cells every time (fs264-nearest: about 0.2 s).
std::optional<CoderGeometry> computeCoderGeometry(std::string_view codecName);

// The coder that reads and writes scheme `s` by default: legacy-centre, fs264-nearest, tuned16.
std::string_view defaultCoder(DirectionScheme s);

// --- Rectangle cells, exposed for the tests -------------------------------------------------

// Directions with latLo <= lat <= latHi, lngLo <= lng <= lngHi (radians; lngHi - lngLo <= pi,
// or a whole circle for a polar cap decoded at its pole), all decoded to one unit vector.
struct LatLngCell {
  double latLo = 0, latHi = 0, lngLo = 0, lngHi = 0;
  Vec3 decoded;
};

Vec3 directionAt(double latRad, double lngRad);
double cellAreaSr(const LatLngCell& c);
// Supremum of the angle between the cell's points and its decoded point, degrees.
double cellMaxErrorDeg(const LatLngCell& c);
// Integral of that angle (degrees) over the cell's area (steradians).
double cellErrorIntegral(const LatLngCell& c);

}  // namespace povcodec
