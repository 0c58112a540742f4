// FS264 (bugs.povray.org task 264, fs264.h): the table, the seed encoder against the seed's
// formulas, the nearest encoders on every code and every cell edge, special inputs, the
// decoders against the trig reference, the exact worst cases against sampling, the registry.
#include "povcodec/codecs/fs264.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

#include "codecs/ring_code_private.h"
#include "povcodec/codec.h"
#include "random_directions.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

namespace povcodec {
namespace {

using test::latLng;
using test::Rng;

// v and its six one-ulp neighbours (each component up and down).
std::vector<Vec3> withUlps(Vec3 v) {
  std::vector<Vec3> out{v};
  for (int c = 0; c < 3; ++c)
    for (double dir : {-1.0, 1.0}) {
      Vec3 w = v;
      double& x = c == 0 ? w.x : c == 1 ? w.y : w.z;
      x = std::nextafter(x, dir * std::numeric_limits<double>::infinity());
      out.push_back(w);
    }
  return out;
}

// The seed's encoder, to the letter (bugs.povray.org task 264), on the normalised vector.
uint16_t seedFormula(Vec3 d) {
  const Fs264Table& t = fs264Table();
  const int LatCount = t.rowCount;
  const Vec3 u = normalized(d);
  const double lat = std::atan2(u.y, std::sqrt(u.x * u.x + u.z * u.z));
  const double lng = std::atan2(u.z, u.x);
  const int latCode = (int)((LatCount - 1) * (lat / M_PI + 0.5) + 0.5);
  const int LC = t.lngCount[latCode];
  const int lngCode = (int)(LC * (lng / (2 * M_PI) + 0.5) + 0.5) % LC;
  return static_cast<uint16_t>(t.latBase[latCode] + lngCode);
}

// ---------------------------------------------------------------------------------------------
// The table

TEST(Fs264Table, Properties) {
  const Fs264Table& t = fs264Table();
  ASSERT_EQ(t.rowCount, 226);
  EXPECT_EQ(std::accumulate(t.lngCount.begin(), t.lngCount.end(), 0u), 65536u);
  EXPECT_EQ(t.lngCount[0], 1);
  EXPECT_EQ(t.lngCount[225], 1);
  EXPECT_EQ(t.latitude[0], -kPi / 2);
  EXPECT_EQ(t.latitude[225], kPi / 2);
  EXPECT_EQ(t.lngCount[113], 458);  // next to the equator
  EXPECT_EQ(t.lngCount[224], 6);    // next to the pole
  uint32_t base = 0;
  double sumCos = 0;
  for (int r = 0; r < 226; ++r) {
    EXPECT_EQ(t.latBase[r], base) << r;
    base += t.lngCount[r];
    EXPECT_EQ(t.lngCount[r], t.lngCount[225 - r]) << r;  // mirror-symmetric
    EXPECT_EQ(t.latitude[r], -t.latitude[225 - r]) << r;
    if (r >= 113) {
      EXPECT_EQ(t.latitude[r], (r / 225.0 - 0.5) * kPi) << r;  // the seed's lat_r
    }
    if (r > 0 && r < 225) sumCos += std::cos(t.latitude[r]);
  }
  EXPECT_EQ(t.latBase[225], 65535);
  // Every row within 1 of c cos(lat_r), c filling 2^16 (poles: 1 against an ideal of 0), and
  // the apportionment is Hamilton's: each row floor or ceil, the ceil rows of a hemisphere
  // having the larger fractional parts.
  const double c = 65534 / sumCos;
  double minUp = 1, maxDown = 0, minFromInteger = 1;
  for (int r = 1; r < 225; ++r) {
    const double ideal = c * std::cos(t.latitude[r]);
    EXPECT_LT(std::fabs(t.lngCount[r] - ideal), 1.0) << r;
    const double frac = ideal - std::floor(ideal);
    minFromInteger = std::min({minFromInteger, frac, 1 - frac});
    if (t.lngCount[r] == std::ceil(ideal))
      minUp = std::min(minUp, frac);
    else {
      EXPECT_EQ(t.lngCount[r], std::floor(ideal)) << r;
      maxDown = std::max(maxDown, frac);
    }
  }
  EXPECT_GT(minUp, maxDown);
  // Far from any rounding a different libm could change (fs264.h).
  EXPECT_GT(minUp - maxDown, 5e-3);
  EXPECT_GT(minFromInteger, 6e-4);
}

TEST(Fs264Table, ConstructionReproducesTheFixedTable) {
  const RingTable built = fsRingTable(226, 65536);
  const Fs264Table& t = fs264Table();
  ASSERT_EQ(built.lngCount.size(), 226u);
  for (int r = 0; r < 226; ++r) {
    EXPECT_EQ(built.lngCount[r], t.lngCount[r]) << r;
    EXPECT_EQ(built.latitude[r], t.latitude[r]) << r;
  }
  const RingCode& code = fs264RingCode();
  EXPECT_EQ(code.codeCount(), 65536u);
  EXPECT_TRUE(code.symmetric());
  EXPECT_TRUE(code.uniform());
  for (int r = 0; r < 226; ++r) EXPECT_EQ(code.latBase()[r], t.latBase[r]);
}

TEST(Fs264Table, Family) {
  const int expectRows[] = {56, 114, 226, 454, 908, 1814, 3630};
  for (int i = 0, bits = 12; bits <= 24; ++i, bits += 2) {
    EXPECT_EQ(fsLatCount(bits), expectRows[i]) << bits;
    const RingTable t = fsRingTable(fsLatCount(bits), uint64_t{1} << bits);
    const int L = static_cast<int>(t.lngCount.size());
    uint64_t total = 0;
    double sumCos = 0;
    for (int r = 0; r < L; ++r) {
      total += t.lngCount[r];
      EXPECT_EQ(t.lngCount[r], t.lngCount[L - 1 - r]);
      if (r > 0 && r < L - 1) sumCos += std::cos(t.latitude[r]);
    }
    EXPECT_EQ(total, uint64_t{1} << bits);
    EXPECT_EQ(t.lngCount[0], 1u);
    const double c = ((uint64_t{1} << bits) - 2) / sumCos;
    for (int r = 1; r < L - 1; ++r)
      EXPECT_LT(std::fabs(t.lngCount[r] - c * std::cos(t.latitude[r])), 1.0) << bits << " " << r;
  }
}

// ---------------------------------------------------------------------------------------------
// Encoders

// Code centres, seed cell edges and corners (latitude half-way between rows, longitude half-way
// between codes), each with its one-ulp neighbours.
std::vector<Vec3> edgePoints(uint32_t code) {
  const Fs264Table& t = fs264Table();
  const int r = fs264RingCode().rowOf(code);
  const uint32_t j = code - t.latBase[r], n = t.lngCount[r];
  const double lat = t.latitude[r], step = kPi / 225;
  const double lng = (static_cast<double>(j) / n - 0.5) * 2 * kPi, h = kPi / n;
  std::vector<Vec3> base = {fs264DecodeTrig(static_cast<uint16_t>(code)), latLng(lat, lng + h),
                            latLng(lat + step / 2, lng), latLng(lat + step / 2, lng + h)};
  std::vector<Vec3> out;
  for (Vec3 b : base)
    for (Vec3 v : withUlps(b)) out.push_back(v);
  return out;
}

// encodeNearestMany (in one batch: the AVX2 kernel where the CPU has it) against the reference.
void expectBatchEqualsReference(const std::vector<Vec3>& in) {
  const RingCode& c = fs264RingCode();
  std::vector<uint32_t> codes(in.size());
  c.encodeNearestMany(in, codes);
  for (size_t i = 0; i < in.size(); ++i)
    ASSERT_EQ(codes[i], c.encodeNearestReference(in[i]))
        << i << ": " << in[i].x << " " << in[i].y << " " << in[i].z;
}

TEST(Fs264Encode, FastEqualsReferenceOnCentresAndCellEdges) {
  const RingCode& c = fs264RingCode();
  std::vector<Vec3> all;
  for (uint32_t k = 0; k < 65536; ++k)
    for (Vec3 v : edgePoints(k)) {
      ASSERT_EQ(c.encodeNearest(v), c.encodeNearestReference(v))
          << k << ": " << v.x << " " << v.y << " " << v.z;
      all.push_back(v);
    }
  expectBatchEqualsReference(all);
}

TEST(Fs264Encode, SeedMatchesTheSeedFormula) {
  const RingCode& c = fs264RingCode();
  for (uint32_t k = 0; k < 65536; ++k)
    for (Vec3 v : edgePoints(k)) ASSERT_EQ(c.encodeRounding(v), seedFormula(v)) << k;
  Rng rng(11);
  for (int i = 0; i < 300000; ++i) {
    const Vec3 v = rng.direction();
    ASSERT_EQ(fs264EncodeSeed(v), seedFormula(v)) << i;
  }
}

TEST(Fs264Encode, FastEqualsReferenceOnVoronoiVertices) {
  // Circumcentres of two codes adjacent in a row and one of the next row: where three cells
  // meet and every score comparison is a near-tie.
  const RingCode& c = fs264RingCode();
  const Fs264Table& t = fs264Table();
  std::vector<Vec3> all;
  for (int r = 1; r < 224; ++r)
    for (uint32_t j = 0; j < t.lngCount[r]; ++j) {
      const Vec3 a = c.decodeTrig(t.latBase[r] + j);
      const Vec3 b = c.decodeTrig(t.latBase[r] + (j + 1) % t.lngCount[r]);
      const uint32_t apex = c.encodeNearest(latLng(t.latitude[r + 1], std::atan2(a.z, a.x)));
      for (uint32_t k : {apex, apex + 1}) {
        if (c.rowOf(k) != r + 1) continue;
        Vec3 v = normalized(cross(b - a, c.decodeTrig(k) - a));
        if (dot(v, a) < 0) v = -1.0 * v;
        for (Vec3 w : withUlps(v)) {
          ASSERT_EQ(c.encodeNearest(w), c.encodeNearestReference(w)) << r << " " << j;
          all.push_back(w);
        }
      }
    }
  expectBatchEqualsReference(all);
}

TEST(Fs264Encode, EveryCodeRoundTripsThroughEveryDecoder) {
  // decode then encode returns the code, for all three encoders and every decoder: even the
  // int8 table's 0.37 degree error stays inside every cell (measured: 0.0065 rad).
  const RingCode& c = fs264RingCode();
  for (RingDecoder d :
       {RingDecoder::trig, RingDecoder::tableF64, RingDecoder::tableF32, RingDecoder::tableI16,
        RingDecoder::tableI8, RingDecoder::tableI8Renormalised})
    for (uint32_t k = 0; k < 65536; ++k) {
      const Vec3 v = c.decode(d, k);
      ASSERT_EQ(c.encodeNearest(v), k) << ringDecoderName(d) << " " << k;
      ASSERT_EQ(c.encodeNearestReference(v), k) << ringDecoderName(d) << " " << k;
      ASSERT_EQ(c.encodeRounding(v), k) << ringDecoderName(d) << " " << k;
    }
}

// Golden direction -> code values across latitudes, south pole to north, the longitude moving
// round the circle: computed once from the encoders (fs264-nearest, fs264-seed) and held here
// so that a change to either shows. Checked independently: the seed code is the proposal's
// formula (latCode, lngCode, LatBase as the running sum of LngCount, bugs.povray.org task
// 264), and the nearest code decodes no farther from the direction than the seed code does.
// The latitudes keep clear of the row edges (-90 + 0.4 + 0.8 k degrees), where the formula's
// rounding ties and the vector's latitude may fall either side.
TEST(Fs264Encode, GoldenCodesAcrossLatitudes) {
  struct Golden {
    double latDeg, lngDeg;
    uint32_t nearest, seed;
  };
  const Golden golden[] = {
      {-89.7, -170.0, 0, 0},        {-88.3, -122.7, 9, 9},        {-80.3, -75.4, 444, 444},
      {-67.5, -28.1, 2460, 2460},   {-52.3, 19.2, 6822, 6822},    {-37.5, 66.5, 13025, 13025},
      {-23.0, 113.8, 20202, 20202}, {-9.0, 161.1, 27730, 27730},  {-0.3, -170.0, 32323, 32323},
      {0.3, -122.7, 32841, 32841},  {6.5, -75.4, 36553, 36553},   {21.0, -28.1, 44585, 44585},
      {34.0, 19.2, 51111, 51111},   {48.5, 66.5, 57327, 57327},   {61.0, 113.8, 61552, 61552},
      {73.5, 161.1, 64195, 64195},  {84.3, -170.0, 65357, 65357}, {88.9, -122.7, 65530, 65530},
      {89.8, -75.4, 65535, 65535},
  };

  const DirectionCodec* nearest = findCodec("fs264-nearest");
  const DirectionCodec* seed = findCodec("fs264-seed");
  ASSERT_NE(nearest, nullptr);
  ASSERT_NE(seed, nullptr);
  const Fs264Table& t = fs264Table();
  const int LatCount = t.rowCount;
  for (const Golden& g : golden) {
    SCOPED_TRACE(testing::Message() << "lat " << g.latDeg << ", lng " << g.lngDeg);
    const double lat = g.latDeg * M_PI / 180, lng = g.lngDeg * M_PI / 180;
    const Vec3 d = latLng(lat, lng);
    EXPECT_EQ(nearest->encode(d), g.nearest);
    EXPECT_EQ(seed->encode(d), g.seed);
    // The proposal's formula, LatBase summed here from LngCount alone.
    const int latCode = (int)((LatCount - 1) * (lat / M_PI + 0.5) + 0.5);
    const int LC = t.lngCount[latCode];
    const int lngCode = (int)(LC * (lng / (2 * M_PI) + 0.5) + 0.5) % LC;
    int latBase = 0;
    for (int r = 0; r < latCode; ++r) latBase += t.lngCount[r];
    EXPECT_EQ(g.seed, static_cast<uint32_t>(latBase + lngCode));
    EXPECT_LE(angleDeg(d, nearest->decode(g.nearest)), angleDeg(d, seed->decode(g.seed)));
  }
}

TEST(Fs264Encode, SpecialInputs) {
  const RingCode& c = fs264RingCode();
  const double denorm = std::numeric_limits<double>::denorm_min();
  std::vector<Vec3> seen;   // every input below, for one batch at the end
  auto all = [&](Vec3 d) {  // the three encoders agree with each other where they must
    seen.push_back(d);
    const uint32_t fast = c.encodeNearest(d);
    EXPECT_EQ(fast, c.encodeNearestReference(d)) << d.x << " " << d.y << " " << d.z;
    EXPECT_EQ(fs264Encode(d), fast);
    EXPECT_EQ(c.encodeRounding(d), seedFormula(d));
    return fast;
  };
  // Poles, exactly and one ulp (or a denormal) away.
  for (Vec3 d : {Vec3{0, 1, 0}, Vec3{denorm, 1, 0}, Vec3{0, 1, -denorm}, Vec3{1e-300, 1, 0},
                 Vec3{0, std::nextafter(1.0, 0.0), 0}, Vec3{1e-8, 1, 1e-8}, Vec3{0, 5, 0}})
    EXPECT_EQ(all(d), 65535u);
  for (Vec3 d : {Vec3{0, -1, 0}, Vec3{-denorm, -1, 0}, Vec3{0, -1, denorm}, Vec3{0, -1e-300, 0}})
    EXPECT_EQ(all(d), 0u);
  EXPECT_EQ(c.encodeRounding({0, 1, 0}), 65535u);
  EXPECT_EQ(c.encodeRounding({0, -1, 0}), 0u);
  // The -X seam, z = +0 and -0: the code at lng = -pi. On the equator (y = 0) rows 112 and 113
  // are exactly as far: the nearest encoders take the lower code, the seed rounds up to 113.
  const Fs264Table& t = fs264Table();
  EXPECT_EQ(all({-1, 0, 0.0}), t.latBase[112]);
  EXPECT_EQ(all({-1, 0, -0.0}), t.latBase[112]);
  EXPECT_EQ(c.encodeRounding({-1, 0, -0.0}), t.latBase[113]);
  EXPECT_EQ(all({-1, 0.3, 0.0}), all({-1, 0.3, -0.0}));
  EXPECT_EQ(all({-1, -0.7, 0.0}), all({-1, -0.7, -0.0}));
  EXPECT_EQ(all({-1, 0.3, denorm}), all({-1, 0.3, -denorm}));
  // Signed zeros anywhere change nothing.
  for (Vec3 d : {Vec3{1, 0, 0}, Vec3{0, 0, 1}, Vec3{0, 1, 0}, Vec3{0.6, 0, 0.8}}) {
    const uint32_t code = all(d);
    for (int mask = 1; mask < 8; ++mask) {
      Vec3 e = d;
      if ((mask & 1) && e.x == 0) e.x = -0.0;
      if ((mask & 2) && e.y == 0) e.y = -0.0;
      if ((mask & 4) && e.z == 0) e.z = -0.0;
      EXPECT_EQ(all(e), code);
    }
  }
  // Tiny, huge and denormal vectors: exact power-of-two scalings give the very same code;
  // decimal scalings agree between the encoders.
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 v = rng.direction();
    const uint32_t code = all(v);
    for (int e : {-900, -100, 100, 900, 1020})
      EXPECT_EQ(all({std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e)}), code);
    all(1e-30 * v);
    all(1e30 * v);
    all(1e-310 * v);
  }
  EXPECT_EQ(all({denorm, 0, 0}), all({1, 0, 0}));
  EXPECT_EQ(all({denorm, denorm, 0}), all({1, 1, 0}));
  EXPECT_EQ(all({-denorm, 0, denorm}), all({-1, 0, 1}));
  // NaN, infinite and zero: kFs264InvalidInputCode (0, the south pole) from every encoder.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (Vec3 d : {Vec3{0, 0, 0}, Vec3{-0.0, -0.0, -0.0}, Vec3{nan, 0, 0}, Vec3{0, nan, 1},
                 Vec3{inf, 0, 0}, Vec3{-inf, inf, 0}, Vec3{1, 2, -inf}}) {
    EXPECT_EQ(fs264Encode(d), kFs264InvalidInputCode);
    EXPECT_EQ(fs264EncodeSeed(d), kFs264InvalidInputCode);
    EXPECT_EQ(c.encodeNearestReference(d), kFs264InvalidInputCode);
    seen.push_back(d);
  }
  expectBatchEqualsReference(seen);
}

