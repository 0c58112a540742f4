#include "povcodec/codecs/legacy.h"

#include <algorithm>
#include <cmath>

namespace povcodec {

namespace {

constexpr double kStep = kPi / 127.0;  // one code step, radians

// C's (signed char) of a value already known to lie within -128..127: truncation toward zero.
int8_t truncateToChar(double v) {
  return static_cast<int8_t>(static_cast<int>(v));
}

// Middle of the truncation cell of `code`, in code units. Cells are [k, k+1) for k > 0,
// (k-1, k] for k < 0 and (-1, 1) for 0, clipped to |angle| <= limit (63.5 for theta: pi/2;
// 127 for phi: pi).
double cellCentre(int code, double limit) {
  if (code == 0) return 0;
  const double k = std::abs(code);
  const double mid = (k + 1 > limit) ? (k + limit) / 2 : k + 0.5;
  return code > 0 ? mid : -mid;
}

}  // namespace

LegacyAngles legacyEncodeAngles(Vec3 d) {
  if (!isEncodable(d)) return {0, 0};
  // POV-Ray encodes a vector it has just normalised; renormalising a unit vector would move
  // it by an ulp and can cross a truncation edge, so only non-unit input is normalised.
  if (std::fabs(dot(d, d) - 1.0) > 1e-12) d = normalized(d);
  const double r = std::min(1.0, std::sqrt(d.x * d.x + d.z * d.z));
  double phi = r > 0 ? std::acos(std::clamp(d.x / r, -1.0, 1.0)) : 0.0;
  if (d.z < 0) phi = -phi;
  double theta = std::acos(r);
  if (d.y < 0) theta = -theta;
  // Same operation order as POV-Ray: (angle * 127.0) / M_PI, then truncation.
  return {truncateToChar(theta * 127.0 / kPi), truncateToChar(phi * 127.0 / kPi)};
}

namespace {

// The decoded angle of one byte, radians; -128 (never written) reads as -127.
double decodedTheta(int8_t code, LegacyDecode how) {
  const int t = std::max<int>(code, -127);
  return how == LegacyDecode::edge ? t * kStep : cellCentre(t, 63.5) * kStep;
}

double decodedPhi(int8_t code, LegacyDecode how) {
  const int p = std::max<int>(code, -127);
  return how == LegacyDecode::edge ? p * kStep : cellCentre(p, 127.0) * kStep;
}

}  // namespace

Vec3 legacyDecodeAngles(LegacyAngles a, LegacyDecode how) {
  const double theta = decodedTheta(a.theta, how), phi = decodedPhi(a.phi, how);
  const double c = std::cos(theta);
  return {c * std::cos(phi), std::sin(theta), c * std::sin(phi)};
}

LegacyCodec::LegacyCodec(LegacyDecode how) : how_(how) {
  for (int b = 0; b < 256; ++b) {
    const auto code = static_cast<int8_t>(static_cast<uint8_t>(b));
    const double theta = decodedTheta(code, how), phi = decodedPhi(code, how);
    cosTheta_[b] = std::cos(theta);
    sinTheta_[b] = std::sin(theta);
    cosPhi_[b] = std::cos(phi);
    sinPhi_[b] = std::sin(phi);
  }
}

bool LegacyCodec::producesCode(uint32_t code) const {
  if (code > 0xffff) return false;
  const LegacyAngles a = legacyAngles(code);
  return a.theta >= -63 && a.theta <= 63 && a.phi >= -127;  // +-127 only on the -X seam
}

std::string LegacyCodec::name() const {
  return how_ == LegacyDecode::edge ? "legacy-edge" : "legacy-centre";
}

std::string LegacyCodec::summary() const {
  return how_ == LegacyDecode::edge
             ? "POV-Ray 3.7 truncated lat/long bytes, POV-Ray's own decode (cell edge)"
             : "POV-Ray 3.7 truncated lat/long bytes, decoded at the truncation cell's centre";
}

ErrorBound LegacyCodec::maxError() const {
  const double c = std::cos(kStep);
  return {std::acos(c * c) * kDegPerRad, true,
          "corner of the double-width cell at theta = phi = 0"};
}

}  // namespace povcodec
