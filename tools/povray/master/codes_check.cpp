// Compares the direction codes of the patched POV-Ray master (codes_pov.cpp over the tree's
// core/lighting/photondirection.cpp) with povcodec's, bit for bit: the FS264 encode with
// fs264-nearest and the Oct24 encode with oct24 on every code centre, cell edges (and one ulp
// either side), special inputs and 10^6 random directions; the decodes with povcodec's
// (fs264: its float table; oct24: the double inverse map) for every code. Prints a line per
// set; exits 1 on any difference. Built and run by tests/povray/master_codes.sh.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/vec3.h"
#include "ring_code_private.h"  // the rows of FS264's ring code (private to povcodec, src/core/codecs)

extern "C" {
unsigned int pov_fs264_encode(double x, double y, double z);
void pov_fs264_decode(unsigned int code, double* out);
unsigned int pov_oct24_encode(double x, double y, double z);
void pov_oct24_decode(unsigned int code, double* out);
const unsigned short* pov_fs264_row_counts();
}

using povcodec::Vec3;

namespace {

int failures = 0;

struct Tally {
  std::string what;
  uint64_t n = 0, differ = 0;
  void report() {
    std::printf("%s: %llu inputs, %llu differ\n", what.c_str(), (unsigned long long)n,
                (unsigned long long)differ);
    if (differ) ++failures;
  }
};

void encodeBoth(Tally& t, bool fs264, Vec3 d) {
  ++t.n;
  const uint32_t mine = fs264 ? povcodec::fs264Encode(d) : povcodec::oct24Encode(d);
  const uint32_t theirs = fs264 ? pov_fs264_encode(d.x, d.y, d.z) : pov_oct24_encode(d.x, d.y, d.z);
  if (mine != theirs && ++t.differ <= 5)
    std::printf("  %s: (%.17g, %.17g, %.17g): povcodec %u, POV-Ray %u\n", t.what.c_str(), d.x, d.y,
                d.z, mine, theirs);
}

// d and one ulp either side in each component.
void encodeAround(Tally& t, bool fs264, Vec3 d) {
  encodeBoth(t, fs264, d);
  for (int c = 0; c < 3; ++c)
    for (double to : {-2.0, 2.0}) {
      Vec3 e = d;
      double& v = c == 0 ? e.x : c == 1 ? e.y : e.z;
      v = std::nextafter(v, to);
      encodeBoth(t, fs264, e);
    }
}

Vec3 latLng(double lat, double lng) {
  return {std::cos(lat) * std::cos(lng), std::sin(lat), std::cos(lat) * std::sin(lng)};
}

bool sameBits(const double* a, Vec3 b) {
  const double v[3] = {b.x, b.y, b.z};
  return std::memcmp(a, v, sizeof v) == 0;
}

double angleDeg(const double* a, Vec3 b) {
  return povcodec::angleDeg({a[0], a[1], a[2]}, b);
}

void specials(Tally& t, bool fs264) {
  const double inf = std::numeric_limits<double>::infinity(),
               nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 cases[] = {{0, 0, 0},
                        {nan, 0, 0},
                        {0, inf, 0},
                        {1, 0, 0},
                        {-1, 0, 0},
                        {0, 1, 0},
                        {0, -1, 0},
                        {0, 0, 1},
                        {0, 0, -1},
                        {-0.0, 1, -0.0},
                        {-0.0, -1, 0},
                        {1e-310, 0, 0},
                        {1e-300, -1e-300, 2e-300},
                        {1e300, 1e300, -1e300},
                        {1, 1, 1},
                        {-1, -1, -1},
                        {0.5, -0.0, -0.5},
                        {-0.5, 0.0, -0.0}};
  for (Vec3 d : cases) encodeAround(t, fs264, d);
}

}  // namespace

