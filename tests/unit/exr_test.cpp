// The EXR error maps of `stats --exr` and `scheme --exr`, read back with OpenEXR's own reader:
// channel names, size, orientation attribute and known pixels.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

#include "exr_image.h"
#include "povcodec/analysis/stats.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "test_util.h"

namespace povcodec {
namespace {

struct ReadBack {
  int width = 0, height = 0;
  std::map<std::string, std::vector<float>> channels;  // by name
  std::map<std::string, std::string> attributes;       // string attributes
};

ReadBack readExr(const std::string& path) {
  ReadBack r;
  Imf::InputFile in(path.c_str());
  const Imath::Box2i dw = in.header().dataWindow();
  r.width = dw.max.x - dw.min.x + 1;
  r.height = dw.max.y - dw.min.y + 1;
  Imf::FrameBuffer fb;
  for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
    EXPECT_EQ(it.channel().type, Imf::FLOAT) << it.name();
    auto& px = r.channels[it.name()];
    px.assign(static_cast<size_t>(r.width) * r.height, -1.0f);
    fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data()), sizeof(float),
                                    sizeof(float) * r.width));
  }
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  for (auto it = in.header().begin(); it != in.header().end(); ++it)
    if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
      r.attributes[it.name()] = s->value();
  return r;
}

int runBinary(const std::string& args) {
  return std::system((std::string("'") + POVCODEC_BINARY + "' " + args + " >/dev/null").c_str());
}

PhotonRecord legacyPhoton(int theta, int phi) {
  PhotonRecord r{};
  writeDirectionCode(DirectionScheme::legacy,
                     legacyCode({static_cast<int8_t>(theta), static_cast<int8_t>(phi)}), r);
  return r;
}

// A synthetic map: three photons in one pixel, one in another. Its image, 36 x 18 (10-degree
// pixels): fs264's conversion error and the density, at the pixels of the decoded directions.
TEST(Exr, StatsErrorMapReadsBack) {
  test::TempDir dir;
  const std::string map = dir.file("synthetic-exr.ph"), exr = dir.file("stats.exr");
  test::writeBytes(map, test::syntheticMapBytes({legacyPhoton(0, 0), legacyPhoton(0, 0),
                                                 legacyPhoton(0, 0), legacyPhoton(40, -100)},
                                                {}));
  ASSERT_EQ(runBinary("stats '" + map + "' --against fs264 --exr '" + exr +
                      "' --exr-height 18 --format csv"),
            0);
  const ReadBack r = readExr(exr);
  EXPECT_EQ(r.width, 36);
  EXPECT_EQ(r.height, 18);
  ASSERT_EQ(r.channels.size(), 2u);
  ASSERT_TRUE(r.channels.count("fs264-nearest.error_deg"));
  ASSERT_TRUE(r.channels.count("photon_density"));
  EXPECT_EQ(r.attributes.at("povcodec.projection"), kEquirectangularNote);

  const auto& error = r.channels.at("fs264-nearest.error_deg");
  const auto& density = r.channels.at("photon_density");
  // Theta 0, phi 0 decodes to +X: latitude 0, longitude 0, so row 9 (just below the equator
  // line, rows counting down from +Y) and column 18 (longitude -180 is column 0).
  const Vec3 a = legacyDecodeAngles({0, 0}, LegacyDecode::centre);
  const size_t pa = 9 * 36 + 18;
  EXPECT_EQ(imagePixel(a, 18), pa);
  EXPECT_FLOAT_EQ(error[pa], static_cast<float>(angleDeg(a, fs264Decode(fs264Encode(a)))));
  EXPECT_FLOAT_EQ(density[pa], static_cast<float>(3 / pixelSolidAngle(9, 18)));
  // Theta 40, phi -100: latitude 40.5 * 180/127 = 57.4 (row 3), longitude -100.5 * 180/127 =
  // -142.4 (column 3).
  const Vec3 b = legacyDecodeAngles({40, -100}, LegacyDecode::centre);
  const size_t pb = 3 * 36 + 3;
  EXPECT_EQ(imagePixel(b, 18), pb);
  EXPECT_FLOAT_EQ(error[pb], static_cast<float>(angleDeg(b, fs264Decode(fs264Encode(b)))));
  EXPECT_FLOAT_EQ(density[pb], static_cast<float>(1 / pixelSolidAngle(3, 18)));
  // Everywhere else: no photon, so no density and no error.
  for (size_t i = 0; i < density.size(); ++i)
    if (i != pa && i != pb) {
      EXPECT_EQ(density[i], 0.0f) << i;
      EXPECT_EQ(error[i], 0.0f) << i;
    }
}

// scheme --exr: each coder's intrinsic error at every pixel's centre direction.
TEST(Exr, SchemeErrorMapReadsBack) {
  test::TempDir dir;
  const std::string exr = dir.file("legacy.exr");
  ASSERT_EQ(runBinary("scheme legacy --csv --exr '" + exr + "' --exr-height 20"), 0);
  const ReadBack r = readExr(exr);
  EXPECT_EQ(r.width, 40);
  EXPECT_EQ(r.height, 20);
  ASSERT_EQ(r.channels.size(), 2u);
  const LegacyCodec edge(LegacyDecode::edge), centre(LegacyDecode::centre);
  for (int row : {0, 7, 10, 19})
    for (int col : {0, 13, 20, 39}) {
      // Pixel centres: latitude 90 - (row + 0.5) * 9, longitude -180 + (col + 0.5) * 9.
      const double lat = (90 - (row + 0.5) * 9) / kDegPerRad,
                   lng = (-180 + (col + 0.5) * 9) / kDegPerRad;
      const Vec3 d{std::cos(lat) * std::cos(lng), std::sin(lat), std::cos(lat) * std::sin(lng)};
      const size_t i = static_cast<size_t>(row) * 40 + col;
      EXPECT_NEAR(r.channels.at("legacy-edge.error_deg")[i],
                  angleDeg(d, edge.decode(edge.encode(d))), 1e-5);
      EXPECT_NEAR(r.channels.at("legacy-centre.error_deg")[i],
                  angleDeg(d, centre.decode(centre.encode(d))), 1e-5);
    }
  EXPECT_EQ(r.attributes.at("povcodec.scheme"), "legacy");
}

// The writer itself: what intrinsicErrorImage makes, through writeExr, read back the same.
TEST(Exr, WriterRoundTrip) {
  test::TempDir dir;
  const ErrorImage img = intrinsicErrorImage({findCodec("fs264-nearest")}, 8);
  ExrImage exr{img.width, img.height, {}, {{"povcodec.projection", kEquirectangularNote}}};
  for (const ImageChannel& c : img.channels) exr.channels.push_back({c.name, c.pixels});
  ASSERT_TRUE(writeExr(dir.file("rt.exr"), exr));
  const ReadBack r = readExr(dir.file("rt.exr"));
  EXPECT_EQ(r.width, 16);
  EXPECT_EQ(r.channels.at("fs264-nearest.error_deg"), img.channels[0].pixels);
}

}  // namespace
}  // namespace povcodec
