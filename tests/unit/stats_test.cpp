// mapStats (stats.h) against figures computed here independently, photon by photon: on
// synthetic maps with known codes (made here, named as synthetic) and on the real POV-Ray
// mirror map with its exact truth.
#include "povcodec/analysis/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/format/map_reader.h"
#include "test_util.h"

namespace povcodec {
namespace {

using test::TempDir;

PhotonRecord legacyPhoton(Vec3 loc, int theta, int phi) {
  PhotonRecord r{};
  r.loc[0] = static_cast<float>(loc.x);
  r.loc[1] = static_cast<float>(loc.y);
  r.loc[2] = static_cast<float>(loc.z);
  r.rgbe[3] = 128;
  writeDirectionCode(DirectionScheme::legacy,
                     legacyCode({static_cast<int8_t>(theta), static_cast<int8_t>(phi)}), r);
  return r;
}

std::string writeMap(const TempDir& dir, const std::string& name,
                     const std::vector<PhotonRecord>& surface,
                     const std::vector<PhotonRecord>& media = {}) {
  const std::string path = dir.file(name);
  test::writeBytes(path, test::syntheticMapBytes(surface, media));
  return path;
}

// Figures of one band, accumulated here photon by photon.
struct Expected {
  uint64_t photons = 0;
  double sum = 0, sumSq = 0, max = 0;
  std::set<uint32_t> codes;
  void add(double e, uint32_t code) {
    ++photons;
    sum += e;
    sumSq += e * e;
    max = std::max(max, e);
    codes.insert(code);
  }
};

// 10-degree bands, [lo, hi), a latitude within 1e-5 degrees below an edge on it (as stats.h).
size_t band10(Vec3 d) {
  const double lat = std::asin(std::clamp(d.y, -1.0, 1.0)) * 180 / kPi;
  return std::min<size_t>(17, static_cast<size_t>(std::floor((lat + 90 + 1e-5) / 10)));
}

void expectBand(const BandStats& got, const Expected& want, size_t band) {
  SCOPED_TRACE("band " + std::to_string(band));
  ASSERT_EQ(got.error.photons, want.photons);
  EXPECT_EQ(got.codesUsed, want.codes.size());
  if (!want.photons) return;
  EXPECT_NEAR(got.error.meanDeg(), want.sum / want.photons, 1e-12);
  EXPECT_NEAR(got.error.rmsDeg(), std::sqrt(want.sumSq / want.photons), 1e-12);
  EXPECT_NEAR(got.error.maxDeg, want.max, 1e-12);
}

TEST(Stats, Entropy) {
  EXPECT_DOUBLE_EQ(entropyBits({1, 1, 2, 4}), 1.75);
  EXPECT_EQ(entropyBits({0, 5, 0}), 0);
  EXPECT_EQ(entropyBits({}), 0);
  EXPECT_DOUBLE_EQ(entropyBits(std::vector<uint64_t>(256, 3)), 8);
}

// A synthetic legacy map, no truth: the reference is each photon's centre-decoded code, and the
// figures for "converting to FS264" and "to legacy" are recomputed here one photon at a time.
TEST(Stats, HistogramFiguresMatchAPhotonByPhotonComputation) {
  TempDir dir;
  std::vector<PhotonRecord> surface, media;
  // Codes with multiplicities 1, 1, 2, 4: entropy 1.75 bits exactly.
  surface.push_back(legacyPhoton({0, 0, 0}, 40, 10));
  surface.push_back(legacyPhoton({0, 0, 0}, -63, -126));
  for (int i = 0; i < 2; ++i) surface.push_back(legacyPhoton({0, 0, 0}, 0, 0));
  for (int i = 0; i < 4; ++i) media.push_back(legacyPhoton({0, 0, 0}, 12, -77));
  const std::string path = writeMap(dir, "synthetic-known-codes.ph", surface, media);

  StatsOptions o;
  o.against = {DirectionScheme::fs264, DirectionScheme::legacy};
  auto r = mapStats(path, o);
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->surface, 4u);
  EXPECT_EQ(r->media, 4u);
  EXPECT_EQ(r->measured, 8u);
  EXPECT_EQ(r->distinctCodes, 4u);
  EXPECT_DOUBLE_EQ(r->entropyBits, 1.75);
  EXPECT_DOUBLE_EQ(r->entropySurfaceBits, 1.5);
  EXPECT_DOUBLE_EQ(r->entropyMediaBits, 0);
  EXPECT_EQ(r->reference, "legacy-centre");
  EXPECT_TRUE(r->excluded.empty());
  ASSERT_EQ(r->comparisons.size(), 2u);
  EXPECT_EQ(r->comparisons[0].comparison.label(), "fs264-nearest");
  EXPECT_EQ(r->comparisons[1].comparison.label(), "legacy-centre");