// ---------------------------------------------------------------------------------------------
// Decoders

TEST(Fs264Decode, VariantsAgainstTheTrigDecoder) {
  // Measured (and pinned a little above): f64 identical; f32 4.5e-8 rad, length 4.9e-8;
  // int16 (renormalised) 2.6e-5 rad, length 3.3e-16; int8 6.5e-3 rad, length 6.2e-3; int8
  // renormalised 6.5e-3 rad, length 3.3e-16. int8 is not renormalised, so it misses codec.h's
  // unit length within 1e-6 by design (the seed's "live with the consequences").
  const RingCode& c = fs264RingCode();
  struct Limit {
    RingDecoder d;
    double angle, len;
  };
  for (Limit l :
       {Limit{RingDecoder::tableF64, 0, 3e-16}, Limit{RingDecoder::tableF32, 1e-7, 1e-7},
        Limit{RingDecoder::tableI16, 3e-5, 1e-15}, Limit{RingDecoder::tableI8, 7e-3, 7e-3},
        Limit{RingDecoder::tableI8Renormalised, 7e-3, 1e-15}}) {
    double worstAngle = 0, worstLen = 0;
    for (uint32_t k = 0; k < 65536; ++k) {
      const Vec3 ref = c.decodeTrig(k), v = c.decode(l.d, k);
      if (l.d == RingDecoder::tableF64) {
        ASSERT_EQ(v.x, ref.x);
        ASSERT_EQ(v.y, ref.y);
        ASSERT_EQ(v.z, ref.z);
      }
      worstAngle = std::max(worstAngle, angleDeg(v, ref) / kDegPerRad);
      worstLen = std::max(worstLen, std::fabs(length(v) - 1));
    }
    EXPECT_LE(worstAngle, l.angle) << ringDecoderName(l.d);
    EXPECT_LE(worstLen, l.len) << ringDecoderName(l.d);
  }
  for (uint32_t k = 0; k < 65536; ++k) {
    EXPECT_NEAR(length(c.decodeTrig(k)), 1.0, 3e-16);
    EXPECT_EQ(fs264Decode(static_cast<uint16_t>(k)).x, c.decodeF32(k).x);
  }
  // Poles exactly on the axis in every variant.
  for (RingDecoder d : {RingDecoder::trig, RingDecoder::tableF32, RingDecoder::tableI16,
                        RingDecoder::tableI8, RingDecoder::tableI8Renormalised}) {
    const Vec3 n = c.decode(d, 65535), s = c.decode(d, 0);
    EXPECT_TRUE(n.x == 0 && n.y == 1 && n.z == 0) << ringDecoderName(d);
    EXPECT_TRUE(s.x == 0 && s.y == -1 && s.z == 0) << ringDecoderName(d);
  }
}

