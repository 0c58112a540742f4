// The stability matrix over the whole registry, a harness that can fail, and the naive
// formulas that lose precision next to the stable forms the codecs use.
#include "povcodec/analysis/stability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "povcodec/codecs/fibonacci.h"
#include "povcodec/codecs/octahedral.h"

namespace povcodec {
namespace {

TEST(Stability, ValidInputsPassForEveryCodec) {
  auto r = runStability(std::vector<std::string>{});
  ASSERT_TRUE(r) << r.error().describe();
  ASSERT_EQ(r->rows.size(), benchCodecNames().size());
  ASSERT_EQ(r->families, stabilityFamilyNames());
  for (const auto& row : r->rows)
    for (size_t f = 0; f < row.cells.size(); ++f) {
      const StabilityCell& c = row.cells[f];
      if (r->familyValid[f]) {
        EXPECT_GT(c.inputs, 0u) << row.codec << ", " << r->families[f] << " did not run";
      }
      if (!r->familyValid[f] || c.pass()) continue;
      ADD_FAILURE() << row.codec << ", " << r->families[f] << ": " << c.failure;
    }
}

// The int8 table without renormalisation (the seed discussion's trade-off) misses the 1e-6 unit
// length every other codec keeps: it states sqrt(3)/254, its quantisation's bound, and the
// matrix holds it to that. Shown here from its decoded codes, not from the stated figure.
TEST(Precision, Int8TableWithoutRenormalisationMissesUnitLength) {
  const DirectionCodec* raw = findCodec("fs264-table-i8");
  const DirectionCodec* renorm = findCodec("fs264-table-i8n");
  ASSERT_TRUE(raw && renorm);
  double worstRaw = 0, worstRenorm = 0;
  for (uint32_t c = 0; c < raw->codeCount(); ++c) {
    worstRaw = std::max(worstRaw, std::fabs(length(raw->decode(c)) - 1));
    worstRenorm = std::max(worstRenorm, std::fabs(length(renorm->decode(c)) - 1));
  }
  EXPECT_GT(worstRaw, 1e-3);  // measured 6.2e-3
  EXPECT_LE(worstRaw, raw->lengthTolerance());
  EXPECT_NEAR(raw->lengthTolerance(), std::sqrt(3.0) / 254, 1e-12);
  EXPECT_LE(worstRenorm, 1e-12);
  EXPECT_EQ(renorm->lengthTolerance(), 1e-6);
  auto r = runStability(std::vector<std::string>{"fs264-table-i8"});
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->validInputsPass());
  EXPECT_EQ(r->rows.at(0).lengthTolerance, raw->lengthTolerance());
}

TEST(Stability, InvalidInputsAndCellHooksForTheseCodecs) {
  auto r = runStability(std::vector<std::string>{"oct8-rtn", "oct8-precise", "oct10-rtn",
                                                 "oct12-precise", "oct12-rtn", "sf16", "sf16-table",
                                                 "snorm8x3", "float3", "legacy-centre"});
  ASSERT_TRUE(r);
  for (const auto& row : r->rows)
    for (size_t f = 0; f < row.cells.size(); ++f) {
      const StabilityCell& c = row.cells[f];
      EXPECT_TRUE(c.pass()) << row.codec << ", " << r->families[f] << ": " << c.failure;
      if (r->families[f] == "cells") {
        EXPECT_GT(c.inputs, 0u) << row.codec;
      }
    }
  EXPECT_FALSE(runStability(std::vector<std::string>{"nope"}));
}

// The ring codes' cell hook reaches each encoder's exact worst case (a cell corner for the
// rounding encoder, a Voronoi vertex for the nearest ones), so a bound stated even 1e-6 degrees
// too small fails the matrix; at 2^18 codes and beyond (no Voronoi search) it still runs.
// Measured: fs264-nearest 0.568874, fs264-seed 0.645916, smith16 0.562227, tuned16 0.509852.
TEST(Stability, RingCodeCellsReachTheExactWorstCase) {
  const std::vector<std::string> names = {
      "fs264-nearest", "fs264-seed", "fs264-table-i16", "smith16", "tuned16", "fs12", "fs24"};
  auto r = runStability(names);
  ASSERT_TRUE(r);
  const size_t cells =
      std::find(r->families.begin(), r->families.end(), "cells") - r->families.begin();
  ASSERT_LT(cells, r->families.size());
  for (const auto& row : r->rows) {
    const StabilityCell& c = row.cells[cells];
    EXPECT_GT(c.inputs, 500u) << row.codec;
    EXPECT_TRUE(c.pass()) << row.codec << ": " << c.failure;
    // fs24: no Voronoi search; fs264-table-i16: its int16 rounding moves the worst case to a
    // vertex outside the sample (cells reach 0.56911 of its 0.56950).
    if (row.codec == "fs24" || row.codec == "fs264-table-i16") continue;
    EXPECT_NEAR(c.worstDeg, findCodec(row.codec)->maxError().maxDeg, 1e-6) << row.codec;
  }
  EXPECT_TRUE(r->notRun().empty());
}

// A codec of a kind no hook knows: its cells do not run, and the report says so instead of
// counting them as passes.
TEST(Stability, CellsWithoutInputsAreNamed) {
  const OctahedralCodec oct(8, OctahedralEncode::rtn);
  struct Unhooked final : CodecBase<Unhooked> {
    const OctahedralCodec& o;
    explicit Unhooked(const OctahedralCodec& c) : o(c) {}
    std::string name() const override { return "unhooked"; }
    std::string summary() const override { return "test"; }
    int bits() const override { return 16; }
    uint64_t codeCount() const override { return o.codeCount(); }
    uint32_t invalidInputCode() const override { return o.invalidInputCode(); }
    ErrorBound maxError() const override { return o.maxError(); }
    uint32_t encodeOne(Vec3 d) const { return o.encode(d); }
    Vec3 decodeOne(uint32_t c) const { return o.decode(c); }
  } unhooked(oct);
  auto w = wrapCodec(unhooked);
  const StabilityReport r = runStability({w.get()});
  EXPECT_TRUE(r.allPass());
  EXPECT_EQ(r.notRun(), std::vector<std::string>{"unhooked: cells"});
}

// oct8-rtn with one fault each, to show the matrix catches it.
class FaultyCodec final : public CodecBase<FaultyCodec> {
 public:
  enum Fault { offByOneDegree, shortVector, nanNotInvalid, outOfRange };
  explicit FaultyCodec(Fault f) : f_(f) {}
  std::string name() const override { return "faulty"; }
  std::string summary() const override { return "test"; }
  int bits() const override { return 16; }
  uint64_t codeCount() const override { return oct_.codeCount(); }
  uint32_t invalidInputCode() const override { return oct_.invalidInputCode(); }
  ErrorBound maxError() const override { return oct_.maxError(); }
  uint32_t encodeOne(Vec3 d) const {
    if (f_ == nanNotInvalid && std::isnan(d.x)) return 7;
    if (f_ == outOfRange && d.y < -0.99 && isEncodable(d)) return 65100;
    return oct_.encode(d);
  }
  Vec3 decodeOne(uint32_t c) const {
    const Vec3 v = oct_.decode(c % oct_.codeCount());
    if (f_ == shortVector) return 0.99 * v;
    if (f_ == offByOneDegree) return normalized(v + Vec3{0.0175, 0.0175, 0.0175});
    return v;
  }

