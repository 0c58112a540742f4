// The surface `povcodec render` estimates photon light on: a flat rectangle with an optional
// analytic bump field. Modelled no further than the bundled scenes need (their floors are planes).
//
// Geometry: the rectangle corner + s u/|u| + t v/|v|, 0 <= s <= |u|, 0 <= t <= |v|; u and v
// perpendicular. Image column i and row j (of W x H) sample its centre at s = (i + 0.5) |u| / W,
// t = (j + 0.5) |v| / H: row 0 runs along u from the corner, rows step along v.
//
// Normals, as POV-Ray keeps two of them at every intersection (Trace::ComputePhotonDiffuseLight,
// docs/format.md, "What POV-Ray does with the direction when it renders"):
//  - raw normal n: the plane's, unperturbed. POV-Ray's Lambert compensation 1/clamp(n.d, 0.1, 1)
//    uses it. It must point to the side the photons arrive on (POV-Ray turns the normal toward
//    the viewer, who looks at the lit side).
//  - layer normal N: n perturbed by the bump field, as a `normal { }` block perturbs it in
//    POV-Ray; the surface itself stays flat. The Lambert term N.d and the back-side cutoff use it.
// Bump field: height h(s, t) = A sin(2 pi f s) sin(2 pi f t) (an egg crate; f in cycles per unit
// length), N = normalize(n - dh/ds u^ - dh/dt v^). Its steepest slope is 2 pi f A.
// Without the bump N = n, and for every photon with n.d >= 0.1 the Lambert term and the
// compensation cancel exactly: on a flat diffuse receiver the direction does not matter at all.
#pragma once

#include <optional>

#include "povcodec/error.h"
#include "povcodec/vec3.h"

namespace povcodec {

struct BumpField {
  double amplitude = 0;  // A, length units
  double frequency = 1;  // f, cycles per unit length (> 0)
};

struct Receiver {
  Vec3 corner;                    // the rectangle corner at image row 0, column 0
  Vec3 u;                         // edge along an image row (column 0 -> W), non-zero
  Vec3 v;                         // edge down the image (row 0 -> H), perpendicular to u
  Vec3 normal;                    // raw normal, any non-zero length, perpendicular to u and v
  std::optional<BumpField> bump;  // none: N = n everywhere
};

// Perpendicularity is checked on the unit vectors to this tolerance.
inline constexpr double kReceiverTolerance = 1e-6;

// The range of a receiver's lengths: every component of corner, u and v and the bump amplitude
// at most POV-Ray's BOUND_HUGE (2e10, configbackend.h: the half-extent it gives an unbounded
// object, beyond any finite scene's surfaces), the edges u and v and the bump's period 1/F at
// least its EPSILON (1e-10, the length it takes for zero). Within them every length, point and
// slope the renderer forms is finite (the steepest slope 2 pi F A at most about 1.3e21); outside
// them a receiver renders as nothing (an edge of 1e200 puts every pixel centre at infinity).
// The normal is only a direction (normalized() scales before squaring): any finite non-zero one.
inline constexpr double kReceiverMaxCoordinate = 2e10;
inline constexpr double kReceiverMinLength = 1e-10;

// Every fault as a one-line message naming the field (the Error's path is left empty for the
// caller to fill): non-finite numbers, a length outside the range above, zero vectors, u not
// perpendicular to v, the normal not perpendicular to both, a non-positive bump frequency.
Result<void> checkReceiver(const Receiver& r);

// A checked receiver in the form the renderer evaluates: unit axes and normal, edge lengths.
struct ReceiverFrame {
  Vec3 corner, uUnit, vUnit, normal;  // normal: unit raw normal
  double uLength = 0, vLength = 0;
  double amplitude = 0, frequency = 0;  // amplitude 0: no bump
};
ReceiverFrame receiverFrame(const Receiver& r);  // r must pass checkReceiver

// The point at (s, t) (distances along the unit axes from the corner) and its layer normal.
Vec3 receiverPoint(const ReceiverFrame& f, double s, double t);
Vec3 layerNormal(const ReceiverFrame& f, double s, double t);

// The centre of pixel (column, row) of a width x height image, as (s, t).
inline double pixelS(const ReceiverFrame& f, int column, int width) {
  return (column + 0.5) * f.uLength / width;
}
inline double pixelT(const ReceiverFrame& f, int row, int height) {
  return (row + 0.5) * f.vLength / height;
}

}  // namespace povcodec