  std::vector<Expected> fs(18), legacy(18);
  for (const auto* section : {&surface, &media})
    for (const PhotonRecord& p : *section) {
      const LegacyAngles a{static_cast<int8_t>(p.direction[0]),
                           static_cast<int8_t>(p.direction[1])};
      const Vec3 ref = legacyDecodeAngles(a, LegacyDecode::centre);
      const uint16_t f = fs264Encode(ref);
      fs[band10(ref)].add(angleDeg(ref, fs264Decode(f)), f);
      legacy[band10(ref)].add(0, legacyCode(a));  // legacy to legacy: the codes as they are
    }
  for (size_t b = 0; b < 18; ++b) {
    expectBand(r->comparisons[0].bands[b], fs[b], b);
    expectBand(r->comparisons[1].bands[b], legacy[b], b);
  }

  // Codes available per band: every defined code, by its decoded latitude.
  std::vector<uint64_t> fsAvail(18), legacyAvail(18);
  for (uint32_t c = 0; c < 65536; ++c) ++fsAvail[band10(fs264Decode(static_cast<uint16_t>(c)))];
  for (int t = -63; t <= 63; ++t)
    for (int p = -126; p <= 126; ++p)
      ++legacyAvail[band10(legacyDecodeAngles({static_cast<int8_t>(t), static_cast<int8_t>(p)},
                                              LegacyDecode::centre))];
  for (size_t b = 0; b < 18; ++b) {
    EXPECT_EQ(r->comparisons[0].bands[b].codesAvailable, fsAvail[b]) << b;
    EXPECT_EQ(r->comparisons[1].bands[b].codesAvailable, legacyAvail[b]) << b;
  }
  EXPECT_EQ(r->comparisons[0].codesAvailable, 65536u);
  EXPECT_EQ(r->comparisons[1].codesAvailable, 32131u);
  // The intrinsic floor beside each band is the scheme's (scheme_geometry.h).
  EXPECT_EQ(r->comparisons[0].bands[3].intrinsic.meanDeg,
            coderGeometry("fs264-nearest")->inRange(-60, -50).meanDeg);
}

// Sections, and legacy codes POV-Ray never writes (counted, decoded as documented).
TEST(Stats, SectionsAndUndefinedCodes) {
  TempDir dir;
  std::vector<PhotonRecord> surface = {legacyPhoton({0, 0, 0}, 100, 3),
                                       legacyPhoton({0, 0, 0}, 5, -128)};
  std::vector<PhotonRecord> media = {legacyPhoton({0, 0, 0}, 5, 5)};
  const std::string path = writeMap(dir, "synthetic-undefined-codes.ph", surface, media);
  StatsOptions o;
  o.media = false;
  auto r = mapStats(path, o);
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->surface, 2u);
  EXPECT_EQ(r->media, 0u);
  EXPECT_EQ(r->measured, 2u);
  EXPECT_EQ(r->undefinedCodes, 2u);
  o.media = true;
  o.surface = false;
  r = mapStats(path, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->measured, 1u);
  EXPECT_EQ(r->undefinedCodes, 0u);
}

// The scene model's exclusions: a light above a horizontal mirror; photons above it are
// explained, the rest counted by reason and left out of every figure.
TEST(Stats, ExcludesWhatTheModelCannotExplain) {
  TempDir dir;
  SceneModel model{{0, 5, 0}, Plane{{0, 0, 0}, {0, 2, 0}}};
  const float nan = std::nanf("");
  std::vector<PhotonRecord> surface = {legacyPhoton({1, 1, 1}, 40, 10),     // explained
                                       legacyPhoton({2, 3, -1}, 40, 10),    // explained
                                       legacyPhoton({1, -1, 1}, 40, 10),    // behind the mirror
                                       legacyPhoton({1, 0, 1}, 40, 10),     // in the mirror's plane
                                       legacyPhoton({nan, 1, 1}, 40, 10)};  // non-finite
  const std::string path = writeMap(dir, "synthetic-exclusions.ph", surface);
  StatsOptions o;
  o.truth = model;
  auto r = mapStats(path, o);
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->measured, 2u);
  std::map<Unexplained, uint64_t> excluded(r->excluded.begin(), r->excluded.end());
  EXPECT_EQ(excluded.size(), 3u);
  EXPECT_EQ(excluded[Unexplained::behindMirror], 1u);
  EXPECT_EQ(excluded[Unexplained::onMirror], 1u);
  EXPECT_EQ(excluded[Unexplained::nonFinite], 1u);
  for (const ComparisonStats& c : r->comparisons) EXPECT_EQ(c.overall.photons, 2u);
  // Every photon still counts in the code statistics.
  EXPECT_EQ(r->distinctCodes, 1u);
}

