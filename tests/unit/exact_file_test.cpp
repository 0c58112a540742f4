// The exact-direction file (exact_file.h): round trip, every hostile file refused with its
// message, the tie to its map, and on the real POV-Ray mirror map a synthetic exact file (made
// here from the scene's truth model, named as synthetic) giving what --truth gives in stats,
// convert and render.
#include "povcodec/format/exact_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <random>

#include "povcodec/analysis/stats.h"
#include "povcodec/codec.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/trailer.h"
#include "povcodec/render/irradiance.h"
#include "test_util.h"

namespace povcodec {
namespace {

using test::TempDir;

std::vector<double> randomUnitTriples(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<double> xyz;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d = normalized({g(rng), g(rng), g(rng)});
    xyz.insert(xyz.end(), {d.x, d.y, d.z});
  }
  return xyz;
}

// The location CRC by its definition, independently of locationCrcUpdate: zlib's CRC-32 of
// bytes 0-11 of each record laid end to end.
uint32_t referenceLocationCrc(const std::vector<PhotonRecord>& surface,
                              const std::vector<PhotonRecord>& media) {
  std::vector<uint8_t> bytes;
  for (const auto* s : {&surface, &media})
    for (const PhotonRecord& r : *s) {
      const auto* p = reinterpret_cast<const uint8_t*>(&r);
      bytes.insert(bytes.end(), p, p + 12);
    }
  return crc32Update(0, bytes.data(), bytes.size());
}

// A synthetic map and its synthetic exact file (random unit directions), tied by the CRC.
struct SyntheticPair {
  std::string map, exact;
  std::vector<PhotonRecord> surface, media;
  std::vector<double> xyz;
};

SyntheticPair makeSyntheticPair(const TempDir& dir, size_t surface, size_t media) {
  SyntheticPair p;
  p.surface = test::syntheticRecords(surface, 1);
  p.media = test::syntheticRecords(media, 2);
  // Finite locations, so the map reads without warnings; any bytes would do for the CRC.
  for (auto* s : {&p.surface, &p.media})
    for (size_t i = 0; i < s->size(); ++i)
      for (int k = 0; k < 3; ++k) (*s)[i].loc[k] = static_cast<float>(i * 3 + k);
  p.map = dir.file("synthetic.ph");
  test::writeBytes(p.map, test::syntheticMapBytes(p.surface, p.media));
  p.xyz = randomUnitTriples(surface + media, 3);
  p.exact = dir.file("synthetic.exact");
  auto ok = writeExactFile(p.exact, static_cast<uint32_t>(surface), static_cast<uint32_t>(media),
                           referenceLocationCrc(p.surface, p.media), p.xyz);
  EXPECT_TRUE(ok.has_value()) << (ok ? "" : ok.error().describe());
  return p;
}

// Reads the whole map through ExactMatch, as stats, convert and render do.
Result<void> matchWholeMap(const ExactDirections& e, const std::string& map) {
  auto reader = MapReader::open(map);
  if (!reader) return povcodec::unexpected(reader.error());
  ExactMatch match(e, map);
  if (auto ok = match.start(reader->layout()); !ok) return ok;
  std::vector<PhotonRecord> buffer(7);  // small chunks: sections split over several
  for (;;) {
    auto chunk = reader->next(buffer);
    if (!chunk) return povcodec::unexpected(chunk.error());
    if (chunk->count == 0) break;
    auto d = match.next(*chunk, buffer);
    if (!d) return povcodec::unexpected(d.error());
  }
  return match.finish();
}

TEST(ExactFile, SyntheticRoundTripIsBitExactAndMatchesItsMap) {
  TempDir dir;
  const SyntheticPair p = makeSyntheticPair(dir, 100, 37);
  EXPECT_EQ(std::filesystem::file_size(p.exact), 32u + 24u * 137 + 4);
  auto e = readExactFile(p.exact);
  ASSERT_TRUE(e.has_value()) << e.error().describe();
  EXPECT_EQ(e->surfaceCount, 100u);
  EXPECT_EQ(e->mediaCount, 37u);
  EXPECT_EQ(e->locationCrc, referenceLocationCrc(p.surface, p.media));
  ASSERT_EQ(e->directions.size(), 137u);
  for (size_t i = 0; i < 137; ++i) {
    EXPECT_EQ(e->directions[i].x, p.xyz[3 * i]);
    EXPECT_EQ(e->directions[i].y, p.xyz[3 * i + 1]);
    EXPECT_EQ(e->directions[i].z, p.xyz[3 * i + 2]);
  }
  auto ok = matchWholeMap(*e, p.map);
  EXPECT_TRUE(ok.has_value()) << ok.error().describe();
}

TEST(ExactFile, LayoutIsLittleEndianAsDocumented) {
  TempDir dir;
  const std::string path = dir.file("one.exact");
  const double xyz[3] = {0.0, 1.0, 0.0};
  ASSERT_TRUE(writeExactFile(path, 1, 0, 0xdeadbeef, xyz).has_value());
  const auto b = test::readBytes(path);
  ASSERT_EQ(b.size(), 60u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 8), "PVCEXACT");
  EXPECT_EQ(std::vector<uint8_t>(b.begin() + 8, b.begin() + 24),
            (std::vector<uint8_t>{1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0xef, 0xbe, 0xad, 0xde}));
  EXPECT_EQ(std::vector<uint8_t>(b.begin() + 24, b.begin() + 32), std::vector<uint8_t>(8, 0));
  // y = 1.0 is 0x3ff0000000000000, little-endian at bytes 40-47.
  EXPECT_EQ(b[46], 0xf0);
  EXPECT_EQ(b[47], 0x3f);
  const uint32_t crc = crc32Update(0, b.data(), 56);
  EXPECT_EQ(b[56] | b[57] << 8 | b[58] << 16 | static_cast<uint32_t>(b[59]) << 24, crc);
}

