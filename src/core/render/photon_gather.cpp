#include "povcodec/render/photon_gather.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <utility>

namespace povcodec {

// ---- kd-tree -----------------------------------------------------------------------------------
// Implicit layout: the node of range [lo, hi) sits at mid, its left subtree in [lo, mid), its
// right in [mid + 1, hi). The exact tree puts mid at lo + (hi - lo) / 2; a map POV-Ray wrote has
// it at (lo + hi - 1) >> 1, its (first + last) / 2 (mapMid).

namespace {

size_t mapMid(size_t lo, size_t hi) {
  return lo + (hi - lo - 1) / 2;
}

}  // namespace

PhotonTree::PhotonTree(std::span<const std::array<float, 3>> locations, int threads) {
  nodes_.resize(locations.size());
  for (size_t i = 0; i < locations.size(); ++i)
    nodes_[i] = {{locations[i][0], locations[i][1], locations[i][2]}, static_cast<uint32_t>(i), 0};
  build(0, nodes_.size(), threads);
}

// The widest axis of [lo, hi)'s extent in float (as the map stores the locations), ties to the
// lower axis: POV-Ray's split (PhotonMap::sortAndSubdivide) and the exact tree's.
uint32_t PhotonTree::widestAxis(size_t lo, size_t hi) const {
  float mn[3], mx[3];
  for (int a = 0; a < 3; ++a) mn[a] = mx[a] = nodes_[lo].p[a];
  for (size_t i = lo + 1; i < hi; ++i)
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::min(mn[a], nodes_[i].p[a]);
      mx[a] = std::max(mx[a], nodes_[i].p[a]);
    }
  uint32_t axis = 0;
  for (uint32_t a = 1; a < 3; ++a)
    if (mx[a] - mn[a] > mx[axis] - mn[axis]) axis = a;
  return axis;
}

void PhotonTree::build(size_t lo, size_t hi, int threads) {
  while (hi - lo > 1) {
    const uint32_t axis = widestAxis(lo, hi);
    const size_t mid = lo + (hi - lo) / 2;
    // Ties broken by index: the tree, and so every result, is a function of the input alone.
    std::nth_element(nodes_.begin() + lo, nodes_.begin() + mid, nodes_.begin() + hi,
                     [axis](const Node& a, const Node& b) {
                       return a.p[axis] < b.p[axis] ||
                              (a.p[axis] == b.p[axis] && a.index < b.index);
                     });
    nodes_[mid].axis = axis;
    if (threads > 1 && mid - lo > 4096) {
      // The two halves are disjoint ranges: build the left one on a thread of its own.
      std::thread left([this, lo, mid, threads] { build(lo, mid, threads / 2); });
      build(mid + 1, hi, threads - threads / 2);
      left.join();
      return;
    }
    build(lo, mid, 1);
    lo = mid + 1;
  }
}

PhotonTree PhotonTree::mapOrder(std::span<const std::array<float, 3>> locations) {
  PhotonTree t;
  t.mapOrder_ = true;
  t.nodes_.resize(locations.size());
  for (size_t i = 0; i < locations.size(); ++i)
    t.nodes_[i] = {
        {locations[i][0], locations[i][1], locations[i][2]}, static_cast<uint32_t>(i), 0};
  t.assignMapAxes(0, t.nodes_.size());
  return t;
}

void PhotonTree::assignMapAxes(size_t lo, size_t hi) {
  while (hi - lo > 1) {
    const size_t mid = mapMid(lo, hi);
    nodes_[mid].axis = widestAxis(lo, hi);
    assignMapAxes(lo, mid);
    lo = mid + 1;
  }
}

struct PhotonTree::Search {
  const std::vector<Node>& nodes;
  double pt[3];
  Vec3 normal;
  bool flatten;
  double sizeSq;
  size_t maxCount;
  double bound;  // squared: sizeSq until more than maxCount photons were in range
  bool overflow = false;
  std::vector<std::pair<double, uint32_t>>& heap;  // max-heap on distance
  bool mapOrder = false;

  void visit(size_t lo, size_t hi) {
    while (lo < hi) {
      const size_t mid = mapOrder ? mapMid(lo, hi) : lo + (hi - lo) / 2;
      const Node& n = nodes[mid];
      const double delta = pt[n.axis] - n.p[n.axis];
      if (delta * delta < bound) consider(n);
      // Near side first; the far side only if the splitting plane is within the bound.
      size_t nearLo = lo, nearHi = mid, farLo = mid + 1, farHi = hi;
      if (delta >= 0) std::swap(nearLo, farLo), std::swap(nearHi, farHi);
      visit(nearLo, nearHi);
      if (!(delta * delta < bound)) return;
      lo = farLo;
      hi = farHi;
    }
  }

