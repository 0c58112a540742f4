// The stability matrix over the whole registry, a harness that can fail, and the naive
// formulas that lose precision next to the stable forms the codecs use.
#include "povcodec/stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "povcodec/codecs/fibonacci.h"
#include "povcodec/codecs/octahedral.h"

namespace povcodec {
namespace {

// Contract failures of codecs owned elsewhere, known and reported to their owners; the matrix
// (`povcodec bench --stability`) shows them and exits 1. Each entry: codec, failing check.
//  - fs264-table-i8: the seed's int8 table decoded without renormalising: length off by up to
//    4e-3, where codec.h promises unit length within 1e-6 (fs264-table-i8n renormalises).
//  - fs264-table-i16: likewise, off by up to 2.5e-5, until its decode renormalises.
const std::set<std::pair<std::string, std::string>> kKnownElsewhere = {
    {"fs264-table-i8", "length"},
    {"fs264-table-i16", "length"},
};

bool mine(const std::string& codec) {
  return codec.starts_with("oct") || codec.starts_with("sf16") || codec == "snorm8x3" ||
         codec == "float3";
}

TEST(Stability, ValidInputsPassForEveryCodec) {
  auto r = runStability(std::vector<std::string>{});
  ASSERT_TRUE(r) << r.error().describe();
  ASSERT_EQ(r->rows.size(), benchCodecNames().size());
  ASSERT_EQ(r->families, stabilityFamilyNames());
  for (const auto& row : r->rows)
    for (size_t f = 0; f < row.cells.size(); ++f) {
      const StabilityCell& c = row.cells[f];
      if (r->familyValid[f] && r->families[f] != "cells") {
        EXPECT_GT(c.inputs, 0u);
      }
      if (!r->familyValid[f] || c.pass()) continue;
      if (!mine(row.codec) && kKnownElsewhere.contains({row.codec, c.brief()})) continue;
      ADD_FAILURE() << row.codec << ", " << r->families[f] << ": " << c.failure;
    }
}

TEST(Stability, InvalidInputsAndCellHooksForTheseCodecs) {
  auto r = runStability(std::vector<std::string>{"oct8-rtn", "oct8-precise", "oct10-rtn",
                                                 "oct12-precise", "sf16", "sf16-table", "snorm8x3",
                                                 "float3", "legacy-centre"});
  ASSERT_TRUE(r);
  for (const auto& row : r->rows)
    for (size_t f = 0; f < row.cells.size(); ++f) {
      const StabilityCell& c = row.cells[f];
      EXPECT_TRUE(c.pass()) << row.codec << ", " << r->families[f] << ": " << c.failure;
      if (r->families[f] == "cells") {
        EXPECT_EQ(c.inputs > 0, row.codec != "float3") << row.codec;
      }
    }
  EXPECT_FALSE(runStability(std::vector<std::string>{"nope"}));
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