int main() {
  std::mt19937_64 rng(264);
  std::normal_distribution<double> normal;
  auto randomDirection = [&] {
    Vec3 d;
    do d = {normal(rng), normal(rng), normal(rng)};
    while (d.x == 0 && d.y == 0 && d.z == 0);
    return d;
  };
  std::uniform_real_distribution<double> exponent(-250, 250);

  // ---- FS264 ----
  const povcodec::RingCode& ring = povcodec::fs264RingCode();
  const auto lat = ring.latitude();
  const auto count = ring.lngCount();
  {
    Tally t{"fs264 row counts"};
    const unsigned short* rows = pov_fs264_row_counts();
    for (int r = 0; r < ring.rowCount(); ++r, ++t.n)
      if (rows[r] != count[r]) ++t.differ;
    t.report();
  }
  {
    Tally t{"fs264 encode, code centres (trig and float decode, +-1 ulp)"};
    for (uint32_t k = 0; k < povcodec::kFs264CodeCount; ++k) {
      encodeAround(t, true, ring.decodeTrig(k));
      encodeBoth(t, true, povcodec::fs264Decode(uint16_t(k)));
    }
    t.report();
  }
  {
    Tally t{"fs264 encode, cell edges (+-1 ulp): longitude midpoints and row midlines"};
    for (int r = 0; r < ring.rowCount(); ++r) {
      const uint32_t n = count[r];
      for (uint32_t j = 0; j < n; ++j) {
        const double lngC = (double(j) / n - 0.5) * 2 * povcodec::kPi;
        const double lngM = ((j + 0.5) / n - 0.5) * 2 * povcodec::kPi;
        if (n > 1) encodeAround(t, true, latLng(lat[r], lngM));
        if (r + 1 < ring.rowCount()) {
          const double mid = (lat[r] + lat[r + 1]) / 2;
          encodeAround(t, true, latLng(mid, lngC));
          encodeAround(t, true, latLng(mid, lngM));
        }
      }
    }
    t.report();
  }
  {
    Tally t{"fs264 encode, special inputs (+-1 ulp)"};
    specials(t, true);
    t.report();
  }
  {
    Tally t{"fs264 encode, 10^6 random directions (and 10^5 scaled by 1e-250 .. 1e250)"};
    for (int i = 0; i < 1000000; ++i) encodeBoth(t, true, randomDirection());
    for (int i = 0; i < 100000; ++i) {
      const double s = std::pow(10.0, exponent(rng));
      const Vec3 d = randomDirection();
      encodeBoth(t, true, {d.x * s, d.y * s, d.z * s});
    }
    t.report();
  }
  {
    Tally t{"fs264 decode of every code vs povcodec's fs264Decode (float table), bit for bit"};
    double maxTrig = 0;
    for (uint32_t k = 0; k < povcodec::kFs264CodeCount; ++k, ++t.n) {
      double d[3];
      pov_fs264_decode(k, d);
      if (!sameBits(d, povcodec::fs264Decode(uint16_t(k))) && ++t.differ <= 5)
        std::printf("  code %u decodes differently\n", k);
      maxTrig = std::max(maxTrig, angleDeg(d, ring.decodeTrig(k)));
    }
    t.report();
    std::printf(
        "fs264 decode vs the double cos/sin centre (povcodec fs264DecodeTrig): max %.3g deg\n",
        maxTrig);
  }

  // ---- Oct24 ----
  const povcodec::OctahedralCodec& oct = povcodec::oct24Codec();
  const double m = 2047;
  {
    Tally t{"oct24 encode, every code centre"};
    for (uint32_t k = 0; k < povcodec::kOct24CodeCount; ++k) encodeBoth(t, false, oct.decodeOne(k));
    t.report();
  }
  {
    Tally t{
        "oct24 encode, cell edges (+-1 ulp): every level's edge on both axes, 111 levels across"};
    for (int i = 0; i <= 4095; ++i)
      for (int j = 0; j < 4095; j += 37) {
        const double e = (i - m - 0.5) / m, c = (j - m) / m;
        if (e < -1 || e > 1) continue;
        encodeAround(t, false, povcodec::octahedralUnproject({e, c}));
        encodeAround(t, false, povcodec::octahedralUnproject({c, e}));
      }
    t.report();
  }
  {
    Tally t{"oct24 encode, special inputs (+-1 ulp)"};
    specials(t, false);
    t.report();
  }
  {
    Tally t{"oct24 encode, 10^6 random directions (and 10^5 scaled by 1e-250 .. 1e250)"};
    for (int i = 0; i < 1000000; ++i) encodeBoth(t, false, randomDirection());
    for (int i = 0; i < 100000; ++i) {
      const double s = std::pow(10.0, exponent(rng));
      const Vec3 d = randomDirection();
      encodeBoth(t, false, {d.x * s, d.y * s, d.z * s});
    }
    t.report();
  }
  {
    Tally t{"oct24 decode of every code (and 1000 above the last) vs povcodec's, bit for bit"};
    for (uint32_t k = 0; k < povcodec::kOct24CodeCount + 1000; ++k, ++t.n) {
      double d[3];
      pov_oct24_decode(k, d);
      if (!sameBits(d, povcodec::oct24Decode(k)) && ++t.differ <= 5)
        std::printf("  code %u decodes differently\n", k);
    }
    t.report();
  }
  std::printf("%s\n", failures ? "DIFFERENT" : "all the same");
  return failures ? 1 : 0;
}