TEST(Fs264Decode, FloatTableIsTheSeedsFloats) {
  // The float decoder stores x and z per code and y per row (ring_code.h); every code, one by
  // one and in a batch, still decodes to exactly the seed's three floats of the trig centre.
  const RingCode& c = fs264RingCode();
  std::vector<uint32_t> codes(65536);
  std::iota(codes.begin(), codes.end(), 0u);
  std::vector<Vec3> batch(codes.size());
  c.decodeMany(RingDecoder::tableF32, codes, batch);
  for (uint32_t k = 0; k < 65536; ++k) {
    const Vec3 t = c.decodeTrig(k);
    const Vec3 seed{static_cast<float>(t.x), static_cast<float>(t.y), static_cast<float>(t.z)};
    for (Vec3 v : {c.decodeF32(k), batch[k]})
      ASSERT_TRUE(v.x == seed.x && v.y == seed.y && v.z == seed.z) << k;
  }
}

TEST(Fs264Decode, SouthIsTheMirrorOfNorth) {
  // The hemisphere table's index mapping: row r's code j mirrors row 225-r's code j.
  const Fs264Table& t = fs264Table();
  const RingCode& c = fs264RingCode();
  for (int r = 0; r < 113; ++r)
    for (uint32_t j = 0; j < t.lngCount[r]; ++j) {
      const uint32_t s = t.latBase[r] + j, n = t.latBase[225 - r] + j;
      for (RingDecoder d : {RingDecoder::trig, RingDecoder::tableF32, RingDecoder::tableI8}) {
        const Vec3 a = c.decode(d, s), b = c.decode(d, n);
        ASSERT_TRUE(a.x == b.x && a.y == -b.y && a.z == b.z) << r << " " << j;
      }
    }
}

