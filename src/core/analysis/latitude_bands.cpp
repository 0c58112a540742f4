#include "povcodec/analysis/latitude_bands.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "povcodec/codecs/fs264.h"

namespace povcodec {

LatitudeBands LatitudeBands::uniform(double widthDeg) {
  const double n = 180.0 / widthDeg;
  if (!(widthDeg > 0) || std::fabs(n - std::round(n)) > 1e-9)
    throw std::invalid_argument("band width must divide 180 degrees");
  std::vector<double> edges;
  const int count = static_cast<int>(std::round(n));
  for (int i = 0; i <= count; ++i) edges.push_back(-90.0 + 180.0 * i / count);
  return fromEdges(std::move(edges));
}

LatitudeBands LatitudeBands::fromEdges(std::vector<double> edgesDeg) {
  if (edgesDeg.size() < 2 || edgesDeg.front() != -90.0 || edgesDeg.back() != 90.0 ||
      !std::is_sorted(edgesDeg.begin(), edgesDeg.end(), std::less_equal<>()))
    throw std::invalid_argument("band edges must ascend strictly from -90 to 90");
  LatitudeBands b;
  for (size_t i = 0; i + 1 < edgesDeg.size(); ++i)
    b.bands_.push_back({edgesDeg[i], edgesDeg[i + 1]});
  b.edges_ = std::move(edgesDeg);
  return b;
}

LatitudeBands LatitudeBands::fs264Rows() {
  // The seed's latCode rounds (LatCount-1) * (lat/pi + 0.5): row edges halfway between rows.
  const Fs264Table& t = fs264Table();
  std::vector<double> edges = {-90.0};
  for (int r = 0; r + 1 < t.rowCount; ++r)
    edges.push_back((t.latitude[r] + t.latitude[r + 1]) / 2 * kDegPerRad);
  edges.push_back(90.0);
  return fromEdges(std::move(edges));
}

size_t LatitudeBands::bandOf(double latDeg) const {
  // The first edge above latDeg, among the inner edges: [lo, hi) bands, the last closed at 90.
  const auto inner = std::span(edges_).subspan(1, edges_.size() - 2);
  const double lat = latDeg + kBandEdgeToleranceDeg;
  return static_cast<size_t>(std::upper_bound(inner.begin(), inner.end(), lat) - inner.begin());
}

double latitudeDeg(Vec3 unit) {
  return std::asin(std::clamp(unit.y, -1.0, 1.0)) * kDegPerRad;
}

double bandArea(double loDeg, double hiDeg) {
  return 2 * kPi * (std::sin(hiDeg / kDegPerRad) - std::sin(loDeg / kDegPerRad));
}

}  // namespace povcodec
