// The truth model of the test scenes: exact directions, the law of reflection, and every
// photon the model refuses to explain.
#include "povcodec/render/scene_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

namespace povcodec {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expectNear(Vec3 a, Vec3 b, double tol = 1e-15) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// A light at height 8 over a mirror in y = 0, as in scenes/pole.pov.
SceneModel poleScene() {
  return {{0, 8, 0}, Plane{{0, 0, 0}, {0, 1, 0}}};
}

TEST(SceneModel, NoMirrorPointsBackAtTheLight) {
  const SceneModel m{{1, 5, -2}, std::nullopt};
  auto d = trueDirection(m, {4, 1, 10});
  ASSERT_TRUE(d);
  expectNear(*d, normalized(Vec3{-3, 4, -12}));  // 3-4-12-13
  expectNear(*d, {-3.0 / 13, 4.0 / 13, -12.0 / 13});
}

TEST(SceneModel, MirrorPointsBackAtTheMirroredLight) {
  // The image of (0, 8, 0) in y = 0 is (0, -8, 0).
  auto above = trueDirection(poleScene(), {0, 12, 0});
  ASSERT_TRUE(above);
  expectNear(*above, {0, -1, 0});
  auto off = trueDirection(poleScene(), {3, 12, 4});
  ASSERT_TRUE(off);
  expectNear(*off, normalized(Vec3{-3, -20, -4}));
}

TEST(SceneModel, TiltedMirrorImage) {
  // Mirror x = z through the origin, light at (2, 1, 0): its image is (0, 1, 2).
  const SceneModel m{{2, 1, 0}, Plane{{0, 0, 0}, {1, 0, -1}}};
  auto d = trueDirection(m, {5, 1, 1});
  ASSERT_TRUE(d);
  expectNear(*d, normalized(Vec3{-5, 0, 1}));
}

TEST(SceneModel, NormalLengthOrientationAndPlanePointDoNotMatter) {
  const Vec3 light{2.1, 1.4, -1.3}, point{-0.2, 3.0, 0.4}, normal{0.35, -1.0, 0.25};
  const Vec3 p{-2.5, 0, 5.5};
  auto ref = trueDirection({light, Plane{point, normal}}, p);
  ASSERT_TRUE(ref);
  const Vec3 along = cross(normal, Vec3{1, 0, 0});  // a direction within the plane
  for (const Plane& other : {Plane{point, -3.0 * normal}, Plane{point, 1e-200 * normal},
                             Plane{point, 1e200 * normal}, Plane{point + 7.0 * along, normal}}) {
    auto d = trueDirection({light, other}, p);
    ASSERT_TRUE(d);
    expectNear(*d, *ref, 1e-14);
  }
}

// For random scenes: the ray from the light to the mirror point q and on to p obeys the law
// of reflection, and -d is the reflected ray's direction.
TEST(SceneModel, ObeysTheLawOfReflection) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 light{u(rng), u(rng), u(rng)}, m{u(rng), u(rng), u(rng)};
    const Vec3 n = normalized(Vec3{u(rng), u(rng), u(rng)});
    const Vec3 p{u(rng), u(rng), u(rng)};
    auto d = trueDirection({light, Plane{m, n}}, p);
    const double sl = dot(light - m, n), sp = dot(p - m, n);
    if ((sl > 0) != (sp > 0)) {
      ASSERT_FALSE(d);
      EXPECT_EQ(d.error(), Unexplained::behindMirror);
      continue;
    }
    ASSERT_TRUE(d);
    EXPECT_NEAR(length(*d), 1, 1e-15);
    // q: where the line from p along d meets the plane.
    const double t = -sp / dot(*d, n);
    ASSERT_GT(t, 0);
    const Vec3 q = p + t * *d;
    const Vec3 incident = normalized(q - light);
    const Vec3 reflected = incident - (2 * dot(incident, n)) * n;
    expectNear(reflected, -1.0 * *d, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(SceneModel, PhotonBehindTheMirrorIsUnexplained) {
  auto d = trueDirection(poleScene(), {1, -3, 2});
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error(), Unexplained::behindMirror);
  // Same with the normal flipped: the side is the light's, not the normal's.
  auto flipped = trueDirection({{0, 8, 0}, Plane{{0, 0, 0}, {0, -1, 0}}}, {1, -3, 2});
  ASSERT_FALSE(flipped);
  EXPECT_EQ(flipped.error(), Unexplained::behindMirror);
  // And a light below, photon above.
  auto below = trueDirection({{0, -8, 0}, Plane{{0, 0, 0}, {0, 1, 0}}}, {1, 3, 2});
  ASSERT_FALSE(below);
  EXPECT_EQ(below.error(), Unexplained::behindMirror);
}

TEST(SceneModel, PhotonInTheMirrorPlaneIsUnexplained) {
  for (const Vec3 p : {Vec3{0, 0, 0}, Vec3{5, 0, -3}, Vec3{1e6, 1e-10, 0}}) {
    auto d = trueDirection(poleScene(), p);
    ASSERT_FALSE(d);
    EXPECT_EQ(d.error(), Unexplained::onMirror);
  }
  // Just off the plane, beyond the tolerance, it is explained.
  EXPECT_TRUE(trueDirection(poleScene(), {5, 1e-6, -3}));
}

TEST(SceneModel, LightInTheMirrorPlaneIsUnexplained) {
  const SceneModel m{{3, 0, 1}, Plane{{0, 0, 0}, {0, 1, 0}}};
  auto d = trueDirection(m, {0, 5, 0});
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error(), Unexplained::lightOnMirror);
}

