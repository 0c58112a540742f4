#include "povcodec/vec3.h"

#include <algorithm>

namespace povcodec {

Vec3 normalized(Vec3 a) {
  const double m = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)});
  if (!(m > 0) || !std::isfinite(m)) return a;  // callers check isEncodable() first
  const Vec3 s{a.x / m, a.y / m, a.z / m};      // largest component now +-1: no over/underflow
  const double len = length(s);
  return {s.x / len, s.y / len, s.z / len};
}

double angleDeg(Vec3 a, Vec3 b) {
  return std::atan2(length(cross(a, b)), dot(a, b)) * kDegPerRad;
}

}  // namespace povcodec
