// povcodec render's estimate (irradiance.h): closed-form answers on synthetic photons, the
// receiver checks, and on the real mirror map (render_scenes fixture) that the truth does not
// depend on the codecs, that the pixels do not depend on the thread count, and that the EXR
// holds them (read back with OpenEXR).
#include "povcodec/render/irradiance.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "exr_image.h"
#include "png_image.h"
#include "preview.h"
#include "test_util.h"

namespace povcodec {
namespace {

// ---- synthetic
// -------------------------------------------------------------------------------------

// Photons on a regular grid of the plane y = 0 (spacing h, from -2 to 2 in x and z), all with
// flux `flux` and the same direction d.
RenderPhotons syntheticGrid(double h, double flux, Vec3 d,
                            const std::vector<const DirectionCodec*>& codecs = {}) {
  std::vector<std::array<float, 3>> l;
  const int n = static_cast<int>(std::lround(4 / h));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      l.push_back({static_cast<float>(-2 + i * h), 0.0f, static_cast<float>(-2 + j * h)});
  std::vector<double> f(l.size(), flux);
  std::vector<Vec3> dirs(l.size(), normalized(d));
  return makeRenderPhotons(std::move(l), std::move(f), std::move(dirs), codecs);
}

// A 1 x 1 unit receiver on y = 0 around the origin, normal +Y.
Receiver unitFloor(std::optional<BumpField> bump = std::nullopt) {
  return {{-0.5, 0, -0.5}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, bump};
}

// Fixed radius, no photon limit, no second search: the estimate is then exactly
//   (photons within R) x flux x weight / (pi R^2).
RenderOptions fixedRadius(double radius, int size) {
  RenderOptions o;
  o.width = o.height = size;
  o.gather.radius = radius;
  o.gather.minCount = 0;
  o.gather.maxCount = 1000000;
  o.threads = 1;
  return o;
}

// Photons within r of c by POV-Ray's flattened distance |v|^2 (1 + 16 |N.v|) (N the layer
// normal; on a flat receiver N.v = 0 for photons in its plane).
int countWithin(const RenderPhotons& p, Vec3 c, double r, Vec3 N = {0, 1, 0}) {
  int n = 0;
  for (const auto& l : p.locations) {
    const Vec3 v{l[0] - c.x, l[1] - c.y, l[2] - c.z};
    n += dot(v, v) * (1 + 16 * std::fabs(dot(N, v))) < r * r;
  }
  return n;
}

TEST(IrradianceSynthetic, FlatReceiverUniformFluxOneDirectionIsCountTimesFluxOverDisc) {
  const double h = 0.05, flux = 0.002, R = 0.237;
  const Vec3 d{0.3, 0.8, -0.2};  // n.d = 0.93: weight exactly 1 on a flat receiver
  const RenderPhotons p = syntheticGrid(h, flux, d);
  const IrradianceImage img = renderIrradiance(p, unitFloor(), fixedRadius(R, 5));
  ASSERT_EQ(img.estimates.size(), 1u);
  const ReceiverFrame f = receiverFrame(unitFloor());
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 5; ++col) {
      const Vec3 c = receiverPoint(f, pixelS(f, col, 5), pixelT(f, row, 5));
      const int n = countWithin(p, c, R);
      ASSERT_GT(n, 50);
      EXPECT_NEAR(img.estimates[0][row * 5 + col], n * flux / (kPi * R * R), 1e-12)
          << "pixel " << col << "," << row;
      EXPECT_EQ(img.gathered[row * 5 + col], static_cast<uint32_t>(n));
    }
  // And about flux / h^2, the density times the flux, as the count fills the disc.
  EXPECT_NEAR(img.truthMean, flux / (h * h), 0.05 * flux / (h * h));
}

TEST(IrradianceSynthetic, GrazingPhotonsAreCompensatedAtMostTenfold) {
  const double h = 0.05, flux = 0.002, R = 0.2;
  const Vec3 d = normalized({1, 0.05, 0});  // n.d < 0.1: weight = N.d / 0.1
  const RenderPhotons p = syntheticGrid(h, flux, d);
  const IrradianceImage img = renderIrradiance(p, unitFloor(), fixedRadius(R, 1));
  const int n = countWithin(p, {0, 0, 0}, R);
  EXPECT_NEAR(img.estimates[0][0], n * flux * (d.y / 0.1) / (kPi * R * R), 1e-12);
  // From below the receiver: nothing.
  const RenderPhotons below = syntheticGrid(h, flux, {0.2, -1, 0});
  EXPECT_EQ(renderIrradiance(below, unitFloor(), fixedRadius(R, 1)).estimates[0][0], 0.0);
}

TEST(IrradianceSynthetic, BumpedReceiverWeighsByTheAnalyticNormal) {
  const double h = 0.05, flux = 0.002, R = 0.2, A = 0.05, F = 1.3;
  const Vec3 d = normalized({-0.6, 0.7, 0.3});
  const RenderPhotons p = syntheticGrid(h, flux, d);
  const Receiver rec = unitFloor(BumpField{A, F});
  const IrradianceImage img = renderIrradiance(p, rec, fixedRadius(R, 4));
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) {
      // s, t from the corner; h = A sin(ws) sin(wt); N = normalize((-dh/ds, 1, -dh/dt)) for
      // u = +X, v = +Z, n = +Y.
      const double s = (col + 0.5) / 4, t = (row + 0.5) / 4, w = 2 * kPi * F;
      const Vec3 N = normalized({-A * w * std::cos(w * s) * std::sin(w * t), 1,
                                 -A * w * std::sin(w * s) * std::cos(w * t)});
      const Vec3 c{-0.5 + s, 0, -0.5 + t};
      const double want = countWithin(p, c, R, N) * flux * dot(N, d) / d.y / (kPi * R * R);
      EXPECT_NEAR(img.estimates[0][row * 4 + col], want, 1e-12 * want);
    }
}