  void consider(const Node& n) {
    const double v[3] = {n.p[0] - pt[0], n.p[1] - pt[1], n.p[2] - pt[2]};
    double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (flatten) d2 += std::fabs(normal.x * v[0] + normal.y * v[1] + normal.z * v[2]) * d2 * 16;
    if (!(d2 < bound)) {
      if (d2 < sizeSq) overflow = true;  // in range but not among the nearest
      return;
    }
    if (heap.size() < maxCount) {
      heap.emplace_back(d2, n.index);
      std::push_heap(heap.begin(), heap.end());
      return;
    }
    // Full: a (maxCount + 1)-th photon in range. It replaces the farthest kept if nearer, and
    // from now on only photons nearer than the farthest kept can get in.
    // POV-Ray (FullPQInsert) replaces the farthest kept by any photon within the bound, which
    // the first time is the search size: that first one goes in even when it is farther.
    overflow = true;
    if (d2 < heap.front().first || mapOrder) {
      std::pop_heap(heap.begin(), heap.end());
      heap.back() = {d2, n.index};
      std::push_heap(heap.begin(), heap.end());
    }
    bound = heap.front().first;
  }
};

void PhotonTree::gather(Vec3 point, const Vec3* normal, double size, int maxCount,
                        Gathered& out) const {
  std::vector<std::pair<double, uint32_t>> heap;
  heap.reserve(maxCount > 0 ? maxCount : 0);
  Search s{nodes_,
           {point.x, point.y, point.z},
           normal ? *normal : Vec3{},
           normal != nullptr,
           size * size,
           static_cast<size_t>(std::max(maxCount, 0)),
           size * size,
           false,
           heap,
           mapOrder_};
  if (maxCount > 0) s.visit(0, nodes_.size());
  out.radius = s.overflow ? std::sqrt(heap.front().first) : size;
  out.photons.clear();
  for (const auto& h : heap) out.photons.push_back(h.second);
  std::sort(out.photons.begin(), out.photons.end());
}

// ---- POV-Ray's adaptive gather and automatic radius
// ----------------------------------------------

void gatherAdaptive(const PhotonTree& tree, Vec3 point, Vec3 layerNormal, double baseRadius,
                    const GatherSettings& settings, Gathered& out, Gathered& scratch) {
  const Vec3* flattenNormal = settings.flatten ? &layerNormal : nullptr;
  double size = baseRadius;
  tree.gather(point, flattenNormal, size, settings.maxCount, out);
  auto density = [](const Gathered& g) {
    return g.radius > 0 ? g.photons.size() / (g.radius * g.radius) : 0.0;
  };
  double prevDensity = density(out);
  if (prevDensity == 0) prevDensity = 1e-16;  // POV-Ray's guard against dividing by zero
  for (int step = 1;
       static_cast<int>(out.photons.size()) < settings.minCount && step < settings.steps;) {
    ++step;
    size += 2 * baseRadius;  // gatherRadStep = minGatherRad * 2
    tree.gather(point, flattenNormal, size, settings.maxCount, scratch);
    const double thisDensity = density(scratch);
    const int found = static_cast<int>(scratch.photons.size());
    if ((thisDensity - prevDensity) / prevDensity < settings.expandTolerance ||
        (found < settings.minExpandCount && found > 0)) {
      prevDensity = thisDensity == 0 ? 1e-16 : thisDensity;
      std::swap(out, scratch);
    } else {
      break;
    }
  }
}

double autoGatherRadius(const PhotonTree& tree, std::span<const std::array<float, 3>> locations,
                        int maxCount) {
  const size_t n = locations.size();
  if (n == 0 || maxCount <= 0) return 0;
  const size_t samples = std::clamp<size_t>(n / 20, 100, 1000);
  auto at = [&](size_t i) {
    const auto& p = locations[i * n / samples];
    return Vec3{p[0], p[1], p[2]};
  };
  Gathered g;
  double sum = 0;
  for (size_t i = 0; i < samples; ++i) {
    tree.gather(at(i), nullptr, 10000000.0, maxCount, g);
    // POV-Ray: a zero radius (maxCount photons on one spot) counts as the running average.
    sum += g.radius > 0 ? g.photons.size() / (kPi * g.radius * g.radius) : (i ? sum / i : 0);
  }
  const double average = sum / samples;
  if (!(average > 0)) return 0;
  double radius = std::sqrt(maxCount / (average * kPi));
  size_t sparse = 0;
  for (size_t i = 0; i < samples; ++i) {
    tree.gather(at(i), nullptr, radius, maxCount, g);
    if (!(g.radius > 0)) continue;
    const double density = g.photons.size() / (kPi * g.radius * g.radius);
    if (density < average * 0.7 && density > average * 0.05) ++sparse;
  }
  return radius * (1.0 + 20.0 * static_cast<double>(sparse) / samples);
}

}  // namespace povcodec
