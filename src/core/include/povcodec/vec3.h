// Small double-precision 3-vector: POV-Ray's photon code computes directions in double (DBL).
#pragma once

#include <cmath>

namespace povcodec {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(double s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) {
  return std::sqrt(dot(a, a));
}

// Scales to unit length without overflow or underflow for any finite non-zero input
// (1e-300 and 1e300 both work): divide by the largest component first.
Vec3 normalized(Vec3 a);

// True when a direction can be encoded: every component finite and not all zero.
inline bool isEncodable(Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z) &&
         (a.x != 0 || a.y != 0 || a.z != 0);
}

// Angle between two directions in degrees, accurate for tiny angles: atan2(|a x b|, a.b)
// instead of acos(a.b), which loses all precision below about 1e-4 degrees.
double angleDeg(Vec3 a, Vec3 b);

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegPerRad = 180.0 / kPi;

}  // namespace povcodec