TEST(IrradianceSynthetic, OnAFlatReceiverEveryCodecShowsTheTruth) {
  // N = n: the Lambert term and POV-Ray's compensation cancel, so a codec's direction error
  // changes nothing while n.d stays above 0.1.
  const std::vector<const DirectionCodec*> codecs = {findCodec("legacy-edge"),
                                                     findCodec("fs264-nearest")};
  ASSERT_TRUE(codecs[0] && codecs[1]);
  const RenderPhotons p = syntheticGrid(0.05, 0.002, {0.3, 0.8, -0.2}, codecs);
  const IrradianceImage img = renderIrradiance(p, unitFloor(), fixedRadius(0.25, 6));
  ASSERT_EQ(img.figures.size(), 2u);
  for (size_t k = 1; k < 3; ++k)
    for (size_t px = 0; px < img.estimates[0].size(); ++px)
      EXPECT_NEAR(img.estimates[k][px], img.estimates[0][px], 1e-12 * img.estimates[0][px]);
  // With a bump they differ, and legacy (about 1 degree) more than FS264.
  const IrradianceImage bumped =
      renderIrradiance(p, unitFloor(BumpField{0.05, 1.3}), fixedRadius(0.25, 6));
  EXPECT_GT(bumped.figures[0].rmseRelative, bumped.figures[1].rmseRelative);
  EXPECT_GT(bumped.figures[1].rmseRelative, 0.0);
}