TEST(Stats, ComparisonOrderAndLabels) {
  TempDir dir;
  const std::string path = writeMap(dir, "synthetic-one.ph", {legacyPhoton({1, 1, 1}, 40, 10)});
  StatsOptions o;
  o.truth = SceneModel{{0, 5, 0}, std::nullopt};
  auto r = mapStats(path, o);
  ASSERT_TRUE(r);
  std::vector<std::string> labels;
  for (const auto& c : r->comparisons) labels.push_back(c.comparison.label());
  EXPECT_EQ(labels, (std::vector<std::string>{"stored legacy-edge", "stored legacy-centre",
                                              "transcoded fs264-nearest from legacy-edge",
                                              "transcoded fs264-nearest from legacy-centre",
                                              "fresh fs264-nearest"}));
  EXPECT_EQ(errorChannelName(r->comparisons[2].comparison),
            "transcoded.fs264-nearest.from.legacy-edge.error_deg");
  o.against = {DirectionScheme::legacy};
  r = mapStats(path, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->comparisons.size(), 2u);  // stored only: the map is legacy already
  o.truth.reset();
  o.against = {DirectionScheme::legacy, DirectionScheme::fs264, DirectionScheme::legacy};
  o.encoder = RingEncoder::seed;
  r = mapStats(path, o);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->comparisons.size(), 2u);
  EXPECT_EQ(r->comparisons[0].comparison.label(), "legacy-centre");
  EXPECT_EQ(r->comparisons[1].comparison.label(), "fs264-seed");
}

TEST(Stats, ImageOrientation) {
  const int h = 90, w = 180;
  EXPECT_EQ(imagePixel({0, 1, 0}, h), w / 2);                                   // +Y: top row
  EXPECT_EQ(imagePixel({0, -1, 0}, h) / w, static_cast<size_t>(h - 1));         // -Y: bottom row
  EXPECT_EQ(imagePixel({1, 0, 0}, h), static_cast<size_t>(h / 2 * w + w / 2));  // +X: centre
  EXPECT_EQ(imagePixel({0, 0, 1}, h) % w, static_cast<size_t>(3 * w / 4));      // +Z: lng 90
  EXPECT_EQ(imagePixel({0, 0, -1}, h) % w, static_cast<size_t>(w / 4));         // -Z: lng -90
  EXPECT_EQ(imagePixel({-1, 0, -1e-9}, h) % w, 0u);  // just past -X from -Z: the left edge
  EXPECT_EQ(imagePixel({-1, 0, 1e-9}, h) % w, static_cast<size_t>(w - 1));
  double total = 0;
  for (int row = 0; row < h; ++row) total += pixelSolidAngle(row, h) * w;
  EXPECT_NEAR(total, 4 * kPi, 1e-12);
}

// The image: per pixel the mean error of the photons there, and their density.
TEST(Stats, ImageFromAMap) {
  TempDir dir;
  const std::string path = writeMap(dir, "synthetic-image.ph",
                                    {legacyPhoton({0, 0, 0}, 0, 0), legacyPhoton({0, 0, 0}, 0, 0),
                                     legacyPhoton({0, 0, 0}, 40, 10)});
  StatsOptions o;
  o.against = {DirectionScheme::fs264};
  o.imageHeight = 18;
  auto r = mapStats(path, o);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->image);
  const ErrorImage& img = *r->image;
  EXPECT_EQ(img.width, 36);
  ASSERT_EQ(img.channels.size(), 2u);
  EXPECT_EQ(img.channels[0].name, "fs264-nearest.error_deg");
  EXPECT_EQ(img.channels[1].name, "photon_density");
  const Vec3 ref = legacyDecodeAngles({0, 0}, LegacyDecode::centre);
  const size_t px = imagePixel(ref, 18);
  EXPECT_FLOAT_EQ(img.channels[0].pixels[px],
                  static_cast<float>(angleDeg(ref, fs264Decode(fs264Encode(ref)))));
  EXPECT_FLOAT_EQ(img.channels[1].pixels[px], static_cast<float>(2 / pixelSolidAngle(9, 18)));
  double photons = 0;
  for (size_t i = 0; i < img.channels[1].pixels.size(); ++i)
    photons += img.channels[1].pixels[i] * pixelSolidAngle(static_cast<int>(i / 36), 18);
  EXPECT_NEAR(photons, 3, 1e-5);
}

// --- the real mirror map against its truth ---------------------------------------------------

