#include "povcodec/render/scene_model.h"

#include <cmath>

namespace povcodec {

namespace {

bool finite(Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// Largest component: a size that cannot overflow, unlike length().
double magnitude(Vec3 a) {
  return std::fmax(std::fabs(a.x), std::fmax(std::fabs(a.y), std::fabs(a.z)));
}

}  // namespace

std::string_view unexplainedName(Unexplained why) {
  switch (why) {
    case Unexplained::nonFinite:
      return "non-finite coordinates";
    case Unexplained::degenerateMirror:
      return "mirror normal is zero";
    case Unexplained::lightOnMirror:
      return "light lies in the mirror plane";
    case Unexplained::onMirror:
      return "photon lies in the mirror plane";
    case Unexplained::behindMirror:
      return "photon behind the mirror";
    case Unexplained::atSource:
      return "photon at the light";
  }
  return "unknown";
}

povcodec::Expected<Vec3, Unexplained> trueDirection(const SceneModel& model, Vec3 p) {
  if (!finite(model.light) || !finite(p)) return povcodec::unexpected(Unexplained::nonFinite);
  Vec3 source = model.light;
  double scale = magnitude(model.light) + magnitude(p);
  if (model.mirror) {
    const Plane& m = *model.mirror;
    if (!finite(m.point) || !finite(m.normal)) return povcodec::unexpected(Unexplained::nonFinite);
    if (!isEncodable(m.normal)) return povcodec::unexpected(Unexplained::degenerateMirror);
    const Vec3 n = normalized(m.normal);
    scale += magnitude(m.point);
    const double tolerance = kSceneTolerance * scale;
    const double lightSide = dot(model.light - m.point, n);  // signed distances to the plane
    const double photonSide = dot(p - m.point, n);
    if (std::fabs(lightSide) <= tolerance) return povcodec::unexpected(Unexplained::lightOnMirror);
    if (std::fabs(photonSide) <= tolerance) return povcodec::unexpected(Unexplained::onMirror);
    // A reflected photon stays on the light's side: the mirror sends light back, not through.
    if ((lightSide > 0) != (photonSide > 0)) return povcodec::unexpected(Unexplained::behindMirror);
    source = model.light - (2 * lightSide) * n;
  }
  const Vec3 d = source - p;
  // With a mirror, source and p lie on opposite sides of the plane, so d is never tiny here.
  if (magnitude(d) <= kSceneTolerance * scale) return povcodec::unexpected(Unexplained::atSource);
  return normalized(d);
}

}  // namespace povcodec