TEST(ExactFile, EmptyFileRoundTrips) {
  TempDir dir;
  const std::string path = dir.file("empty.exact");
  ASSERT_TRUE(writeExactFile(path, 0, 0, 0, {}).has_value());
  auto e = readExactFile(path);
  ASSERT_TRUE(e.has_value()) << e.error().describe();
  EXPECT_TRUE(e->directions.empty());
}

TEST(ExactFile, LocationCrcIsZlibsOverBytes0To11) {
  const auto surface = test::syntheticRecords(3000, 9), media = test::syntheticRecords(5, 10);
  uint32_t crc = locationCrcUpdate(0, surface);
  crc = locationCrcUpdate(crc, media);
  EXPECT_EQ(crc, referenceLocationCrc(surface, media));
  // Any location byte changes it; a flux or direction byte does not.
  auto other = surface;
  other[2999].rgbe[0] ^= 1;
  other[0].direction[1] ^= 1;
  EXPECT_EQ(locationCrcUpdate(locationCrcUpdate(0, other), media), crc);
  reinterpret_cast<uint8_t*>(other[1500].loc)[11] ^= 1;
  EXPECT_NE(locationCrcUpdate(locationCrcUpdate(0, other), media), crc);
}

// The message of a refused file, "PATH: [byte N: ]what", or "" when it was accepted.
std::string refusal(const std::string& path) {
  auto e = readExactFile(path);
  return e ? "" : e.error().describe();
}