TEST(SceneModel, ZeroNormalIsADegenerateMirror) {
  auto d = trueDirection({{0, 8, 0}, Plane{{0, 0, 0}, {0, 0, 0}}}, {0, 5, 0});
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error(), Unexplained::degenerateMirror);
}

TEST(SceneModel, PhotonAtTheLightIsUnexplained) {
  const SceneModel m{{1, 2, 3}, std::nullopt};
  auto d = trueDirection(m, {1, 2, 3});
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error(), Unexplained::atSource);
  EXPECT_TRUE(trueDirection(m, {1, 2, 3.001}));
}

TEST(SceneModel, NonFiniteInputIsUnexplained) {
  const Plane mirror{{0, 0, 0}, {0, 1, 0}};
  const SceneModel cases[] = {
      {{kNaN, 8, 0}, mirror},
      {{0, kInf, 0}, mirror},
      {{0, 8, 0}, Plane{{0, kNaN, 0}, {0, 1, 0}}},
      {{0, 8, 0}, Plane{{0, 0, 0}, {0, kInf, 0}}},
      {{0, 8, 0}, Plane{{0, 0, 0}, {kNaN, 1, 0}}},
  };
  for (const SceneModel& m : cases) {
    auto d = trueDirection(m, {0, 5, 0});
    ASSERT_FALSE(d);
    EXPECT_EQ(d.error(), Unexplained::nonFinite);
  }
  for (const Vec3 p : {Vec3{kNaN, 1, 0}, Vec3{0, -kInf, 0}}) {
    auto d = trueDirection(poleScene(), p);
    ASSERT_FALSE(d);
    EXPECT_EQ(d.error(), Unexplained::nonFinite);
    auto plain = trueDirection({{0, 8, 0}, std::nullopt}, p);
    ASSERT_FALSE(plain);
    EXPECT_EQ(plain.error(), Unexplained::nonFinite);
  }
}

TEST(SceneModel, LargeAndSmallScenesWork) {
  // Scaling the whole scene changes nothing: no overflow, no false "in the plane".
  for (double s : {1e-150, 1e-20, 1.0, 1e20, 1e150}) {
    auto d =
        trueDirection({s * Vec3{0, 8, 0}, Plane{s * Vec3{0, 0, 0}, {0, 1, 0}}}, s * Vec3{3, 12, 4});
    ASSERT_TRUE(d) << s;
    expectNear(*d, normalized(Vec3{-3, -20, -4}), 1e-14);
  }
}

TEST(SceneModel, EveryReasonHasItsOwnName) {
  std::set<std::string> names;
  for (Unexplained why :
       {Unexplained::nonFinite, Unexplained::degenerateMirror, Unexplained::lightOnMirror,
        Unexplained::onMirror, Unexplained::behindMirror, Unexplained::atSource}) {
    const std::string n(unexplainedName(why));
    EXPECT_FALSE(n.empty());
    EXPECT_TRUE(names.insert(n).second) << n;
  }
}

}  // namespace
}  // namespace povcodec