TEST(Receiver, ChecksGeometry) {
  EXPECT_TRUE(checkReceiver(unitFloor()).has_value());
  Receiver r = unitFloor();
  r.v = {0.1, 0, 1};
  EXPECT_EQ(checkReceiver(r).error().message, "\"u\" and \"v\" are not perpendicular");
  r = unitFloor();
  r.normal = {0, 1, 0.01};
  EXPECT_EQ(checkReceiver(r).error().message, "\"normal\" is not perpendicular to \"u\" and \"v\"");
  r = unitFloor();
  r.u = {0, 0, 0};
  EXPECT_EQ(checkReceiver(r).error().message, "\"u\" is zero");
  r = unitFloor(BumpField{0.1, 0});
  EXPECT_EQ(checkReceiver(r).error().message, "\"bump.frequency\" must be a positive number");
  r = unitFloor();
  r.corner.x = NAN;
  EXPECT_FALSE(checkReceiver(r).has_value());
  // Lengths within POV-Ray's EPSILON .. BOUND_HUGE (receiver.h), the bounds themselves allowed.
  r = unitFloor(BumpField{kReceiverMaxCoordinate, 1 / kReceiverMinLength});
  r.corner = {-kReceiverMaxCoordinate, 0, kReceiverMaxCoordinate};
  r.u = {kReceiverMaxCoordinate, 0, 0};
  r.normal = {0, 1e300, 0};  // only a direction
  EXPECT_TRUE(checkReceiver(r).has_value());
  r.v = {0, 0, kReceiverMinLength};
  EXPECT_TRUE(checkReceiver(r).has_value());
  r.v = {0, 0, 0.99 * kReceiverMinLength};
  EXPECT_EQ(checkReceiver(r).error().message,
            "\"v\" is shorter than 1e-10 (POV-Ray's EPSILON, its zero length)");
  r = unitFloor();
  r.u = {1e200, 0, 0};
  EXPECT_EQ(checkReceiver(r).error().message,
            "\"u\" has a component of magnitude 1e+200; receiver coordinates are at most 2e+10 "
            "(POV-Ray's BOUND_HUGE)");
  r = unitFloor();
  r.corner.z = -2.0001e10;
  EXPECT_EQ(checkReceiver(r).error().message.rfind(
                "\"corner\" has a component of magnitude 2.0001e+10;", 0),
            0u);
  r = unitFloor(BumpField{-1e308, 1});
  EXPECT_EQ(checkReceiver(r).error().message.rfind("\"bump.amplitude\" is -1e+308;", 0), 0u);
  r = unitFloor(BumpField{0.1, 1.01e10});
  EXPECT_EQ(checkReceiver(r).error().message.rfind("\"bump.frequency\" is 1.01e+10;", 0), 0u);
  // Without a bump the layer normal is the raw one.
  const ReceiverFrame f = receiverFrame(unitFloor());
  const Vec3 N = layerNormal(f, 0.3, 0.7);
  EXPECT_EQ(N.x, 0.0);
  EXPECT_EQ(N.y, 1.0);
}

// ---- the real mirror map
// -------------------------------------------------------------------------

std::string fixture(const std::string& name) {
  return std::string(POVCODEC_SCENE_MAPS) + "/" + name;
}

// The mirror scene's truth and floor (scenes/mirror.truth.json, scenes/mirror.receiver.json;
// the CLI parses those files, the numbers are repeated here so the core test needs no JSON).
SceneModel mirrorTruth() {
  return {{2.1, 1.4, -1.3}, Plane{{-0.2, 3.0, 0.4}, {0.35, -1.0, 0.25}}};
}
Receiver mirrorFloor() {
  return {{-4.3, 0, 9.7}, {4.8, 0, 0}, {0, 0, -8.4}, {0, 1, 0}, BumpField{0.06, 1.25}};
}

class MirrorMap : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(fixture("mirror.ph")))
      GTEST_FAIL() << fixture("mirror.ph") << " is missing: run the render_scenes CTest fixture";
  }
  RenderPhotons load(const std::vector<std::string>& names, LoadReport* report = nullptr) {
    std::vector<const DirectionCodec*> codecs;
    for (const auto& n : names) codecs.push_back(findCodec(n));
    auto p = loadRenderPhotons(fixture("mirror.ph"), {}, mirrorTruth(), codecs, report);
    EXPECT_TRUE(p.has_value()) << (p ? "" : p.error().describe());
    return p ? std::move(*p) : RenderPhotons{};
  }
  static RenderOptions options(int threads) {
    RenderOptions o;
    o.width = 57;
    o.height = 100;
    o.threads = threads;
    return o;
  }
};

TEST_F(MirrorMap, FreshLegacyEncodeIsWhatPovRayStored) {
  LoadReport r;
  const RenderPhotons p = load({"legacy-edge"}, &r);
  EXPECT_GT(r.used, 4000u);
  EXPECT_EQ(r.used, r.surface);
  EXPECT_TRUE(r.excluded.empty());
  EXPECT_EQ(r.storedMatchesFresh, r.used);
}

