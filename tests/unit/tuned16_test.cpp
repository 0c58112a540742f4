// tuned16 (tuned16.h): the committed table is the one docs/tuned16.txt reports, fills exactly
// 2^16 codes and is mirror-symmetric; its exact worst case and mean are the ones claimed; every
// code decodes and encodes back to itself; sampling confirms the worst case from below; the fast
// nearest encoder agrees with the reference and with the search over all codes.
#include "povcodec/codecs/tuned16.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "codecs/ring_code_private.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/fs264.h"
#include "random_directions.h"

namespace povcodec {
namespace {

using test::Rng;

// The two tables: tuned16 (no row on the equator, horizon-safe) and tuned16-v1 (kept to read
// old maps), each with its tool report.
struct TableCase {
  const char* name;
  const Tuned16Table& table;
  const RingCode& ring;
  int rowCount;
  bool equatorRow;
  uint32_t firstNorthCount;  // codes of the first row at or north of the equator
  const char* report;        // docs/...
  double maxDeg, meanDeg;
};
std::vector<TableCase> tables() {
  return {{"tuned16", tuned16Table(), tuned16RingCode(), kTuned16RowCount, false, 440,
           "/docs/tuned16.txt", kTuned16MaxDeg, kTuned16MeanDeg},
          {"tuned16-v1", tuned16V1Table(), tuned16V1RingCode(), kTuned16V1RowCount, true, 400,
           "/docs/tuned16-v1.txt", kTuned16V1MaxDeg, kTuned16V1MeanDeg}};
}

TEST(Tuned16, TableFillsTheCodeSpaceAndIsSymmetric) {
  EXPECT_EQ(kTuned16RowCount, 244);
  EXPECT_EQ(kTuned16V1RowCount, 243);
  for (const TableCase& tc : tables()) {
    SCOPED_TRACE(tc.name);
    const Tuned16Table& t = tc.table;
    ASSERT_EQ(t.rowCount, tc.rowCount);
    ASSERT_EQ(t.lngCount.size(), size_t(tc.rowCount));
    uint32_t base = 0;
    for (int r = 0; r < t.rowCount; ++r) {
      EXPECT_EQ(t.latBase[r], base) << r;
      base += t.lngCount[r];
      const int m = t.rowCount - 1 - r;
      EXPECT_EQ(t.lngCount[r], t.lngCount[m]) << r;
      EXPECT_EQ(t.latitude[r], -t.latitude[m]) << r;
      EXPECT_EQ(t.lngOffset[r], t.lngOffset[m]) << r;
      EXPECT_TRUE(t.lngOffset[r] == 0.0 || t.lngOffset[r] == 0.5) << r;
      if (r > 0) {
        EXPECT_GT(t.latitude[r], t.latitude[r - 1]) << r;
      }
    }
    EXPECT_EQ(base, 65536u);
    const int north = t.rowCount / 2;  // the equator row, or the first row north of it
    EXPECT_EQ(t.latitude[north] == 0.0, tc.equatorRow);
    if (!tc.equatorRow) {
      EXPECT_GT(t.latitude[north], 0.0);
      EXPECT_EQ(t.latBase[north], 32768u);  // each hemisphere holds half the codes
    }
    EXPECT_EQ(t.latitude[t.rowCount - 1], kPi / 2);
    EXPECT_EQ(t.lngCount[0], 1u);
    EXPECT_EQ(t.lngCount[north], tc.firstNorthCount);

    const RingCode& c = tc.ring;
    EXPECT_EQ(c.codeCount(), 65536u);
    EXPECT_EQ(c.rowCount(), tc.rowCount);
    EXPECT_TRUE(c.symmetric());
    EXPECT_FALSE(c.uniform());
    // ring_code.h's condition for the two-row nearest search (the constructor enforces it).
    EXPECT_LT(c.roundingMaxErrorRad(), c.minRowGapRad());
  }
}

// The first row north of the equator sits in the middle of its latitude cell, as FS264's does
// (0.4 degrees in 0 .. 0.8): at a, the next row at 3a, so the cell is [0, 2a]. POV-Ray weighs a
// photon grazing a floor by about its elevation, so a row below the middle of its cell darkens
// such light (docs/render-impact.md, the horizon scene); tuned16-v1's equator row is at 0.
TEST(Tuned16, FirstRowIsCentredInItsCellAsFs264s) {
  const Tuned16Table& t = tuned16Table();
  const int north = t.rowCount / 2;
  const double a = t.latitude[north];
  EXPECT_GT(a, 0.0);
  EXPECT_EQ(t.latitude[north - 1], -a);
  EXPECT_EQ(t.latitude[north + 1], 3 * a);
  const RingCode& fs = fs264RingCode();
  const int fsNorth = fs.rowCount() / 2;
  EXPECT_NEAR(fs.latitude()[fsNorth + 1], 3 * fs.latitude()[fsNorth], 1e-12);
  EXPECT_EQ(tuned16V1Table().latitude[tuned16V1Table().rowCount / 2], 0.0);
}

// The table in docs/tuned16.txt (the tool's output) is the committed one, to the last bit; so is
// tuned16-v1's in docs/tuned16-v1.txt.
TEST(Tuned16, MatchesTheToolsReport) {
  for (const TableCase& tc : tables()) {
    SCOPED_TRACE(tc.name);
    std::ifstream in(std::string(POVCODEC_SOURCE_DIR) + tc.report);
    ASSERT_TRUE(in) << tc.report;
    const Tuned16Table& t = tc.table;
    const int north = t.rowCount / 2;
    const std::string figuresLine = "  " + std::string(tc.name) + " ";
    std::string line;
    bool inTable = false, sawFigures = false;
    int rows = 0;
    while (std::getline(in, line)) {
      if (line.rfind(figuresLine, 0) == 0) {
        // "  tuned16   65536 codes  max 0.509850  mean 0.300748  ..."
        std::istringstream f(line);
        std::string name, codes, maxWord, meanWord;
        double maxDeg = 0, meanDeg = 0;
        f >> name >> codes >> codes >> maxWord >> maxDeg >> meanWord >> meanDeg;
        EXPECT_EQ(maxDeg, tc.maxDeg);
        EXPECT_EQ(meanDeg, tc.meanDeg);
        sawFigures = true;
      }
      if (line.rfind("# the table", 0) == 0) {
        inTable = true;
        continue;
      }
      if (!inTable || line.empty() || line[0] == '#') {
        if (inTable && line.empty()) break;
        continue;
      }
      std::istringstream f(line);
      int k = -1;
      double latDeg = 0, offset = -1;
      std::string latRad;
      unsigned count = 0, base = 0;
      f >> k >> latDeg >> latRad >> count >> base >> offset;
      ASSERT_EQ(k, rows);
      ASSERT_LT(north + k, t.rowCount);
      const int r = north + k;
      EXPECT_EQ(std::strtod(latRad.c_str(), nullptr), t.latitude[r]) << k;
      EXPECT_EQ(count, t.lngCount[r]) << k;
      EXPECT_EQ(base, t.latBase[r]) << k;
      EXPECT_EQ(offset, t.lngOffset[r]) << k;
      ++rows;
    }
    EXPECT_EQ(rows, t.rowCount - north);
    EXPECT_TRUE(sawFigures);
  }
}

TEST(Tuned16, ExactWorstCaseAndMean) {
  for (const TableCase& tc : tables()) {
    SCOPED_TRACE(tc.name);
    const RingCode& c = tc.ring;
    const RingWorstCase trig = c.exactMaxError(RingEncoder::nearest, RingDecoder::trig);
    const RingWorstCase f32 = c.exactMaxError(RingEncoder::nearest, RingDecoder::tableF32);
    EXPECT_NEAR(trig.maxDeg, tc.maxDeg, 5e-7);
    EXPECT_NEAR(f32.maxDeg, trig.maxDeg, 1e-5);  // the float table moves codes by < 5e-8 rad
    EXPECT_NEAR(c.exactMaxError(RingEncoder::nearestReference, RingDecoder::trig).maxDeg,
                trig.maxDeg, 1e-12);
    EXPECT_NEAR(findCodec(tc.name)->maxError().maxDeg, f32.maxDeg, 1e-12);
    // The target, and better than FS264 on both counts: the worst case at least 10%
    // below FS264's.
    EXPECT_LE(trig.maxDeg, 0.55);
    EXPECT_LT(trig.maxDeg,
              0.9 * fs264RingCode().exactMaxError(RingEncoder::nearest, RingDecoder::trig).maxDeg);

    // The mean over 2^20 spherical Fibonacci directions (a fixed, evenly spread sample) matches
    // the exact integral the tool reports; FS264's mean is 0.301947.
    constexpr int kCount = 1 << 20;
    const double golden = (std::sqrt(5.0) - 1) / 2;
    double sum = 0;
    for (int i = 0; i < kCount; ++i) {
      const double y = 1 - (2.0 * i + 1) / kCount, r = std::sqrt(1 - y * y);
      const double f = i * golden, lng = 2 * kPi * (f - std::floor(f));
      const Vec3 v{r * std::cos(lng), y, r * std::sin(lng)};
      sum += angleDeg(v, c.decodeTrig(c.encodeNearest(v)));
    }
    EXPECT_NEAR(sum / kCount, tc.meanDeg, 2e-5);
    EXPECT_LE(tc.meanDeg, 0.3019);
  }
}

TEST(Tuned16, EveryCodeDecodesAndEncodesBack) {
  const RingCode& c = tuned16RingCode();
  for (uint32_t k = 0; k < c.codeCount(); ++k) {
    const Vec3 t = c.decodeTrig(k), f = c.decodeF32(k);
    ASSERT_EQ(c.encodeNearest(t), k);
    ASSERT_EQ(c.encodeNearestReference(t), k);
    ASSERT_EQ(c.encodeRounding(t), k);
    ASSERT_EQ(c.encodeNearest(f), k);
    ASSERT_EQ(tuned16Encode(tuned16Decode(static_cast<uint16_t>(k))), k);
    ASSERT_NEAR(length(t), 1.0, 3e-16);
    ASSERT_NEAR(length(f), 1.0, 1e-7);
    ASSERT_LT(angleDeg(t, f) / kDegPerRad, 5e-8);
    const Vec3 w = tuned16DecodeTrig(static_cast<uint16_t>(k));
    ASSERT_TRUE(w.x == t.x && w.y == t.y && w.z == t.z);
  }
}

TEST(Tuned16, SamplingConfirmsTheWorstCaseFromBelow) {
  const RingCode& c = tuned16RingCode();
  const RingWorstCase w = c.exactMaxError(RingEncoder::nearest, RingDecoder::trig);
  Rng rng(161);
  double sampled = 0;
  for (int i = 0; i < 2000000; ++i) {
    const Vec3 v = rng.direction();
    sampled = std::max(sampled, angleDeg(v, c.decodeTrig(c.encodeNearest(v))));
  }
  EXPECT_LE(sampled, w.maxDeg + 1e-9);
  EXPECT_GT(sampled, w.maxDeg - 0.01);
  // Close around the worst Voronoi vertex the error reaches it (to within the distance).
  double near = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 d = rng.direction();
    const Vec3 v = normalized(w.where + 1e-7 * d);
    const double e = angleDeg(v, c.decodeTrig(c.encodeNearest(v)));
    EXPECT_LE(e, w.maxDeg + 1e-9);
    near = std::max(near, e);
  }
  EXPECT_GT(near, w.maxDeg - 1e-5);
}

TEST(Tuned16, FastEncoderAgreesWithTheReference) {
  const RingCode& c = tuned16RingCode();
  Rng rng(1616);
  for (int i = 0; i < 500000; ++i) {
    const Vec3 v = rng.direction();
    const uint32_t fast = c.encodeNearest(v);
    ASSERT_EQ(fast, c.encodeNearestReference(v)) << v.x << " " << v.y << " " << v.z;
    if (i < 2000) {
      ASSERT_EQ(fast, c.encodeBruteForce(v));
    }
  }
  // Half-way between row neighbours (on the cell edge) and one ulp either side.
  for (uint32_t k = 1; k < c.codeCount() - 1; ++k) {
    const Vec3 m = normalized(c.decodeTrig(k) + c.decodeTrig(k + 1));
    for (double s : {-1.0, 0.0, 1.0}) {
      const Vec3 v{std::nextafter(m.x, s * std::numeric_limits<double>::infinity()), m.y, m.z};
      ASSERT_EQ(c.encodeNearest(v), c.encodeNearestReference(v)) << k;
    }
  }
}

TEST(Tuned16, Registered) {
  const DirectionCodec* codec = findCodec("tuned16");
  ASSERT_NE(codec, nullptr);
  EXPECT_EQ(codec->bits(), 16);
  EXPECT_EQ(codec->codeCount(), 65536u);
  EXPECT_EQ(codec->invalidInputCode(), 0u);
  EXPECT_EQ(codec->encode({0, 0, 0}), 0u);
  EXPECT_EQ(codec->encode({std::nan(""), 1, 0}), 0u);
  EXPECT_EQ(codec->encode({0, -1e300, 0}), 0u);  // the south pole
  EXPECT_EQ(codec->encode({0, 1, 0}), 65535u);   // the north pole
  const Vec3 outside = codec->decode(70000), zero = codec->decode(0);
  EXPECT_TRUE(outside.x == zero.x && outside.y == zero.y && outside.z == zero.z);
  EXPECT_TRUE(codec->maxError().exact);
}

}  // namespace
}  // namespace povcodec
