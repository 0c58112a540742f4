// The surface photon gather (photon_gather.h): the kd-tree against a linear scan, POV-Ray's
// per-photon weight, the adaptive search and the automatic radius. Synthetic photons only.
#include "povcodec/render/photon_gather.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace povcodec {
namespace {

using Locations = std::vector<std::array<float, 3>>;

Locations randomLocations(size_t n, uint32_t seed, float flatY = NAN) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5, 5);
  Locations l(n);
  for (auto& p : l) p = {u(rng), std::isnan(flatY) ? u(rng) : flatY, u(rng)};
  return l;
}

// The reference: a linear scan with the same distance and the same rules.
Gathered scan(const Locations& l, Vec3 pt, const Vec3* normal, double size, int maxCount) {
  std::vector<std::pair<double, uint32_t>> in;
  for (uint32_t i = 0; i < l.size(); ++i) {
    const Vec3 v{l[i][0] - pt.x, l[i][1] - pt.y, l[i][2] - pt.z};
    double d2 = dot(v, v);
    if (normal) d2 += std::fabs(dot(*normal, v)) * d2 * 16;
    if (d2 < size * size) in.emplace_back(d2, i);
  }
  std::sort(in.begin(), in.end());
  Gathered g;
  g.radius = size;
  if (in.size() > static_cast<size_t>(maxCount)) {
    in.resize(maxCount);
    g.radius = std::sqrt(in.back().first);
  }
  for (const auto& e : in) g.photons.push_back(e.second);
  std::sort(g.photons.begin(), g.photons.end());
  return g;
}

TEST(PhotonTree, GathersExactlyWhatALinearScanFinds) {
  for (float flatY : {NAN, 0.0f}) {  // a volume, and all photons on one plane (as on a floor)
    const Locations l = randomLocations(5000, 7, flatY);
    const PhotonTree tree(l);
    ASSERT_EQ(tree.size(), l.size());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-6, 6);
    const Vec3 tilted = normalized({0.3, 1, -0.2});
    for (int q = 0; q < 200; ++q) {
      const Vec3 pt{u(rng), std::isnan(flatY) ? u(rng) : 0.0, u(rng)};
      for (const Vec3* normal : {static_cast<const Vec3*>(nullptr), &tilted})
        for (double size : {0.3, 1.0, 4.0})
          for (int maxCount : {1, 20, 100, 100000}) {
            Gathered got;
            tree.gather(pt, normal, size, maxCount, got);
            const Gathered want = scan(l, pt, normal, size, maxCount);
            ASSERT_EQ(got.photons, want.photons) << "query " << q << " size " << size;
            ASSERT_EQ(got.radius, want.radius);
          }
    }
  }
}

TEST(PhotonTree, BuiltOnSeveralThreadsItGathersTheSame) {
  const Locations l = randomLocations(60000, 3, 0.0f);  // large enough to build on threads
  const PhotonTree one(l, 1), four(l, 4);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int q = 0; q < 300; ++q) {
    const Vec3 pt{u(rng), 0, u(rng)};
    Gathered a, b;
    one.gather(pt, nullptr, 0.3, 100, a);
    four.gather(pt, nullptr, 0.3, 100, b);
    ASSERT_EQ(a.photons, b.photons);
    ASSERT_EQ(a.radius, b.radius);
  }
}

TEST(PhotonTree, DuplicateLocationsAndEmptyMaps) {
  const Locations same(300, {1.0f, 0.0f, 2.0f});
  const PhotonTree tree(same);
  Gathered g;
  tree.gather({1, 0, 2}, nullptr, 0.5, 100, g);
  EXPECT_EQ(g.photons.size(), 100u);
  EXPECT_EQ(g.radius, 0.0);  // 300 photons on the spot: the 100th nearest is at distance 0
  const PhotonTree empty(Locations{});
  empty.gather({0, 0, 0}, nullptr, 1.0, 100, g);
  EXPECT_TRUE(g.photons.empty());
  EXPECT_EQ(g.radius, 1.0);
}

