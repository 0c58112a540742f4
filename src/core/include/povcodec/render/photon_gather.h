// POV-Ray's surface photon gather, rebuilt from its description (docs/format.md; POV-Ray's
// PhotonGatherer::gatherPhotons / gatherPhotonsAdaptive, PhotonMap::setGatherOptions and
// Trace::ComputePhotonDiffuseLight): which photons a surface point sees, over what area, and
// how much each one counts.
//
// Which photons: the up-to-`maxCount` nearest within the search size, measured with POV-Ray's
// flattened distance d'^2 = |v|^2 (1 + 16 |N.v|) (v = photon - point, N the layer normal): a
// disc-like ellipsoid along the surface. The area divided by is pi r^2 with r = the search size,
// or, when more than maxCount photons were within it, the distance of the farthest one kept.
// Adaptive search (gatherPhotonsAdaptive): with fewer than minCount photons, search again with
// the size grown by 2 x the base radius (up to `steps` searches in all), keeping the larger
// search when the density count/r^2 changed by less than expandTolerance (relative) or it found
// between 1 and minExpandCount - 1 photons. Defaults are POV-Ray's (gather 20, 100;
// expand_thresholds 0.2, 35; two steps).
//
// Which tree: POV-Ray searches the kd-tree stored in the map (the record order; the loader does
// not rebuild it), whose inexact median selection leaves some records on the wrong side
// (povcodec info counts them): where the search prunes such a branch it misses a photon and
// takes a farther one, so r grows and the pixel darkens. Its bounded heap also lets the first
// photon beyond maxCount replace the farthest kept even when it is farther still
// (PhotonGatherer::FullPQInsert). PhotonTree::mapOrder searches the map's tree that way, as
// POV-Ray does; measured against the patched POV-Ray (README, render) it gives the same pixels
// to the precision of POV-Ray's OpenEXR file (half floats), where the exact tree was off by
// 0.31% RMSE and up to 7.6% in single pixels on the mirror scene's flat floor (each darker in
// POV-Ray). The PhotonTree(locations) constructor builds an exact tree and keeps exactly the
// maxCount nearest, the gather POV-Ray means to do: used where the records are not a tree
// POV-Ray built (synthetic photons, photons left out) or asked for (render --gather-tree exact).
// Where povcodec differs, on purpose:
//  - The automatic base radius (no `radius` given) follows setGatherOptions but samples evenly
//    spaced records instead of std::rand(), so it is reproducible; POV-Ray given the same
//    `radius` gathers the same photons.
// Neither depends on directions: every direction set (truth, each codec) is weighed over the
// very same photons and the same r, so any difference between them is the direction alone.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "povcodec/vec3.h"

namespace povcodec {

// POV-Ray's EPSILON (1e-10): the back-side cutoff N.d < EPSILON.
inline constexpr double kPovEpsilon = 1e-10;

// How much one photon of flux 1 adds before the division by the area, on a receiver with
// diffuse 1, brilliance 1, pigment 1 (Trace::ComputePhotonDiffuseLight, then ComputeDiffuseColour):
//   0                               when N.d < EPSILON (back side; no diffuse_back)
//   (N.d) / clamp(n.d, 0.1, 1)      otherwise: the Lambert term on the layer normal N times the
//                                   "lambertian compensation" 1 / clamp(n.d, 0.1, 1) on the raw
//                                   normal n ("limit to 10x - otherwise we get bright dots")
// n, N and d unit vectors; d the photon's decoded direction (toward where it came from).
inline double surfacePhotonWeight(Vec3 rawNormal, Vec3 layerNormal, Vec3 d) {
  const double cosLayer = dot(layerNormal, d);
  if (!(cosLayer >= kPovEpsilon)) return 0;
  double compensation = dot(rawNormal, d);
  if (compensation > 1) compensation = 1;
  if (!(compensation >= 0.1)) compensation = 0.1;
  return cosLayer / compensation;
}

struct GatherSettings {
  double radius = 0;  // POV-Ray's minGatherRad, scene units; <= 0: autoGatherRadius()
  int minCount = 20;  // photons { gather MIN, MAX }
  int maxCount = 100;
  int steps = 2;                 // searches at most (POV-Ray's gatherNumSteps)
  double expandTolerance = 0.2;  // photons { expand_thresholds TOLERANCE, MIN }
  int minExpandCount = 35;
  bool flatten = true;  // the ellipsoid distance (POV-Ray flattens surface gathers)
};

// The photons one gather found: indices into the locations the tree was built from, ascending
// (so sums over them do not depend on the tree's layout), and the radius r of the area pi r^2.
struct Gathered {
  double radius = 0;
  std::vector<uint32_t> photons;
};

// An exact, balanced kd-tree over photon locations (median split on the widest axis).
// Read-only after construction: any number of threads may gather from it at once.
class PhotonTree {
 public:
  PhotonTree() = default;
  // `threads` > 1 builds the top subtrees side by side; the tree is the same for any count.
  explicit PhotonTree(std::span<const std::array<float, 3>> locations, int threads = 1);
  // The tree the records already are, in a map POV-Ray wrote (format/kd_tree_check.h: the node
  // of the range [lo, hi] at (lo + hi) >> 1, split on the range's widest axis, X unless Y is
  // strictly wider, then Z unless strictly wider still), searched as POV-Ray searches it: the
  // order kept, the split axes recomputed from the extents (what the map's info bytes hold when
  // the tree check passes), and POV-Ray's heap replacement (header comment).
  static PhotonTree mapOrder(std::span<const std::array<float, 3>> locations);

  size_t size() const { return nodes_.size(); }

  // One search (POV-Ray's gatherPhotons): the up-to-maxCount nearest with flattened distance
  // below `size` (flatten: `normal` is N; nullptr: plain distance). out.radius as described
  // in the header comment.
  void gather(Vec3 point, const Vec3* normal, double size, int maxCount, Gathered& out) const;

 private:
  struct Node {
    float p[3];
    uint32_t index;  // into the original locations
    uint32_t axis;   // split axis 0..2
  };
  struct Search;
  void build(size_t lo, size_t hi, int threads);
  void assignMapAxes(size_t lo, size_t hi);
  uint32_t widestAxis(size_t lo, size_t hi) const;
  std::vector<Node> nodes_;
  bool mapOrder_ = false;  // POV-Ray's layout and heap (mapOrder) instead of the exact tree

 public:
  // Memory per photon (irradiance.h's renderPeakBytes counts it).
  static constexpr size_t kNodeBytes = sizeof(Node);
};

// gatherPhotonsAdaptive: `baseRadius` is minGatherRad, the step 2 x baseRadius.
void gatherAdaptive(const PhotonTree& tree, Vec3 point, Vec3 layerNormal, double baseRadius,
                    const GatherSettings& settings, Gathered& out, Gathered& scratch);

// POV-Ray's automatic minGatherRad (setGatherOptions): sample clamp(n / 20, 100, 1000) records
// (evenly spaced here); average density maxCount / (pi r^2) with r the distance to the
// maxCount-th nearest; radius sqrt(maxCount / (pi density)); then grown by 1 + 20 x the share of
// samples whose density at that radius is between 5% and 70% of the average. 0 for no photons.
double autoGatherRadius(const PhotonTree& tree, std::span<const std::array<float, 3>> locations,
                        int maxCount);

}  // namespace povcodec