// ---------------------------------------------------------------------------------------------
// Worst cases

TEST(Fs264Bounds, ExactValues) {
  const RingCode& c = fs264RingCode();
  // Nearest: a Voronoi vertex next to the south pole row's neighbour (row 1, 6 codes).
  const RingWorstCase n = c.exactMaxError(RingEncoder::nearest, RingDecoder::trig);
  EXPECT_NEAR(n.maxDeg, 0.568874252, 1e-8);
  EXPECT_TRUE(c.rowOf(n.code) == 1 || c.rowOf(n.code) == 224);
  // Seed: a cell corner of the same row (6 codes at 0.8 degrees from the pole).
  const RingWorstCase s = c.exactMaxError(RingEncoder::rounding, RingDecoder::trig);
  EXPECT_NEAR(s.maxDeg, 0.645916272, 1e-8);
  EXPECT_NEAR(c.roundingMaxErrorRad() * kDegPerRad, s.maxDeg, 1e-12);
  EXPECT_LT(c.roundingMaxErrorRad(), c.minRowGapRad());  // the two-row search's premise
  // The nearest reference encoder is the same function.
  EXPECT_EQ(c.exactMaxError(RingEncoder::nearestReference, RingDecoder::trig).maxDeg, n.maxDeg);
  // Decoders: f64 equal to trig; f32 and i16 add at most their decoding error.
  EXPECT_EQ(c.exactMaxError(RingEncoder::nearest, RingDecoder::tableF64).maxDeg, n.maxDeg);
  const double f32 = c.exactMaxError(RingEncoder::nearest, RingDecoder::tableF32).maxDeg;
  EXPECT_LE(f32, n.maxDeg + 1e-7 * kDegPerRad);
  const double i16 = c.exactMaxError(RingEncoder::nearest, RingDecoder::tableI16).maxDeg;
  EXPECT_LE(i16, n.maxDeg + 3e-5 * kDegPerRad);
}