// POV-Ray's search of the map's own tree (PhotonTree::mapOrder): records 0, 1, 2 are the tree
// whose node is record 1 (x = 0, split on x, the widest extent), record 0 its left half although
// it lies at x = 0.5, on the wrong side, as POV-Ray's inexact median selection leaves some.
// From x = 1 with size 0.8 the search sees the node 1 away and prunes the left half: record 0,
// 0.5 away, is missed, as POV-Ray misses it; the exact tree finds it.
TEST(PhotonTree, MapOrderMissesARecordOnTheWrongSideAsPovRayDoes) {
  const Locations l = {{0.5f, 0, 0}, {0, 0, 0}, {2, 0, 0}};
  Gathered g;
  PhotonTree::mapOrder(l).gather({1, 0, 0}, nullptr, 0.8, 10, g);
  EXPECT_TRUE(g.photons.empty());
  PhotonTree(l).gather({1, 0, 0}, nullptr, 0.8, 10, g);
  EXPECT_EQ(g.photons, std::vector<uint32_t>{0});
  // Searched from the left the node's plane is within the size: both find it.
  PhotonTree::mapOrder(l).gather({0.2, 0, 0}, nullptr, 0.8, 10, g);
  EXPECT_EQ(g.photons, (std::vector<uint32_t>{0, 1}));
  // A two-record range, which POV-Ray leaves unsorted: its node is the first record
  // ((0 + 1) >> 1 = 0), the second its right half although it lies left of it. From x = -0.1
  // the node is 1.1 away and the right half is pruned: record 1, 0.1 away, is missed.
  const Locations two = {{1, 0, 0}, {0, 0, 0}};
  PhotonTree::mapOrder(two).gather({-0.1, 0, 0}, nullptr, 0.5, 10, g);
  EXPECT_TRUE(g.photons.empty());
  PhotonTree(two).gather({-0.1, 0, 0}, nullptr, 0.5, 10, g);
  EXPECT_EQ(g.photons, std::vector<uint32_t>{1});
}

// POV-Ray's bounded heap (FullPQInsert): the first photon past maxCount replaces the farthest
// kept even when it is farther. maxCount 1 from x = 0.45 over x = 0.1, 0.5, 0.9 (the node 0.5
// seen first, 0.05 away): the next one in range, 0.1 (0.35 away), takes its place, and r = 0.35.
TEST(PhotonTree, MapOrderKeepsPovRaysFirstHeapReplacement) {
  const Locations l = {{0.1f, 0, 0}, {0.5f, 0, 0}, {0.9f, 0, 0}};
  Gathered g;
  PhotonTree::mapOrder(l).gather({0.45, 0, 0}, nullptr, 1.0, 1, g);
  EXPECT_EQ(g.photons, std::vector<uint32_t>{0});
  EXPECT_NEAR(g.radius, 0.35, 1e-6);
  PhotonTree(l).gather({0.45, 0, 0}, nullptr, 1.0, 1, g);
  EXPECT_EQ(g.photons, std::vector<uint32_t>{1});
  EXPECT_NEAR(g.radius, 0.05, 1e-6);
}

// On records that are an exact tree in POV-Ray's layout (sorted along x: every node between its
// halves), mapOrder gathers what a linear scan finds whenever fewer than maxCount are in range
// (no heap replacement), and keeps maxCount photons with r from the farthest of them otherwise.
TEST(PhotonTree, MapOrderOnAnExactTreeGathersWhatTheScanFinds) {
  Locations l = randomLocations(3000, 7, 0.0f);
  for (auto& p : l) p[1] = 0, p[2] *= 1e-3f;  // x the widest axis of every range
  std::sort(l.begin(), l.end());
  const PhotonTree tree = PhotonTree::mapOrder(l);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int k = 0; k < 200; ++k) {
    const Vec3 pt{u(rng), 0, 0};
    Gathered g;
    tree.gather(pt, nullptr, 0.01, 100, g);
    const Gathered want = scan(l, pt, nullptr, 0.01, 100);
    if (want.photons.size() < 100) {
      EXPECT_EQ(g.photons, want.photons);
      EXPECT_EQ(g.radius, want.radius);
    }
    tree.gather(pt, nullptr, 1.0, 100, g);
    ASSERT_EQ(g.photons.size(), 100u);
    double farthest = 0;
    for (uint32_t i : g.photons)
      farthest = std::max(farthest, std::hypot(l[i][0] - pt.x, static_cast<double>(l[i][2])));
    EXPECT_NEAR(g.radius, farthest, 1e-6);
  }
}