// POV-Ray's map is a tree POV-Ray built: render searches it as POV-Ray does, unless told not to;
// synthetic photons get the exact tree.
TEST_F(MirrorMap, RenderSearchesTheMapsOwnTree) {
  LoadReport r;
  const RenderPhotons p = load({"legacy-edge"}, &r);
  EXPECT_TRUE(r.mapTree);
  EXPECT_TRUE(p.mapOrder);
  RenderOptions o = options(2);
  const IrradianceImage map = renderIrradiance(p, mirrorFloor(), o);
  EXPECT_TRUE(map.mapTree);
  o.exactTree = true;
  const IrradianceImage exact = renderIrradiance(p, mirrorFloor(), o);
  EXPECT_FALSE(exact.mapTree);
  // The trees gather differently in some pixels (the map's misses photons), never in most.
  size_t differ = 0;
  for (size_t i = 0; i < map.estimates[0].size(); ++i)
    differ += map.estimates[0][i] != exact.estimates[0][i];
  EXPECT_GT(differ, 0u);
  EXPECT_LT(differ, map.estimates[0].size() / 4);
  EXPECT_FALSE(syntheticGrid(0.1, 1, {0, 1, 0}).mapOrder);
}

TEST_F(MirrorMap, TruthDoesNotDependOnTheCodecList) {
  const IrradianceImage none = renderIrradiance(load({}), mirrorFloor(), options(2));
  const IrradianceImage two =
      renderIrradiance(load({"legacy-edge", "fs264-nearest"}), mirrorFloor(), options(2));
  const IrradianceImage other =
      renderIrradiance(load({"fs264-seed", "smith16", "oct8-rtn"}), mirrorFloor(), options(2));
  EXPECT_EQ(none.estimates[0], two.estimates[0]);
  EXPECT_EQ(none.estimates[0], other.estimates[0]);
  EXPECT_EQ(none.baseRadius, other.baseRadius);
  EXPECT_GT(none.litPixels, 0u);
  // Each codec's channel is its own, whatever else is listed.
  const IrradianceImage alone =
      renderIrradiance(load({"fs264-nearest"}), mirrorFloor(), options(2));
  EXPECT_EQ(alone.estimates[1], two.estimates[2]);
}

TEST_F(MirrorMap, PixelsDoNotDependOnTheThreadCountAndTheExrHoldsThem) {
  const RenderPhotons p = load({"legacy-edge", "fs264-nearest"});
  const IrradianceImage one = renderIrradiance(p, mirrorFloor(), options(1));
  const IrradianceImage two = renderIrradiance(p, mirrorFloor(), options(2));
  const IrradianceImage five = renderIrradiance(p, mirrorFloor(), options(5));
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(one.estimates, two.estimates);
  EXPECT_EQ(one.estimates, five.estimates);
  EXPECT_EQ(one.gathered, two.gathered);
  EXPECT_EQ(one.radius, five.radius);

  // Through the EXR writer and back with OpenEXR: the channels and every pixel.
  test::TempDir dir;
  ExrImage exr{one.width, one.height, {}, {}};
  for (size_t k = 0; k < one.sets.size(); ++k)
    exr.channels.push_back({estimateChannelName(one.sets[k].name),
                            std::vector<float>(one.estimates[k].begin(), one.estimates[k].end())});
  ASSERT_TRUE(writeExr(dir.file("one.exr"), exr).has_value());
  Imf::InputFile in(dir.file("one.exr").c_str());
  const Imath::Box2i dw = in.header().dataWindow();
  ASSERT_EQ(dw.max.x - dw.min.x + 1, one.width);
  ASSERT_EQ(dw.max.y - dw.min.y + 1, one.height);
  std::vector<std::string> names;
  for (auto c = in.header().channels().begin(); c != in.header().channels().end(); ++c)
    names.push_back(c.name());
  EXPECT_EQ(names, (std::vector<std::string>{"fs264-nearest.Y", "legacy-edge.Y", "truth.Y"}));
  for (size_t k = 0; k < one.sets.size(); ++k) {
    std::vector<float> back(static_cast<size_t>(one.width) * one.height);
    Imf::FrameBuffer fb;
    fb.insert(estimateChannelName(one.sets[k].name),
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(back.data()), sizeof(float),
                         sizeof(float) * one.width));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    for (size_t px = 0; px < back.size(); ++px)
      ASSERT_EQ(back[px], static_cast<float>(two.estimates[k][px])) << one.sets[k].name;
  }
}

