// Deterministic direction sets for measuring codecs: the same seed and count give the same
// directions on every run and every thread count (a fixed splitmix64 generator, no
// std::*_distribution, whose output the C++ standard leaves to the library).
//
//  - uniform: uniform on the sphere (Archimedes: y uniform in [-1, 1], longitude uniform).
//  - poles:   a point light seen in one horizontal mirror, as scenes/pole.pov and pole_up.pov
//             make: the stored direction is d = normalize(L' - p), the mirrored light L' at
//             height 20 above (or below) the receiving plane, the landing points p uniform on a
//             disc of radius 20 tan 7 degrees there, centred 0.15 off the light's axis. So every
//             direction is within about 7 degrees of a pole, with all longitudes: half near +Y
//             (a floor lit from above), half near -Y (a ceiling lit from below).
//  - equator: a point light at height 1 over a plane, as scenes/grazing.pov makes: landing
//             points uniform in area on the annulus 3 <= r <= 43 around the light's foot, all
//             longitudes (so both sides of the -X seam). Latitudes atan(1 / r): 1.3 to 18.4
//             degrees, a tenth under 1.4 degrees; half mirrored below the equator (a ceiling).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "povcodec/vec3.h"

namespace povcodec {

enum class DirectionSet { uniform, poles, equator };

inline constexpr std::array<DirectionSet, 3> kDirectionSets = {
    DirectionSet::uniform, DirectionSet::poles, DirectionSet::equator};

std::string_view directionSetName(DirectionSet set);
std::optional<DirectionSet> parseDirectionSet(std::string_view name);

// count unit directions of the set; a different seed gives an independent sample.
std::vector<Vec3> makeDirections(DirectionSet set, size_t count, uint64_t seed = 1);

// A small deterministic generator (splitmix64), for tests and benchmarks that need their own.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

 private:
  uint64_t state_;
};

// A uniform random unit direction.
Vec3 uniformDirection(SplitMix64& rng);

}  // namespace povcodec