// Dense sampling around a worst point: every sample's error is below the bound, the largest
// close to it.
double sampleAround(const RingCode& c, RingEncoder e, RingDecoder d, Vec3 where, double radius,
                    int count, uint64_t seed) {
  Rng rng(seed);
  double worst = 0;
  for (int i = 0; i < count; ++i) {
    const double s = radius * (i % 2 ? 1 : 1e-3);
    const Vec3 p =
        normalized({where.x + s * (2 * rng.unit() - 1), where.y + s * (2 * rng.unit() - 1),
                    where.z + s * (2 * rng.unit() - 1)});
    worst = std::max(worst, angleDeg(p, c.decode(d, c.encode(e, p))));
  }
  return worst;
}

TEST(Fs264Bounds, ConfirmedFromBelowBySampling) {
  const RingCode& c = fs264RingCode();
  for (RingEncoder e : {RingEncoder::nearest, RingEncoder::rounding})
    for (RingDecoder d : {RingDecoder::trig, RingDecoder::tableF32, RingDecoder::tableI16,
                          RingDecoder::tableI8, RingDecoder::tableI8Renormalised}) {
      const RingWorstCase w = c.exactMaxError(e, d);
      const double near = sampleAround(c, e, d, w.where, 1e-4, 40000, 5);
      EXPECT_LE(near, w.maxDeg + 1e-9) << ringEncoderName(e) << " " << ringDecoderName(d);
      EXPECT_GE(near, w.maxDeg - 1e-4) << ringEncoderName(e) << " " << ringDecoderName(d);
    }
  // Uniform directions never exceed the bounds either, but rarely come near the worst vertex
  // (in row 1, the 6-code ring around each pole; every other row stays below ~0.561): the
  // sampled maximum is 0.5606 to 0.5669 depending on the sample, so sampling underestimates.
  const double nearest = c.exactMaxError(RingEncoder::nearest, RingDecoder::trig).maxDeg;
  const double seed = c.exactMaxError(RingEncoder::rounding, RingDecoder::trig).maxDeg;
  Rng rng(8);
  double worstN = 0, worstS = 0, sum = 0;
  const int count = 1000000;
  for (int i = 0; i < count; ++i) {
    const Vec3 v = rng.direction();
    const double en = angleDeg(v, c.decodeTrig(c.encodeNearest(v)));
    sum += en;
    worstN = std::max(worstN, en);
    worstS = std::max(worstS, angleDeg(v, c.decodeTrig(c.encodeRounding(v))));
  }
  EXPECT_LE(worstN, nearest);
  EXPECT_LE(worstS, seed);
  EXPECT_NEAR(sum / count, 0.302, 0.001);  // the expected mean
}

