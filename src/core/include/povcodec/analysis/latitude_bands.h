// Latitude bands: the rows of `stats`. A direction's latitude is asin(y) of the unit vector
// (Y is the pole, docs/format.md), -90 .. 90 degrees. Bands tile that range without gaps:
// band i is [lo, hi), the last one [lo, 90] so that the pole itself has a band.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "povcodec/vec3.h"

namespace povcodec {

struct LatitudeBand {
  double loDeg = -90;
  double hiDeg = 90;
};

inline constexpr double kBandEdgeToleranceDeg = 1e-5;

class LatitudeBands {
 public:
  // Equal bands of widthDeg from -90 up; widthDeg must divide 180 (10 and 5 are `stats`' own).
  static LatitudeBands uniform(double widthDeg);
  // Bands between consecutive edges: strictly ascending, -90 first and 90 last.
  static LatitudeBands fromEdges(std::vector<double> edgesDeg);
  // One band per FS264 row: row k holds the latitudes the seed's formula gives latCode k
  // (latCode = (int)((LatCount-1) * (lat/pi + 0.5) + 0.5)), so row 0 and the last row are the
  // half-height caps at the poles.
  static LatitudeBands fs264Rows();

  size_t size() const { return bands_.size(); }
  const LatitudeBand& operator[](size_t i) const { return bands_[i]; }
  std::span<const LatitudeBand> bands() const { return bands_; }

  // The band holding latDeg (values beyond +-90 go to the first or last band). A latitude within
  // kBandEdgeToleranceDeg below an edge counts as on it: whole FS264 rows lie exactly on
  // +-10, 30, 50, 70 degrees, and neither double rounding nor a float decode table (5e-8 rad,
  // 3e-6 degrees) may move them across.
  size_t bandOf(double latDeg) const;

 private:
  std::vector<LatitudeBand> bands_;
  std::vector<double> edges_;  // bands_.size() + 1 ascending
};

// Latitude of a unit direction in degrees; y is clamped so that rounding beyond 1 gives 90.
double latitudeDeg(Vec3 unit);

// Solid angle of the band between two latitudes, steradians: 2 pi (sin hi - sin lo).
double bandArea(double loDeg, double hiDeg);

}  // namespace povcodec
