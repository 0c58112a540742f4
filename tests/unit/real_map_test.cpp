// Maps written by the real POV-Ray (the render_scenes fixture renders scenes/*.pov into
// POVCODEC_SCENE_MAPS). For the light + one mirror scenes every photon's direction is known
// exactly (scenes/NAME.truth.json, SceneModel), and POV-Ray's legacy encoding of that truth
// must reproduce every stored theta and phi byte: this pins the legacy encoder to POV-Ray's.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "povcodec/codecs/legacy.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/render/scene_model.h"

namespace povcodec {
namespace {

std::string mapPath(const std::string& scene) {
  return std::string(POVCODEC_SCENE_MAPS) + "/" + scene + ".ph";
}

struct RealMap {
  std::vector<PhotonRecord> surface, media;
  Endian endian = Endian::little;
};

// Reads a fixture map whole; fails the test (with the reason) when it cannot.
RealMap readRealMap(const std::string& scene) {
  RealMap out;
  const std::string path = mapPath(scene);
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << path << " is missing: run the render_scenes CTest fixture "
                  << "(bash tests/render_scenes.sh scenes " << POVCODEC_SCENE_MAPS << ")";
    return out;
  }
  auto reader = MapReader::open(path);
  if (!reader) {
    ADD_FAILURE() << reader.error().describe();
    return out;
  }
  out.endian = reader->layout().endian;
  std::vector<PhotonRecord> buffer(4096);
  for (;;) {
    auto chunk = reader->next(buffer);
    if (!chunk) {
      ADD_FAILURE() << chunk.error().describe();
      return out;
    }
    if (chunk->count == 0) break;
    auto& dst = chunk->section == Section::surface ? out.surface : out.media;
    dst.insert(dst.end(), buffer.begin(), buffer.begin() + chunk->count);
  }
  return out;
}

Vec3 vec3(const nlohmann::json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

// scenes/NAME.truth.json: {"light": [x,y,z], "mirror": {"point": [..], "normal": [..]}}
SceneModel readTruth(const std::string& scene) {
  const std::string path = std::string(POVCODEC_SOURCE_DIR) + "/scenes/" + scene + ".truth.json";
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  const auto j = nlohmann::json::parse(in);
  SceneModel m{vec3(j.at("light")), std::nullopt};
  if (j.contains("mirror")) {
    m.mirror = Plane{vec3(j.at("mirror").at("point")), vec3(j.at("mirror").at("normal"))};
  }
  return m;
}

struct TruthCheck {
  size_t photons = 0;
  std::map<Unexplained, size_t> unexplained;
  size_t thetaMismatches = 0, phiMismatches = 0;
  std::set<int> thetaCodes, phiCodes;
  std::vector<std::string> firstMismatches;  // at most 5, for the failure message
};

TruthCheck checkAgainstTruth(const SceneModel& model, const RealMap& map) {
  TruthCheck c;
  for (const auto* section : {&map.surface, &map.media}) {
    for (const PhotonRecord& r : *section) {
      ++c.photons;
      float loc[3];
      photonLocation(r, map.endian, loc);
      const Vec3 p{loc[0], loc[1], loc[2]};  // the stored float location, exactly, in double
      const auto truth = trueDirection(model, p);
      if (!truth) {
        ++c.unexplained[truth.error()];
        continue;
      }
      const LegacyAngles expected = legacyEncodeAngles(*truth);
      const auto theta = static_cast<int8_t>(r.direction[0]);  // byte 17
      const auto phi = static_cast<int8_t>(r.direction[1]);    // byte 18
      c.thetaMismatches += expected.theta != theta;
      c.phiMismatches += expected.phi != phi;
      if ((expected.theta != theta || expected.phi != phi) && c.firstMismatches.size() < 5) {
        c.firstMismatches.push_back(
            "photon at (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
            std::to_string(p.z) + ") stores theta " + std::to_string(theta) + " phi " +
            std::to_string(phi) + ", truth encodes as " + std::to_string(expected.theta) + " " +
            std::to_string(expected.phi));
      }
      c.thetaCodes.insert(theta);
      c.phiCodes.insert(phi);
    }
  }
  return c;
}

void expectAllExplainedAndReproduced(const std::string& scene, const TruthCheck& c) {
  EXPECT_GE(c.photons, 1000u) << scene << ": the fixture map is unexpectedly small";
  for (const auto& [why, n] : c.unexplained) {
    ADD_FAILURE() << scene << ": " << n << " photons unexplained: " << unexplainedName(why);
  }
  for (const std::string& m : c.firstMismatches) ADD_FAILURE() << scene << ": " << m;
  EXPECT_EQ(c.thetaMismatches, 0u) << scene << " of " << c.photons << " photons";
  EXPECT_EQ(c.phiMismatches, 0u) << scene << " of " << c.photons << " photons";
}

TEST(RealMap, MirrorTruthReproducesEveryLegacyByte) {
  const RealMap map = readRealMap("mirror");
  EXPECT_TRUE(map.media.empty());
  expectAllExplainedAndReproduced("mirror", checkAgainstTruth(readTruth("mirror"), map));
}

TEST(RealMap, PoleTruthReproducesEveryLegacyByte) {
  const TruthCheck c = checkAgainstTruth(readTruth("pole"), readRealMap("pole"));
  expectAllExplainedAndReproduced("pole", c);
  // The scene does what it is for: everything within a few cells of -Y, the last cell
  // included, and every longitude.
  ASSERT_FALSE(c.thetaCodes.empty());
  EXPECT_EQ(*c.thetaCodes.begin(), -63);
  EXPECT_LE(*c.thetaCodes.rbegin(), -55);
  EXPECT_EQ(c.phiCodes.size(), 253u);
}

TEST(RealMap, PoleUpTruthReproducesEveryLegacyByte) {
  const TruthCheck c = checkAgainstTruth(readTruth("pole_up"), readRealMap("pole_up"));
  expectAllExplainedAndReproduced("pole_up", c);
  ASSERT_FALSE(c.thetaCodes.empty());
  EXPECT_EQ(*c.thetaCodes.rbegin(), 63);
  EXPECT_GE(*c.thetaCodes.begin(), 55);
  EXPECT_EQ(c.phiCodes.size(), 253u);
}

TEST(RealMap, GrazingTruthReproducesEveryLegacyByte) {
  const TruthCheck c = checkAgainstTruth(readTruth("grazing"), readRealMap("grazing"));
  expectAllExplainedAndReproduced("grazing", c);
  // Just above the equator, down to the double-width code 0, and across the -X seam.
  ASSERT_FALSE(c.thetaCodes.empty());
  EXPECT_EQ(*c.thetaCodes.begin(), 0);
  EXPECT_LE(*c.thetaCodes.rbegin(), 20);
  EXPECT_TRUE(c.phiCodes.contains(126));
  EXPECT_TRUE(c.phiCodes.contains(-126));
  EXPECT_GE(c.phiCodes.size(), 60u);
}

// The check can fail: a light moved by 1 mm, or the wrong scene's truth, is caught.
TEST(RealMap, WrongTruthIsCaught) {
  const RealMap map = readRealMap("mirror");
  SceneModel moved = readTruth("mirror");
  moved.light.x += 0.001;
  const TruthCheck c = checkAgainstTruth(moved, map);
  EXPECT_GT(c.thetaMismatches + c.phiMismatches, 10u);
  EXPECT_TRUE(c.unexplained.empty());

  // pole_up's mirror is pole's ceiling (y = 12): pole's photons all lie in that plane.
  const TruthCheck other = checkAgainstTruth(readTruth("pole_up"), readRealMap("pole"));
  EXPECT_EQ(other.unexplained.at(Unexplained::onMirror), other.photons);
}

TEST(RealMap, MediaMapFillsBothSections) {
  const RealMap map = readRealMap("media");
  EXPECT_GE(map.surface.size(), 500u);
  EXPECT_GE(map.media.size(), 1000u);
}

TEST(RealMap, GlassCausticMapHasOnlySurfacePhotons) {
  const RealMap map = readRealMap("glass_caustic");
  EXPECT_GE(map.surface.size(), 1000u);
  EXPECT_TRUE(map.media.empty());
}

}  // namespace
}  // namespace povcodec