// ---------------------------------------------------------------------------------------------
// The registry

TEST(Fs264Registry, Entries) {
  for (const char* name : {"fs264-nearest", "fs264-seed", "fs264-trig", "fs264-table-f64",
                           "fs264-table-i16", "fs264-table-i8", "fs264-table-i8n"}) {
    const DirectionCodec* codec = findCodec(name);
    ASSERT_NE(codec, nullptr) << name;
    EXPECT_EQ(codec->bits(), 16);
    EXPECT_EQ(codec->codeCount(), 65536u);
    EXPECT_EQ(codec->invalidInputCode(), 0u);
    EXPECT_EQ(codec->encode({0, 0, 0}), 0u);
    EXPECT_EQ(codec->decode(70000).y, -1.0);  // out of range: the south pole
    const ErrorBound b = codec->maxError();
    EXPECT_TRUE(b.exact) << name;
    EXPECT_GT(b.maxDeg, 0.56) << name;
    EXPECT_LT(b.maxDeg, 0.94) << name;
  }
  const DirectionCodec* nearest = findCodec("fs264-nearest");
  const DirectionCodec* seed = findCodec("fs264-seed");
  Rng rng(9);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 v = rng.direction();
    EXPECT_EQ(nearest->encode(v), fs264Encode(v));
    EXPECT_EQ(seed->encode(v), fs264EncodeSeed(v));
    const uint16_t k = static_cast<uint16_t>(rng.next());
    EXPECT_EQ(nearest->decode(k).z, fs264Decode(k).z);
  }
  EXPECT_NEAR(nearest->maxError().maxDeg, 0.568874, 1e-6);
  EXPECT_NEAR(seed->maxError().maxDeg, 0.645916, 1e-6);
  // The batch forms (RingCodec's own: the AVX2 kernel, one table look-up per batch) give what
  // encode and decode give, for every FS264 entry and the family.
  std::vector<Vec3> in(1000);
  for (Vec3& v : in) v = rng.direction();
  in[0] = {0, 0, 0}, in[1] = {0, 1, 0}, in[2] = {3e200, -1e200, 0};
  std::vector<uint32_t> codes(in.size());
  std::vector<Vec3> out(in.size());
  for (const auto& codec : codecRegistry()) {
    if (codec->name().rfind("fs", 0) != 0) continue;
    codec->encodeMany(in, codes);
    codes[3] = 0xFFFFFFFFu;  // out of range
    codec->decodeMany(codes, out);
    for (size_t i = 0; i < in.size(); ++i) {
      if (i != 3) {
        ASSERT_EQ(codes[i], codec->encode(in[i])) << codec->name() << " " << i;
      }
      const Vec3 v = codec->decode(codes[i]);
      ASSERT_TRUE(out[i].x == v.x && out[i].y == v.y && out[i].z == v.z) << codec->name() << i;
    }
  }
  for (int bits : {12, 14, 18, 20, 22, 24}) {
    const DirectionCodec* codec = findCodec("fs" + std::to_string(bits));
    ASSERT_NE(codec, nullptr) << bits;
    EXPECT_EQ(codec->bits(), bits);
    EXPECT_EQ(codec->codeCount(), uint64_t{1} << bits);
    const Vec3 v = rng.direction();
    EXPECT_LE(angleDeg(v, codec->decode(codec->encode(v))), codec->maxError().maxDeg);
  }
}