TEST(ExactFile, HostileFilesAreRefusedWithTheirMessage) {
  TempDir dir;
  const SyntheticPair p = makeSyntheticPair(dir, 4, 2);
  const auto good = test::readBytes(p.exact);
  const std::string bad = dir.file("bad.exact");
  auto withBytes = [&](std::vector<uint8_t> b) {
    test::writeBytes(bad, b);
    return refusal(bad);
  };
  // Rewrites the final CRC so that only the intended fault remains.
  auto resealed = [](std::vector<uint8_t> b) {
    const uint32_t crc = crc32Update(0, b.data(), b.size() - 4);
    for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
    return b;
  };
  ASSERT_EQ(withBytes(good), "");

  auto b = good;
  b[3] = 'X';
  EXPECT_EQ(withBytes(resealed(b)),
            bad + ": byte 0: not an exact-direction file (no PVCEXACT magic)");
  b = good;
  b[8] = 2;
  EXPECT_EQ(withBytes(resealed(b)),
            bad + ": byte 8: exact-direction file version 2; this povcodec reads version 1");
  b = good;
  b[30] = 1;
  EXPECT_EQ(withBytes(resealed(b)), bad + ": byte 24: reserved bytes 24-31 are not zero");
  b = good;
  b[12] = 5;  // surface count 5: one record short
  EXPECT_EQ(withBytes(resealed(b)),
            bad +
                ": 180 bytes, but 5 surface + 2 media photons make 32 + 24 x 7 + 4 = 204 "
                "(truncated)");
  b = good;
  b.push_back(0);
  EXPECT_EQ(withBytes(b),
            bad + ": 181 bytes, but 4 surface + 2 media photons make 32 + 24 x 6 + 4 = 180");
  b = good;
  b.resize(b.size() - 10);  // truncated in the last record
  EXPECT_EQ(withBytes(b),
            bad +
                ": 170 bytes, but 4 surface + 2 media photons make 32 + 24 x 6 + 4 = 180 "
                "(truncated)");
  b.resize(20);  // truncated in the header
  EXPECT_EQ(withBytes(b), bad +
                              ": truncated: 20 bytes, less than an exact-direction file's "
                              "32-byte header and 4-byte CRC");
  b.clear();
  EXPECT_EQ(withBytes(b), bad +
                              ": truncated: 0 bytes, less than an exact-direction file's "
                              "32-byte header and 4-byte CRC");
  b = good;
  b[100] ^= 0x40;  // a damaged direction byte
  const std::string crcMessage = withBytes(b);
  EXPECT_EQ(crcMessage.rfind(bad + ": byte 176: CRC-32 mismatch: the file says 0x", 0), 0u)
      << crcMessage;
  EXPECT_NE(crcMessage.find("(damaged)"), std::string::npos) << crcMessage;

  // Directions that are not finite unit vectors, in a file whose CRC is right.
  for (const double v : {0.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    std::vector<double> xyz = p.xyz;
    xyz[3 * 5] = v;  // media photon 1
    ASSERT_TRUE(writeExactFile(bad, 4, 2, 0, xyz).has_value());
    const std::string m = refusal(bad);
    EXPECT_EQ(m.rfind(bad + ": byte 152: media photon 1: direction (", 0), 0u) << m;
    EXPECT_NE(m.find(") is not a finite unit vector"), std::string::npos) << m;
  }
  EXPECT_EQ(refusal(dir.file("none.exact")).rfind(dir.file("none.exact") + ": cannot open: ", 0),
            0u);
  EXPECT_EQ(refusal(dir.path().string()),
            dir.path().string() + ": an exact-direction file must be a regular file");
}

TEST(ExactFile, FileOfAnotherMapIsRefused) {
  TempDir dir;
  const SyntheticPair p = makeSyntheticPair(dir, 10, 3);
  auto e = readExactFile(p.exact);
  ASSERT_TRUE(e.has_value());

  ExactDirections other = *e;  // one photon moved: the location CRC differs
  other.locationCrc ^= 1;
  auto r = matchWholeMap(other, p.map);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().describe().rfind(p.exact + ": location CRC-32 0x", 0), 0u)
      << r.error().describe();
  EXPECT_NE(r.error().message.find(" differs from " + p.map + "'s 0x"), std::string::npos);

  other = *e;
  other.surfaceCount = 11;
  other.directions.emplace_back();
  r = matchWholeMap(other, p.map);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().describe(),
            p.exact + ": holds the exact directions of 11 surface + 3 media photons, " + p.map +
                " has 10 surface + 3 media photons: not this map's exact-direction file");

  other = *e;
  other.mediaCount = 2;
  other.directions.pop_back();
  r = matchWholeMap(other, p.map);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().describe(),
            p.exact + ": holds the exact directions of 10 surface + 2 media photons, " + p.map +
                " has 10 surface + 3 media photons: not this map's exact-direction file");

  // convert refuses too and leaves no OUT behind (nor a temporary file).
  ConvertOptions o;
  o.exact = &other;
  const std::string out = dir.file("out.ph");
  auto c = convertMap(p.map, out, o);
  ASSERT_FALSE(c.has_value());
  EXPECT_EQ(c.error().path, p.exact);
  other = *e;
  other.locationCrc ^= 1;
  c = convertMap(p.map, out, o);
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().message.find("location CRC-32"), std::string::npos);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            2);  // the map and the exact file only
}

