// The exact truth of a test scene: where every stored photon's direction must point.
//
// A scene is a point light, optionally seen through ONE flat mirror (scenes/*.pov with a
// NAME.truth.json beside them; the CLI parses that file, the core stays dependency-free).
// A photon's stored direction points from its landing point p back toward where its last
// segment started (docs/format.md):
//   no mirror:  d = normalize(L - p)
//   mirror:     d = normalize(L' - p),  L' = L - 2 ((L - M) . n) n   (n the unit plane normal,
//               M any point of the plane): the light's mirror image, from which every
//               reflected ray appears to come.
// The model cannot explain a photon when the geometry is degenerate or the photon could not
// have come that way; trueDirection() then says why instead of returning a direction.
#pragma once

#include <optional>
#include <string_view>

#include "povcodec/expected.h"
#include "povcodec/vec3.h"

namespace povcodec {

struct Plane {
  Vec3 point;   // any point on the plane
  Vec3 normal;  // either orientation, any non-zero length
};

struct SceneModel {
  Vec3 light;                   // the point light
  std::optional<Plane> mirror;  // the one flat mirror every photon came off, if any
};

// Why a photon has no true direction under the model.
enum class Unexplained {
  nonFinite,         // NaN or infinite coordinates in the model or the photon
  degenerateMirror,  // the mirror's normal is zero
  lightOnMirror,     // the light lies in the mirror's plane: it reflects nothing
  onMirror,          // the photon lies in the mirror's plane: it cannot tell which side
  behindMirror,      // the photon is on the far side of the mirror from the light
  atSource,          // the photon sits on the (image of the) light: no direction
};
std::string_view unexplainedName(Unexplained why);

// "In the plane" and "at the source" mean closer than this fraction of the coordinates' size
// |L| + |M| + |p| (|M| = 0 without a mirror; |a| = largest component of a): about what double
// rounding of the differences can already hide.
inline constexpr double kSceneTolerance = 1e-9;

// The unit direction the photon at p must have stored (pointing back toward the light or its
// mirror image), or why the model cannot explain it. Used like an optional:
// `if (auto d = trueDirection(m, p)) use(*d); else count(d.error());`
povcodec::Expected<Vec3, Unexplained> trueDirection(const SceneModel& model, Vec3 p);

}  // namespace povcodec
