// Horizon safety (horizon.h): the direction set and the count.
#include "povcodec/analysis/horizon.h"

#include <algorithm>
#include <cmath>

namespace povcodec {

std::vector<Vec3> horizonDirections(size_t count, double bandDeg) {
  count += count & 1;
  const double yMax = std::sin(bandDeg / kDegPerRad);
  const double golden = (std::sqrt(5.0) - 1) / 2;
  std::vector<Vec3> v(count);
  for (size_t i = 0; i < count; ++i) {
    const double y = yMax * ((2.0 * double(i) + 1) / double(count) - 1);
    const double h = std::sqrt(1 - y * y);
    const double f = double(i) * golden, lng = 2 * kPi * (f - std::floor(f));
    v[i] = {h * std::cos(lng), y, h * std::sin(lng)};
  }
  return v;
}

double elevationDeg(Vec3 d) {
  return std::atan2(d.y, std::hypot(d.x, d.z)) * kDegPerRad;
}

void HorizonSafety::add(Vec3 input, Vec3 decoded, uint64_t count) {
  if (input.y == 0) return;
  const double e = std::fabs(elevationDeg(input));
  if (!(e < bandDeg)) return;
  directions += count;
  const bool zero = decoded.y == 0;
  const bool wrong = !zero && (decoded.y > 0) != (input.y > 0);
  if (zero) zeroY += count;
  if (wrong) wrongSide += count;
  if (zero || wrong) reachDeg = std::max(reachDeg, e);
}

void HorizonSafety::merge(const HorizonSafety& o) {
  directions += o.directions;
  zeroY += o.zeroY;
  wrongSide += o.wrongSide;
  reachDeg = std::max(reachDeg, o.reachDeg);
}

HorizonSafety horizonSafety(const DirectionCodec& codec, double bandDeg, size_t count) {
  const std::vector<Vec3> in = horizonDirections(count, bandDeg);
  constexpr size_t kChunk = size_t{1} << 14;
  std::vector<uint32_t> codes(kChunk);
  std::vector<Vec3> out(kChunk);
  HorizonSafety s;
  s.bandDeg = bandDeg;
  for (size_t first = 0; first < in.size(); first += kChunk) {
    const size_t n = std::min(kChunk, in.size() - first);
    codec.encodeMany(std::span(in).subspan(first, n), std::span(codes).first(n));
    codec.decodeMany(std::span(codes).first(n), std::span(out).first(n));
    for (size_t i = 0; i < n; ++i) s.add(in[first + i], out[i]);
  }
  return s;
}

}  // namespace povcodec