TEST(SurfacePhotonWeight, PovRaysLambertTermCompensationAndCutoff) {
  const Vec3 up{0, 1, 0};
  // Flat receiver: N = n, so N.d / clamp(n.d, 0.1, 1) = 1 for every n.d >= 0.1.
  for (double elevationDeg : {6.0, 20.0, 45.0, 89.0}) {
    const double e = elevationDeg / kDegPerRad;
    EXPECT_NEAR(surfacePhotonWeight(up, up, {std::cos(e), std::sin(e), 0}), 1.0, 1e-15);
  }
  // Below n.d = 0.1 the compensation stops at 10x: weight = 10 N.d.
  const Vec3 grazing = normalized({1, 0.05, 0});
  EXPECT_NEAR(surfacePhotonWeight(up, up, grazing), 10 * grazing.y, 1e-15);
  // Back side of the layer normal (N.d < EPSILON): skipped.
  EXPECT_EQ(surfacePhotonWeight(up, up, {0, -1, 0}), 0.0);
  EXPECT_EQ(surfacePhotonWeight(up, up, {1, 0, 0}), 0.0);
  // Perturbed layer normal: the Lambert term on N, the compensation on the raw n.
  const Vec3 layer = normalized({0.2, 1, 0});
  const Vec3 d = normalized({-1, 1, 0.5});
  EXPECT_NEAR(surfacePhotonWeight(up, layer, d), dot(layer, d) / dot(up, d), 1e-15);
  // A photon the bump turns away from, though it hits the plane's front side.
  const Vec3 steep = normalized({5, 1, 0});
  EXPECT_EQ(surfacePhotonWeight(up, steep, normalized({-1, 0.1, 0})), 0.0);
}

TEST(GatherAdaptive, GrowsTheSearchWhenTooFewPhotonsAreFound) {
  // 10 photons within 1 of the origin, 20 more between 2 and 3: the first search (radius 1)
  // finds 10 < 20, the second (radius 1 + 2 x 1 = 3) finds 30, fewer than minExpandCount (35),
  // so POV-Ray keeps it whatever the density.
  Locations l;
  for (int i = 0; i < 10; ++i) {
    const double a = 2 * kPi * i / 10;
    l.push_back({static_cast<float>(0.5 * std::cos(a)), 0, static_cast<float>(0.5 * std::sin(a))});
  }
  for (int i = 0; i < 20; ++i) {
    const double a = 2 * kPi * i / 20;
    l.push_back({static_cast<float>(2.5 * std::cos(a)), 0, static_cast<float>(2.5 * std::sin(a))});
  }
  const PhotonTree tree(l);
  GatherSettings s;
  Gathered g, scratch;
  gatherAdaptive(tree, {0, 0, 0}, {0, 1, 0}, 1.0, s, g, scratch);
  EXPECT_EQ(g.photons.size(), 30u);
  EXPECT_EQ(g.radius, 3.0);
  // One search only: the first result stands.
  s.steps = 1;
  gatherAdaptive(tree, {0, 0, 0}, {0, 1, 0}, 1.0, s, g, scratch);
  EXPECT_EQ(g.photons.size(), 10u);
  EXPECT_EQ(g.radius, 1.0);
  // Enough photons at once: no second search.
  s.steps = 2;
  s.minCount = 5;
  gatherAdaptive(tree, {0, 0, 0}, {0, 1, 0}, 1.0, s, g, scratch);
  EXPECT_EQ(g.photons.size(), 10u);
}

TEST(AutoGatherRadius, UniformGridGivesTheHundredPhotonRadius) {
  // A 200 x 200 grid of spacing 0.1 (density 100 per unit area). Away from the edges the 100
  // nearest lie within about sqrt(100 / (pi 100)) = 0.564; samples near the edge see a lower
  // density, and POV-Ray's rule then grows the radius by 1 + 20 x their share.
  Locations l;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) l.push_back({0.1f * i, 0, 0.1f * j});
  const PhotonTree tree(l);
  const double r = autoGatherRadius(tree, l, 100);
  EXPECT_GT(r, 0.5);
  EXPECT_LT(r, 0.564 * 21);
  EXPECT_EQ(r, autoGatherRadius(tree, l, 100));  // reproducible: no std::rand
  EXPECT_EQ(autoGatherRadius(PhotonTree(Locations{}), Locations{}, 100), 0.0);
}

}  // namespace
}  // namespace povcodec