TEST(Fs264Registry, DISABLED_TabulatedFamilyBounds) {
  // Recomputes the fs20, fs22 and fs24 bounds tabulated in fs264.cpp (about 40 s).
  for (int bits : {20, 22, 24}) {
    const RingCode c(fsRingTable(fsLatCount(bits), uint64_t{1} << bits));
    const double exact = c.exactMaxError(RingEncoder::nearest, RingDecoder::trig).maxDeg;
    std::printf("fs%d nearest exact max %.9f deg\n", bits, exact);
    EXPECT_NEAR(findCodec("fs" + std::to_string(bits))->maxError().maxDeg, exact, 1e-9);
  }
}

// Nanoseconds per call of f over 2^16 cache-resident items: the best of 20 passes.
template <class F>
double bestNs(F f) {
  double best = 1e30;
  for (int pass = 0; pass < 20; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count() / 65536 * 1e9);
  }
  return best;
}

TEST(Fs264Registry, DISABLED_Report) {
  // Mean and max error on 4 million uniform directions, and encode/decode speed on 2^16 of
  // them, for every ring codec in the registry (run with --gtest_also_run_disabled_tests
  // --gtest_filter=Fs264Registry.DISABLED_Report).
  Rng rng(2024);
  std::vector<Vec3> in(1 << 22);
  for (Vec3& v : in) v = rng.direction();
  std::vector<uint32_t> codes(in.size());
  std::vector<Vec3> out(in.size());
  const std::span<const Vec3> few(in.data(), 65536);
  std::vector<uint32_t> fewCodes(65536);
  std::vector<Vec3> fewOut(65536);
  for (const auto& codec : codecRegistry()) {
    const std::string name = codec->name();
    if (name.rfind("fs", 0) != 0 && name != "smith16") continue;
    codec->encodeMany(in, codes);
    codec->decodeMany(codes, out);
    double sum = 0, worst = 0;
    for (size_t i = 0; i < in.size(); ++i) {
      const double e = angleDeg(in[i], out[i]);
      sum += e;
      worst = std::max(worst, e);
    }
    const double enc = bestNs([&] { codec->encodeMany(few, fewCodes); });
    const double dec = bestNs([&] { codec->decodeMany(fewCodes, fewOut); });
    std::printf(
        "%-16s mean %.4f  sampled max %.4f  exact max %.6f  encode %5.1f ns  decode %5.1f ns\n",
        name.c_str(), sum / in.size(), worst, codec->maxError().maxDeg, enc, dec);
  }
  const RingCode& c = fs264RingCode();
  for (RingEncoder e : {RingEncoder::nearest, RingEncoder::nearestReference, RingEncoder::rounding})
    std::printf("FS264 encoder %-18s %5.1f ns\n", ringEncoderName(e).c_str(), bestNs([&] {
                  for (size_t i = 0; i < 65536; ++i) fewCodes[i] = c.encode(e, few[i]);
                }));
}

}  // namespace
}  // namespace povcodec