TEST(ExactFile, StatsReportsSurfaceAndMediaApart) {
  TempDir dir;
  const SyntheticPair p = makeSyntheticPair(dir, 50, 20);
  auto e = readExactFile(p.exact);
  ASSERT_TRUE(e.has_value());
  StatsOptions o;
  o.exact = &*e;
  auto r = mapStats(p.map, o);
  ASSERT_TRUE(r.has_value()) << r.error().describe();
  EXPECT_EQ(r->reference, "exact");
  ASSERT_EQ(r->comparisons.size(), 10u);  // 5 rows of a legacy map, per section
  for (size_t k = 0; k < 10; ++k) {
    const ComparisonStats& c = r->comparisons[k];
    EXPECT_EQ(c.comparison.section, k < 5 ? "surface" : "media");
    EXPECT_EQ(c.comparison.label().rfind(c.comparison.section + " ", 0), 0u);
    EXPECT_EQ(c.overall.photons, k < 5 ? 50u : 20u) << c.comparison.label();
  }
  o.media = false;
  r = mapStats(p.map, o);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->comparisons.size(), 5u);
  EXPECT_EQ(r->comparisons[0].comparison.label(), "surface stored legacy-edge");
}

// ---- the real POV-Ray mirror map -------------------------------------------------------------

std::string fixture(const std::string& name) {
  return std::string(POVCODEC_SCENE_MAPS) + "/" + name;
}

// scenes/mirror.truth.json's numbers (the core test reads no JSON).
SceneModel mirrorTruth() {
  return {{2.1, 1.4, -1.3}, Plane{{-0.2, 3.0, 0.4}, {0.35, -1.0, 0.25}}};
}

struct RealMap {
  MapLayout layout;
  std::vector<PhotonRecord> records;  // surface then media
};

RealMap readAll(const std::string& path) {
  RealMap m;
  auto reader = MapReader::open(path);
  EXPECT_TRUE(reader.has_value()) << (reader ? "" : reader.error().describe());
  if (!reader) return m;
  std::vector<PhotonRecord> buffer(4096);
  for (;;) {
    auto chunk = reader->next(buffer);
    EXPECT_TRUE(chunk.has_value());
    if (!chunk || chunk->count == 0) break;
    m.records.insert(m.records.end(), buffer.begin(), buffer.begin() + chunk->count);
  }
  m.layout = reader->layout();
  return m;
}

class MirrorExact : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(fixture("mirror.ph")))
      GTEST_FAIL() << fixture("mirror.ph") << " is missing: run the render_scenes CTest fixture";
    map = readAll(fixture("mirror.ph"));
    ASSERT_EQ(map.layout.mediaCount, 0u);
    // The synthetic exact file: every photon's truth-model direction, as save_exact would give.
    std::vector<double> xyz;
    for (const PhotonRecord& r : map.records) {
      float loc[3];
      photonLocation(r, map.layout.endian, loc);
      auto d = trueDirection(mirrorTruth(), {loc[0], loc[1], loc[2]});
      ASSERT_TRUE(d.has_value());
      xyz.insert(xyz.end(), {d->x, d->y, d->z});
    }
    exactPath = dir.file("mirror.synthetic.exact");
    ASSERT_TRUE(writeExactFile(exactPath, static_cast<uint32_t>(map.records.size()), 0,
                               locationCrcUpdate(0, map.records), xyz)
                    .has_value());
    auto e = readExactFile(exactPath);
    ASSERT_TRUE(e.has_value()) << e.error().describe();
    exact = std::move(*e);
  }
  TempDir dir;
  RealMap map;
  std::string exactPath;
  ExactDirections exact;
};

