// The bench harness and the direction sets: published figures reproduced, rows and ratios,
// determinism. No speed is asserted (timings are benchmarks, not tests).
#include "povcodec/analysis/bench.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "povcodec/analysis/direction_sets.h"

namespace povcodec {
namespace {

double latitudeDeg(Vec3 d) {
  return std::asin(std::clamp(d.y, -1.0, 1.0)) * kDegPerRad;
}

TEST(DirectionSets, DeterministicUnitAndShaped) {
  for (DirectionSet s : kDirectionSets) {
    const auto a = makeDirections(s, 20000, 1), b = makeDirections(s, 20000, 1);
    const auto c = makeDirections(s, 20000, 2);
    ASSERT_EQ(a.size(), 20000u);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)), 0);
    EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(Vec3)), 0);
    int north = 0;
    for (const Vec3& d : a) {
      ASSERT_NEAR(length(d), 1, 1e-15);
      north += d.y > 0;
      const double lat = std::fabs(latitudeDeg(d));
      if (s == DirectionSet::poles) {
        ASSERT_GT(lat, 90 - 7.5);
      }
      if (s == DirectionSet::equator) {
        ASSERT_TRUE(lat > 1.3 && lat < 18.5) << lat;
      }
    }
    EXPECT_NEAR(north, 10000, 400) << directionSetName(s);
  }
  EXPECT_EQ(parseDirectionSet("poles"), DirectionSet::poles);
  EXPECT_FALSE(parseDirectionSet("all"));
}

// Published means on uniform directions, degrees: Cigolle et al. 2014 (oct, snorm) and
// Keinert et al. 2015 (spherical Fibonacci). Reproduced within 1%.
TEST(Bench, PublishedFiguresReproduced) {
  const auto dirs = makeDirections(DirectionSet::uniform, 300000, 1);
  const struct {
    const char* codec;
    double mean;
  } published[] = {{"oct8-rtn", 0.3371},     {"oct10-rtn", 0.0838}, {"oct12-rtn", 0.0209},
                   {"oct8-precise", 0.3136}, {"snorm8x3", 0.1702},  {"sf16", 0.3029}};
  for (const auto& p : published) {
    auto codecs = makeBenchCodecs({p.codec});
    ASSERT_TRUE(codecs) << p.codec << ": " << codecs.error().describe();
    const ErrorStats e = measureErrors(*(*codecs)[0], dirs);
    EXPECT_NEAR(e.meanDeg, p.mean, 0.01 * p.mean) << p.codec;
    EXPECT_LE(e.maxDeg, (*codecs)[0]->maxError().maxDeg + 1e-9) << p.codec;
  }
}

// No 16-bit code can beat the lower bound of a mean over 65536 equal caps, 0.2984 degrees.
TEST(Bench, No16BitCodecBeatsTheLowerBound) {
  const auto dirs = makeDirections(DirectionSet::uniform, 100000, 6);
  auto codecs = makeBenchCodecs({});
  ASSERT_TRUE(codecs);
  for (auto& c : *codecs) {
    if (c->bits() != 16) continue;
    EXPECT_GT(measureErrors(*c, dirs).meanDeg, 0.2984 * 0.995) << c->name();
  }
}

TEST(Bench, RowsRatiosAndDeterminism) {
  BenchOptions o;
  o.codecs = {"sf16", "oct8-rtn", "float3"};
  o.count = 3000;
  o.timingRounds = 1;
  auto a = runBench(o), b = runBench(o);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->rows.size(), 9u);
  EXPECT_EQ(a->rows[0].codec, "sf16");
  EXPECT_EQ(a->rows[3].codec, "oct8-rtn");
  EXPECT_EQ(a->rows[8].codec, "float3");
  EXPECT_EQ(a->rows[1].set, DirectionSet::poles);
  for (size_t i = 0; i < a->rows.size(); ++i) {
    const BenchRow &x = a->rows[i], &y = b->rows[i];
    EXPECT_EQ(x.meanDeg, y.meanDeg);  // accuracy is exactly repeatable
    EXPECT_EQ(x.sampledMaxDeg, y.sampledMaxDeg);
    EXPECT_GT(x.encodeNs, 0);
    EXPECT_GT(x.decodeVsBaseline, 0);
    EXPECT_LE(x.sampledMaxDeg, x.bound.maxDeg + 1e-9);
  }
  EXPECT_EQ(a->rows[3].encodeVsBaseline, 1.0);
  EXPECT_EQ(a->rows[3].maxKind(), "exact");
  EXPECT_EQ(a->rows[3].maxDeg(), a->rows[3].bound.maxDeg);
  EXPECT_EQ(a->rows[8].maxKind(), "sampled");
  EXPECT_EQ(a->rows[8].maxDeg(), a->rows[8].sampledMaxDeg);
  EXPECT_LT(a->rows[8].meanDeg, 1e-5);

  // The baseline is timed even when not reported.
  o.codecs = {"snorm8x3"};
  o.sets = {DirectionSet::equator};
  auto c = runBench(o);
  ASSERT_TRUE(c);
  ASSERT_EQ(c->rows.size(), 1u);
  EXPECT_TRUE(std::isfinite(c->rows[0].encodeVsBaseline));

  o.codecs = {"oct8-rtn", "no-such-codec"};
  auto bad = runBench(o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("no-such-codec"), std::string::npos);
}

TEST(Bench, EveryRegisteredCodecIsABenchCodec) {
  const auto names = benchCodecNames();
  ASSERT_GE(names.size(), codecRegistry().size() + 1);
  for (size_t i = 0; i < codecRegistry().size(); ++i)
    EXPECT_EQ(names[i], codecRegistry()[i]->name());
  EXPECT_EQ(names.back(), "float3");
  for (const char* mine : {"oct8-rtn", "oct8-precise", "oct10-rtn", "oct10-precise", "oct12-rtn",
                           "oct12-precise", "sf16", "sf16-table", "snorm8x3"})
    EXPECT_TRUE(findCodec(mine)) << mine;
}

}  // namespace
}  // namespace povcodec