std::string sceneMap(const std::string& scene) {
  return std::string(POVCODEC_SCENE_MAPS) + "/" + scene + ".ph";
}

// The truth file read here with nlohmann directly, and the mirrored light computed here:
// normalize(L' - p), L' = L - 2 ((L - M) . n) n with n the unit normal (scenes/mirror.pov).
struct MirrorTruth {
  Vec3 image;
  Vec3 at(Vec3 p) const { return normalized(image - p); }
};
MirrorTruth readMirrorTruth(const std::string& path) {
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in);
  auto v = [](const nlohmann::json& a) {
    return Vec3{a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
  };
  const Vec3 l = v(j["light"]), m = v(j["mirror"]["point"]);
  const Vec3 n = normalized(v(j["mirror"]["normal"]));
  return {l - (2 * dot(l - m, n)) * n};
}

TEST(Stats, TruthRowsMatchAPhotonByPhotonComputationOnTheMirrorMap) {
  const std::string path = sceneMap("mirror");
  if (!std::filesystem::exists(path))
    GTEST_FAIL() << path << " is missing: run the render_scenes CTest fixture";
  const std::string truthPath = std::string(POVCODEC_SOURCE_DIR) + "/scenes/mirror.truth.json";
  const MirrorTruth truth = readMirrorTruth(truthPath);
  {
    std::ifstream in(truthPath);
    const auto j = nlohmann::json::parse(in);
    auto v = [](const nlohmann::json& a) {
      return Vec3{a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
    };
    StatsOptions o;
    o.truth = SceneModel{v(j["light"]), Plane{v(j["mirror"]["point"]), v(j["mirror"]["normal"])}};
    auto r = mapStats(path, o);
    ASSERT_TRUE(r) << r.error().describe();

    // Photon by photon from the raw records: stored (both decodes), transcoded to FS264 from
    // each decode, and FS264 encoding the truth afresh.
    enum { storedEdge, storedCentre, transEdge, transCentre, fresh, kinds };
    std::vector<std::vector<Expected>> want(kinds, std::vector<Expected>(18));
    auto reader = MapReader::open(path);
    ASSERT_TRUE(reader);
    std::vector<PhotonRecord> buf(4096);
    uint64_t n = 0;
    for (;;) {
      auto chunk = reader->next(buf);
      ASSERT_TRUE(chunk);
      if (chunk->count == 0) break;
      for (size_t i = 0; i < chunk->count; ++i) {
        float loc[3];
        photonLocation(buf[i], reader->layout().endian, loc);
        const Vec3 t = truth.at({loc[0], loc[1], loc[2]});
        const LegacyAngles a{static_cast<int8_t>(buf[i].direction[0]),
                             static_cast<int8_t>(buf[i].direction[1])};
        const Vec3 edge = legacyDecodeAngles(a, LegacyDecode::edge);
        const Vec3 centre = legacyDecodeAngles(a, LegacyDecode::centre);
        const size_t b = band10(t);
        want[storedEdge][b].add(angleDeg(t, edge), legacyCode(a));
        want[storedCentre][b].add(angleDeg(t, centre), legacyCode(a));
        const uint16_t fe = fs264Encode(edge), fc = fs264Encode(centre), ff = fs264Encode(t);
        want[transEdge][b].add(angleDeg(t, fs264Decode(fe)), fe);
        want[transCentre][b].add(angleDeg(t, fs264Decode(fc)), fc);
        want[fresh][b].add(angleDeg(t, fs264Decode(ff)), ff);
        ++n;
      }
    }
    EXPECT_EQ(r->measured, n);
    EXPECT_TRUE(r->excluded.empty());
    ASSERT_EQ(r->comparisons.size(), static_cast<size_t>(kinds));
    for (int k = 0; k < kinds; ++k) {
      SCOPED_TRACE(r->comparisons[k].comparison.label());
      for (size_t b = 0; b < 18; ++b) expectBand(r->comparisons[k].bands[b], want[k][b], b);
    }
    // The figures for real maps: legacy transcoded with the centre decode near 0.57
    // mean, with POV-Ray's edge decode near 1.0; FS264 encoding the truth about 0.30.
    EXPECT_NEAR(r->comparisons[transCentre].overall.meanDeg(), 0.57, 0.02);
    EXPECT_NEAR(r->comparisons[transEdge].overall.meanDeg(), 1.0, 0.05);
    EXPECT_NEAR(r->comparisons[fresh].overall.meanDeg(), 0.302, 0.01);
    EXPECT_LE(r->comparisons[fresh].overall.maxDeg, coderGeometry("fs264-nearest")->maxErrorDeg);
  }
}

}  // namespace
}  // namespace povcodec
