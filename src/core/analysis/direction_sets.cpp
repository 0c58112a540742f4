#include "povcodec/analysis/direction_sets.h"

#include <cmath>

namespace povcodec {

namespace {

// Uniform point on a disc of radius r (area-uniform: sqrt of a uniform radius fraction).
void discPoint(SplitMix64& rng, double r, double& a, double& b) {
  const double rho = r * std::sqrt(rng.uniform()), t = 2 * kPi * rng.uniform();
  a = rho * std::cos(t), b = rho * std::sin(t);
}

Vec3 poleDirection(SplitMix64& rng) {
  constexpr double kHeight = 20;
  const double radius = kHeight * std::tan(7 * kPi / 180);
  double a, b;
  discPoint(rng, radius, a, b);
  // L' - p, with L' on the axis through (0.13, -0.07) and p on the disc around it.
  const double sign = rng.next() & 1 ? 1.0 : -1.0;
  return normalized({0.13 - a, sign * kHeight, -0.07 - b});
}

Vec3 equatorDirection(SplitMix64& rng) {
  constexpr double kInner = 3, kOuter = 43;
  const double r = std::sqrt(kInner * kInner + (kOuter * kOuter - kInner * kInner) * rng.uniform());
  const double t = 2 * kPi * rng.uniform();
  const double sign = rng.next() & 1 ? 1.0 : -1.0;
  // The light at height 1 above the landing point's plane, r away horizontally.
  return normalized({-r * std::cos(t), sign * 1.0, -r * std::sin(t)});
}

}  // namespace

std::string_view directionSetName(DirectionSet set) {
  switch (set) {
    case DirectionSet::uniform:
      return "uniform";
    case DirectionSet::poles:
      return "poles";
    case DirectionSet::equator:
      return "equator";
  }
  return "?";
}

std::optional<DirectionSet> parseDirectionSet(std::string_view name) {
  for (DirectionSet s : kDirectionSets)
    if (directionSetName(s) == name) return s;
  return std::nullopt;
}

Vec3 uniformDirection(SplitMix64& rng) {
  const double y = 2 * rng.uniform() - 1, t = 2 * kPi * rng.uniform();
  const double r = std::sqrt((1 - y) * (1 + y));
  return {r * std::cos(t), y, r * std::sin(t)};
}

std::vector<Vec3> makeDirections(DirectionSet set, size_t count, uint64_t seed) {
  // Each set draws from its own stream, so adding a set never changes another's directions.
  SplitMix64 rng(seed * 0x100000001B3ull + uint64_t(set));
  std::vector<Vec3> out(count);
  for (Vec3& d : out) {
    switch (set) {
      case DirectionSet::uniform:
        d = uniformDirection(rng);
        break;
      case DirectionSet::poles:
        d = poleDirection(rng);
        break;
      case DirectionSet::equator:
        d = equatorDirection(rng);
        break;
    }
  }
  return out;
}

}  // namespace povcodec