 private:
  Fault f_;
  OctahedralCodec oct_{8, OctahedralEncode::rtn};
};

TEST(Stability, TheMatrixCatchesFaults) {
  const FaultyCodec a(FaultyCodec::offByOneDegree), b(FaultyCodec::shortVector),
      c(FaultyCodec::nanNotInvalid), d(FaultyCodec::outOfRange);
  auto wa = wrapCodec(a), wb = wrapCodec(b), wc = wrapCodec(c), wd = wrapCodec(d);
  const StabilityReport r = runStability({wa.get(), wb.get(), wc.get(), wd.get()});
  auto cell = [&](size_t row, const char* family) {
    for (size_t f = 0; f < r.families.size(); ++f)
      if (r.families[f] == family) return r.rows[row].cells[f];
    return StabilityCell{};
  };
  EXPECT_EQ(cell(0, "poles").brief().substr(0, 3), "err");  // 1.4 degrees off, bound 0.96
  EXPECT_EQ(cell(1, "axes").brief(), "length");
  EXPECT_EQ(cell(2, "nan").brief(), "code");
  EXPECT_TRUE(cell(2, "axes").pass());
  EXPECT_TRUE(cell(2, "+inf").pass());
  EXPECT_EQ(cell(3, "poles").brief(), "range");
  EXPECT_FALSE(r.validInputsPass());
}

// --- Naive formulas next to the stable ones --------------------------------------------------

// Spherical Fibonacci point i in single precision, the formula as written (frac(i * (PHI-1))).
Vec3 floatPoint(uint32_t i, uint32_t n) {
  const float g = float(kGoldenRatio - 1), fi = float(i);
  const float t = fi * g;
  const float phi = 2 * float(kPi) * (t - std::floor(t));
  const float y = 1 - (2 * fi + 1) / float(n);
  const float s = std::sqrt(1 - y * y);
  return {std::cos(phi) * s, y, std::sin(phi) * s};
}

// The same in long double (64-bit mantissa), as the reference.
Vec3 longDoublePoint(uint32_t i, uint32_t n) {
  const long double g = (1 + std::sqrt(5.0L)) / 2 - 1;
  const long double t = i * g,
                    phi = 2 * 3.14159265358979323846264338327950288L * (t - std::floor(t));
  const long double a = 2.0L * i + 1, y = 1 - a / n, s = std::sqrt(a * (2.0L * n - a)) / n;
  return {double(std::cos(phi) * s), double(y), double(std::sin(phi) * s)};
}

TEST(Precision, SphericalFibonacciInFloatGivesWrongPoints) {
  constexpr uint32_t n = 65536;
  const SphericalFibonacciCodec codec(n, FibonacciDecode::formula);
  double floatWorst = 0, codecWorst = 0;
  uint32_t wrong = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 ref = longDoublePoint(i, n), f = floatPoint(i, n);
    floatWorst = std::max(floatWorst, angleDeg(ref, normalized(f)));
    codecWorst = std::max(codecWorst, angleDeg(ref, codec.decode(i)));
    // The float "point i" is nearer some other point than to point i.
    if (codec.encode(f) != i) ++wrong;
  }
  // Float: longitudes off by up to 360 * 2^-9 degrees (i * 0.618 ~ 40503 keeps 8 bits of
  // fraction) times cos(latitude): as much as the 0.8-degree spacing, so thousands of the float
  // "points" lie nearer another point.
  std::printf("float formula: worst %.3f degrees off, %u of %u points nearer another point\n",
              floatWorst, wrong, n);
  EXPECT_GT(floatWorst, 0.5);
  EXPECT_GT(wrong, n / 20);
  // The codec (double, madfrac with fma, exact-integer sin(theta)) agrees with long double.
  EXPECT_LT(codecWorst, 1e-9);
}

TEST(Precision, AcosNearOneLosesSmallAngles) {
  // Two directions 1e-8 rad apart: their dot product rounds to 1 and acos says 0.
  const double angle = 1e-8;
  const Vec3 a{1, 0, 0}, b{std::cos(angle), std::sin(angle), 0};
  const double naive = std::acos(std::min(1.0, dot(a, b))) * kDegPerRad;
  const double stable = angleDeg(a, b);  // atan2(|a x b|, a.b): what bench and stability use
  EXPECT_EQ(naive, 0.0);
  EXPECT_NEAR(stable, angle * kDegPerRad, 1e-12 * stable);
  // float3's errors (about 1e-6 degrees) are of this size: acos would report most as 0.
}

}  // namespace
}  // namespace povcodec
