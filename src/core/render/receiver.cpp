#include "povcodec/render/receiver.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace povcodec {

namespace {

bool finite(Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
bool zero(Vec3 a) {
  return a.x == 0 && a.y == 0 && a.z == 0;
}

std::string number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", v);
  return s;
}

}  // namespace

Result<void> checkReceiver(const Receiver& r) {
  const std::pair<const char*, Vec3> vectors[] = {
      {"corner", r.corner}, {"u", r.u}, {"v", r.v}, {"normal", r.normal}};
  for (const auto& [name, value] : vectors)
    if (!finite(value)) return fail("", std::string("\"") + name + "\" has a non-finite component");
  for (const auto& [name, value] : vectors) {
    if (name == std::string("normal")) continue;
    const double m =
        std::fmax(std::fabs(value.x), std::fmax(std::fabs(value.y), std::fabs(value.z)));
    if (m > kReceiverMaxCoordinate)
      return fail("", std::string("\"") + name + "\" has a component of magnitude " + number(m) +
                          "; receiver coordinates are at most " + number(kReceiverMaxCoordinate) +
                          " (POV-Ray's BOUND_HUGE)");
  }
  for (const auto& [name, value] : vectors)
    if (name != std::string("corner") && zero(value))
      return fail("", std::string("\"") + name + "\" is zero");
  for (const auto& [name, value] : {vectors[1], vectors[2]})
    if (!(length(value) >= kReceiverMinLength))
      return fail("", std::string("\"") + name + "\" is shorter than " +
                          number(kReceiverMinLength) + " (POV-Ray's EPSILON, its zero length)");
  const Vec3 u = normalized(r.u), v = normalized(r.v), n = normalized(r.normal);
  if (std::fabs(dot(u, v)) > kReceiverTolerance)
    return fail("", "\"u\" and \"v\" are not perpendicular");
  if (std::fabs(dot(n, u)) > kReceiverTolerance || std::fabs(dot(n, v)) > kReceiverTolerance)
    return fail("", "\"normal\" is not perpendicular to \"u\" and \"v\"");
  if (r.bump) {
    if (!std::isfinite(r.bump->amplitude)) return fail("", "\"bump.amplitude\" is not finite");
    if (std::fabs(r.bump->amplitude) > kReceiverMaxCoordinate)
      return fail("", "\"bump.amplitude\" is " + number(r.bump->amplitude) +
                          "; a bump's height is at most " + number(kReceiverMaxCoordinate) +
                          " (POV-Ray's BOUND_HUGE)");
    if (!std::isfinite(r.bump->frequency) || r.bump->frequency <= 0)
      return fail("", "\"bump.frequency\" must be a positive number");
    if (r.bump->frequency > 1 / kReceiverMinLength)
      return fail("", "\"bump.frequency\" is " + number(r.bump->frequency) + "; at most " +
                          number(1 / kReceiverMinLength) +
                          " (a period shorter than POV-Ray's EPSILON, 1e-10, is no bump)");
  }
  return {};
}

ReceiverFrame receiverFrame(const Receiver& r) {
  ReceiverFrame f;
  f.corner = r.corner;
  f.uUnit = normalized(r.u);
  f.vUnit = normalized(r.v);
  f.normal = normalized(r.normal);
  f.uLength = length(r.u);
  f.vLength = length(r.v);
  if (r.bump) {
    f.amplitude = r.bump->amplitude;
    f.frequency = r.bump->frequency;
  }
  return f;
}

Vec3 receiverPoint(const ReceiverFrame& f, double s, double t) {
  return f.corner + s * f.uUnit + t * f.vUnit;
}

Vec3 layerNormal(const ReceiverFrame& f, double s, double t) {
  if (f.amplitude == 0) return f.normal;
  // h = A sin(ws) sin(wt), w = 2 pi f: the surface n h(s, t) over the plane has the normal
  // n - dh/ds u^ - dh/dt v^ (u^, v^, n orthonormal).
  const double w = 2 * kPi * f.frequency;
  const double dhds = f.amplitude * w * std::cos(w * s) * std::sin(w * t);
  const double dhdt = f.amplitude * w * std::sin(w * s) * std::cos(w * t);
  return normalized(f.normal - dhds * f.uUnit - dhdt * f.vUnit);
}

}  // namespace povcodec