// Same doubles as the truth model, so the same figures to the last bit.
TEST_F(MirrorExact, StatsEqualsTruthBandForBand) {
  StatsOptions truth;
  truth.truth = mirrorTruth();
  StatsOptions withExact;
  withExact.exact = &exact;
  auto a = mapStats(fixture("mirror.ph"), truth);
  auto b = mapStats(fixture("mirror.ph"), withExact);
  ASSERT_TRUE(a.has_value() && b.has_value());
  ASSERT_EQ(a->comparisons.size(), b->comparisons.size());
  EXPECT_EQ(a->measured, b->measured);
  for (size_t k = 0; k < a->comparisons.size(); ++k) {
    const ComparisonStats &x = a->comparisons[k], &y = b->comparisons[k];
    EXPECT_EQ("surface " + x.comparison.label(), y.comparison.label());
    for (size_t band = 0; band < x.bands.size(); ++band) {
      EXPECT_EQ(x.bands[band].error.photons, y.bands[band].error.photons);
      EXPECT_EQ(x.bands[band].error.sumDeg, y.bands[band].error.sumDeg);
      EXPECT_EQ(x.bands[band].error.maxDeg, y.bands[band].error.maxDeg);
      EXPECT_EQ(x.bands[band].codesUsed, y.bands[band].codesUsed);
    }
  }
}

TEST_F(MirrorExact, ConvertToLegacyReproducesTheStoredBytesAndToFs264EncodesTheExactDirections) {
  ConvertOptions o;
  o.exact = &exact;
  o.to = DirectionScheme::legacy;
  const std::string legacy = dir.file("legacy.ph"), fs264 = dir.file("fs264.ph");
  auto r = convertMap(fixture("mirror.ph"), legacy, o);
  ASSERT_TRUE(r.has_value()) << r.error().describe();
  EXPECT_TRUE(r->fromExact);
  const RealMap out = readAll(legacy);
  ASSERT_EQ(out.records.size(), map.records.size());
  size_t same = 0;
  for (size_t i = 0; i < out.records.size(); ++i) {
    const PhotonRecord &a = map.records[i], &b = out.records[i];
    EXPECT_EQ(std::memcmp(&a, &b, 17), 0) << "record " << i << ": bytes 0-16 changed";
    same += a.direction[0] == b.direction[0] && a.direction[1] == b.direction[1];
  }
  // The truth model's legacy encode reproduces every byte POV-Ray stored (real_map_test).
  EXPECT_GE(same, out.records.size() * 9999 / 10000);
  EXPECT_EQ(same, out.records.size());

  o.to = DirectionScheme::fs264;
  ASSERT_TRUE(convertMap(fixture("mirror.ph"), fs264, o).has_value());
  const RealMap f = readAll(fs264);
  ASSERT_EQ(f.layout.scheme, DirectionScheme::fs264);
  const DirectionCodec* nearest = findCodec("fs264-nearest");
  for (size_t i = 0; i < f.records.size(); ++i) {
    EXPECT_EQ(readDirectionCode(DirectionScheme::fs264, f.records[i]),
              nearest->encode(exact.directions[i]))
        << "record " << i;
    EXPECT_EQ(std::memcmp(&f.records[i], &map.records[i], 17), 0);
  }
}

TEST_F(MirrorExact, RenderPhotonsEqualThoseOfTheTruth) {
  std::vector<const DirectionCodec*> codecs = {findCodec("legacy-edge"),
                                               findCodec("fs264-nearest")};
  LoadReport ra, rb;
  auto a = loadRenderPhotons(fixture("mirror.ph"), {}, mirrorTruth(), codecs, &ra);
  auto b = loadRenderPhotons(fixture("mirror.ph"), {}, exact, codecs, &rb);
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_EQ(ra.used, rb.used);
  EXPECT_EQ(rb.storedMatchesFresh, rb.used);
  ASSERT_EQ(a->truth.directions.size(), b->truth.directions.size());
  for (size_t i = 0; i < a->truth.directions.size(); ++i) {
    EXPECT_EQ(a->truth.directions[i].x, b->truth.directions[i].x);
    EXPECT_EQ(a->truth.directions[i].y, b->truth.directions[i].y);
    EXPECT_EQ(a->truth.directions[i].z, b->truth.directions[i].z);
  }
  // A file of another map is refused by render too.
  ExactDirections other = exact;
  other.locationCrc ^= 1;
  auto c = loadRenderPhotons(fixture("mirror.ph"), {}, other, codecs);
  ASSERT_FALSE(c.has_value());
  EXPECT_EQ(c.error().path, exactPath);
}

}  // namespace
}  // namespace povcodec