TEST_F(MirrorMap, BumpedFloorShowsLegacyErrorAboveFs264s) {
  const IrradianceImage img =
      renderIrradiance(load({"legacy-edge", "fs264-nearest"}), mirrorFloor(), options(2));
  ASSERT_EQ(img.figures.size(), 2u);
  EXPECT_GT(img.figures[0].rmseRelative, 4 * img.figures[1].rmseRelative);
  EXPECT_GT(img.figures[1].rmseRelative, 0.0);
  // The preview: one column per set, labelled panels; writes as a PNG.
  const auto drawn = makePreview(img, "preview.png");
  ASSERT_TRUE(drawn.has_value());
  const PreviewImage& preview = *drawn;
  EXPECT_GT(preview.width, 3 * img.width);
  EXPECT_EQ(preview.rgb.size(), static_cast<size_t>(preview.width) * preview.height * 3);
  test::TempDir dir;
  ASSERT_TRUE(writePng(dir.file("p.png"), preview.width, preview.height, preview.rgb).has_value());
  const auto bytes = test::readBytes(dir.file("p.png"));
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 8),
            (std::vector<uint8_t>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}));
}

TEST(LoadRenderPhotons, RefusesWhatItCannotRead) {
  auto r = loadRenderPhotons("/nonexistent/map.ph", {}, {{0, 1, 0}, std::nullopt}, {});
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().path, "/nonexistent/map.ph");
}

// The memory check's count covers what the render holds: the photons' vectors as allocated
// and the kd-tree's nodes, for 1 to 3 codecs (a field added without counting it fails here).
TEST(RenderPeakBytes, CoversThePhotonsAndTheTree) {
  const std::vector<const DirectionCodec*> all = {
      findCodec("legacy-edge"), findCodec("fs264-nearest"), findCodec("oct8-rtn")};
  for (size_t c = 1; c <= all.size(); ++c) {
    const std::vector<const DirectionCodec*> codecs(all.begin(), all.begin() + c);
    // Sized as the loader sizes them (one allocation of the surface count each).
    const size_t count = 6561;
    std::vector<std::array<float, 3>> l(count);
    for (size_t i = 0; i < count; ++i)
      l[i] = {static_cast<float>(i % 81) * 0.05f, 0.0f, static_cast<float>(i / 81) * 0.05f};
    const RenderPhotons p = makeRenderPhotons(std::move(l), std::vector<double>(count, 1.0),
                                              std::vector<Vec3>(count, Vec3{0, 1, 0}), codecs);
    const size_t n = p.locations.size();
    uint64_t held = p.locations.capacity() * sizeof(p.locations[0]) +
                    p.flux.capacity() * sizeof(double) +
                    p.truth.directions.capacity() * sizeof(Vec3) + n * PhotonTree::kNodeBytes;
    for (const auto& set : p.codecs) held += set.directions.capacity() * sizeof(Vec3);
    const RenderMemory m = renderPeakBytes(n, c, false, 0, 0);
    EXPECT_GE(m.bytes, held) << c << " codecs";
    EXPECT_EQ(m.perPhoton, 64 + 24 * c) << "render --help states 64 + 24 x C";
    EXPECT_EQ(renderPeakBytes(n, c, true, 10, 0).bytes,
              n * std::max<uint64_t>(90, 68 + 24 * c) + 240);
  }
  EXPECT_EQ(renderPeakBytes(1, 0, false, 0, 0).perPhoton, 66u) << "no codec: reading is the peak";
}

}  // namespace
}  // namespace povcodec
