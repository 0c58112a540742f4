// Horizon safety (horizon.h): FS264 keeps every direction on its side of the horizon, proven
// over every code's cell; the sampled share is zero for the horizon-safe schemes and what it is
// for legacy and oct24; the counting itself.
#include "povcodec/analysis/horizon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "codecs/ring_code_private.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/ring_code.h"
#include "povcodec/codecs/tuned16.h"
#include "random_directions.h"

namespace povcodec {
namespace {

using test::latLng;

TEST(Horizon, DirectionsAreInTheBandAndNeverOnTheHorizon) {
  const auto v = horizonDirections(1000, 1.0);
  ASSERT_EQ(v.size(), 1000u);
  int above = 0;
  for (Vec3 d : v) {
    EXPECT_NE(d.y, 0.0);
    EXPECT_LT(std::fabs(elevationDeg(d)), 1.0);
    EXPECT_NEAR(length(d), 1.0, 1e-15);
    above += d.y > 0;
  }
  EXPECT_EQ(above, 500);
  EXPECT_EQ(horizonDirections(999).size(), 1000u);
}

TEST(Horizon, CountsZeroAndWrongSideApart) {
  HorizonSafety s;
  s.add({1, 0.001, 0}, {1, 0.002, 0});   // kept
  s.add({1, 0.001, 0}, {1, 0, 0});       // flattened
  s.add({1, -0.001, 0}, {1, 0.001, 0});  // crossed
  s.add({1, 0, 0}, {1, -1, 0});          // on the horizon: no side, not counted
  s.add({1, 0.5, 0}, {1, -1, 0});        // outside the band
  EXPECT_EQ(s.directions, 3u);
  EXPECT_EQ(s.zeroY, 1u);
  EXPECT_EQ(s.wrongSide, 1u);
  EXPECT_DOUBLE_EQ(s.share(), 2.0 / 3);
  EXPECT_NEAR(s.reachDeg, 0.001 * kDegPerRad, 1e-6);
}

// The nearest encoder's cell of every code lies in the closed hemisphere of its decoded
// direction: every vertex of every Voronoi cell (the one search RingCode has for them) is on
// the code's side of y = 0 or on it, and no code decodes to y = 0. Cells are convex, so a
// direction with y > 0 (< 0) is in a cell of a code with y > 0 (< 0): zero failures for every
// direction, not only those sampled. An even row count and rows that mirror make it so: FS264
// (the proposal rounds LatCount to an even number) and tuned16; tuned16-v1's row 121 on the
// equator fails it.
struct CellSides {
  uint64_t codesOnHorizon = 0, vertices = 0, verticesOnHorizon = 0, verticesAcross = 0;
};
CellSides cellSides(const RingCode& c) {
  CellSides s;
  for (uint32_t k = 0; k < c.codeCount(); ++k) s.codesOnHorizon += c.decodeTrig(k).y == 0;
  c.forEachVoronoiVertex([&](Vec3 v, uint32_t k) {
    ++s.vertices;
    const double side = c.decodeTrig(k).y > 0 ? v.y : -v.y;
    s.verticesOnHorizon += std::fabs(v.y) < 1e-15;
    s.verticesAcross += side < -1e-15;
  });
  return s;
}

TEST(Horizon, EveryCellStaysOnItsSideOfTheHorizon) {
  for (const RingCode* c : {&fs264RingCode(), &tuned16RingCode()}) {
    const CellSides s = cellSides(*c);
    EXPECT_EQ(s.codesOnHorizon, 0u);
    EXPECT_EQ(s.verticesAcross, 0u);
    EXPECT_GT(s.vertices, 65536u * 5);
    EXPECT_GT(s.verticesOnHorizon, 0u);  // the rows astride the equator meet on it
  }
  const CellSides v1 = cellSides(tuned16V1RingCode());
  EXPECT_EQ(v1.codesOnHorizon, 400u);  // row 121's codes
  EXPECT_GT(v1.verticesAcross, 0u);
}

// Every code of the rows within 2 degrees of the equator, probed at its own longitude and
// across its cell, at elevations from 1e-12 rad up: every FS264 coder (both encoders, every
// decoder) and tuned16 keep the side. (Below about 1e-14 rad the nearest encoder's scores in
// double cannot tell a code from its mirror image, y c.y being below half an ulp of the score;
// the tie goes to the lower code, the southern one: see the next test.)
int probeCodesNearTheEquator(const RingCode& ring, const std::vector<std::string>& codecs) {
  const double tiny[] = {1e-12,           1e-9, 1e-6, 1e-4, 0.2 / kDegPerRad, 0.39 / kDegPerRad,
                         1.5 / kDegPerRad};
  int codes = 0;
  for (const std::string& name : codecs) {
    const DirectionCodec* codec = findCodec(name);
    EXPECT_NE(codec, nullptr) << name;
    if (!codec) continue;
    for (int r = 0; r < ring.rowCount(); ++r) {
      if (std::fabs(ring.latitude()[r]) > 2 / kDegPerRad) continue;
      const uint32_t n = ring.lngCount()[r];
      for (uint32_t j = 0; j < n; ++j) {
        ++codes;
        for (double t : {-0.4999999, -0.25, 0.0, 0.25, 0.4999999}) {
          const double lng = ((j + ring.lngOffset()[r] + t) / n - 0.5) * 2 * kPi;
          for (double e : tiny)
            for (double sign : {1.0, -1.0}) {
              // latLng's sin(e) underflows nothing: y is e itself for these e.
              Vec3 d = latLng(sign * e, lng);
              const Vec3 out = codec->decode(codec->encode(d));
              if (!(out.y * sign > 0)) {
                ADD_FAILURE() << name << " row " << r << " code " << j << " t " << t
                              << " elevation " << sign * e << " rad: y " << out.y;
                return codes;
              }
            }
        }
      }
    }
  }
  return codes;
}

TEST(Horizon, EveryFs264CodeNearTheEquatorKeepsTheSide) {
  EXPECT_GT(probeCodesNearTheEquator(
                fs264RingCode(), {"fs264-nearest", "fs264-seed", "fs264-trig", "fs264-table-f64",
                                  "fs264-table-i16", "fs264-table-i8", "fs264-table-i8n"}),
            7 * 1000);
}

// tuned16's rows within 2 degrees: 440, 440 astride the equator and 385 in the next four.
TEST(Horizon, EveryTuned16CodeNearTheEquatorKeepsTheSide) {
  EXPECT_GT(probeCodesNearTheEquator(tuned16RingCode(), {"tuned16"}), 2000);
}

// The limit of the previous test, as it is: at 1e-300 rad above the horizon the nearest encoder
// ties between a code and its mirror image and takes the southern one; the seed's rounding
// encoder, which rounds the latitude, keeps the north.
TEST(Horizon, Fs264NearestTiesWithinAnUlpOfTheHorizon) {
  const Vec3 d{1, 1e-300, 0};
  EXPECT_LT(findCodec("fs264-nearest")->decode(findCodec("fs264-nearest")->encode(d)).y, 0);
  EXPECT_GT(findCodec("fs264-seed")->decode(findCodec("fs264-seed")->encode(d)).y, 0);
  EXPECT_GT(findCodec("fs264-nearest")->decode(findCodec("fs264-nearest")->encode({1, 1e-12, 0})).y,
            0);
}

HorizonSafety sampled(const std::string& name) {
  const DirectionCodec* codec = findCodec(name);
  EXPECT_NE(codec, nullptr) << name;
  return codec ? horizonSafety(*codec) : HorizonSafety{};
}

// tuned16-v1's row 121 decodes to latitude 0 and its cells reach 0.36 degrees either side (0.50
// at their vertices): about a third of the 1-degree band comes out exactly horizontal.
TEST(Horizon, Tuned16V1FlattensItsEquatorRow) {
  const HorizonSafety s = sampled("tuned16-v1");
  EXPECT_EQ(s.wrongSide, 0u);
  EXPECT_GT(s.share(), 0.3);
  EXPECT_LT(s.share(), 0.4);
  EXPECT_LT(s.reachDeg, 0.5);  // its cells' vertices: the row gaps are 0.71 degrees
}

TEST(Horizon, HorizonSafeSchemesHaveNoFailures) {
  for (const std::string name :
       {"fs264-nearest", "fs264-seed", "fs264-table-i8", "fs264-table-i8n", "tuned16"}) {
    const HorizonSafety s = sampled(name);
    EXPECT_EQ(s.directions, kHorizonDirections) << name;
    EXPECT_EQ(s.failures(), 0u) << name;
  }
}

// Legacy's theta byte 0 covers +-180/127 = 1.417 degrees and decodes to latitude 0: every
// direction of the 1-degree band comes out exactly horizontal, with either decoder.
TEST(Horizon, LegacyFlattensTheWholeBand) {
  for (const std::string name : {"legacy-edge", "legacy-centre"}) {
    const HorizonSafety s = sampled(name);
    EXPECT_EQ(s.zeroY, s.directions) << name;
    EXPECT_EQ(s.wrongSide, 0u) << name;
  }
}

// oct24 (oct12-rtn): the levels on the fold |k_u| + |k_v| = M decode to y = 0 exactly, so
// directions within a few hundredths of a degree of the horizon land on it. None lands across:
// above the horizon |u| + |v| < 1, and rounding each axis half up adds less than 1/2 to each of
// |u| M and |v| M, so |k_u| + |k_v| <= M; below it the folded point has |u| + |v| > 1 and the
// same argument gives |k_u| + |k_v| >= M.
TEST(Horizon, Oct24FlattensOnlyAThinBandAndNeverCrosses) {
  const HorizonSafety s = sampled("oct12-rtn");
  EXPECT_GT(s.zeroY, 0u);
  EXPECT_EQ(s.wrongSide, 0u);
  EXPECT_LT(s.share(), 0.1);
  EXPECT_LT(s.reachDeg, 0.1);
}

}  // namespace
}  // namespace povcodec
