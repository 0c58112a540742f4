// Ring codes: the machinery FS264, the FS family and Smith et al. 2012 share. The math, and
// why each step is exact, is in ring_code.h. Order: table set-up, reference encoders, the fast
// encoder, decoders, exact worst cases, the DirectionCodec wrapper.
#include "povcodec/codecs/ring_code.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define POVCODEC_RING_AVX2 1
#include <immintrin.h>
#else
#define POVCODEC_RING_AVX2 0
#endif

#include "povcodec/codec.h"

namespace povcodec {

namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr double kHalfPi = kPi / 2;

// Angle between two directions, radians, accurate for tiny angles (see angleDeg in vec3.h).
double angleRad(Vec3 a, Vec3 b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

Vec3 latLngDirection(double lat, double lng) {
  const double c = std::cos(lat);
  return {c * std::cos(lng), std::sin(lat), c * std::sin(lng)};
}

// j mod n; the encoders only ever pass -1 .. n+1, which takes no division.
uint32_t wrap(int64_t j, uint32_t n) {
  const int64_t nn = n;
  if (j < 0) j += nn;
  if (j >= nn) j -= nn;
  if (j < 0 || j >= nn) j = ((j % nn) + nn) % nn;
  return static_cast<uint32_t>(j);
}

// cos(x): Taylor to x^14 for |x| <= 1.1 (error < 3e-13), libm beyond (rows of < 6 codes).
double cosNear(double x) {
  const double x2 = x * x;
  if (x2 > 1.21) return std::cos(x);
  return 1 + x2 * (-1.0 / 2 +
                   x2 * (1.0 / 24 +
                         x2 * (-1.0 / 720 +
                               x2 * (1.0 / 40320 +
                                     x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600 +
                                                                  x2 * (-1.0 / 87178291200.0)))))));
}

// floor for |t| < 2^62, without a libm call (baseline x86-64 has no SSE4.1 roundsd).
int64_t floorToInt(double t) {
  const int64_t i = static_cast<int64_t>(t);
  return i - (t < static_cast<double>(i));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Decode tables for the stored hemisphere (rows >= northRow_; the whole sphere when the table is
// not symmetric). Each is built on first use.

template <class T>
struct RingCode::Hemisphere {
  std::atomic<const T*> ready{nullptr};  // data.data() once built (std::call_once costs a
  std::mutex building;                   // thread-local set-up on every call in libstdc++)
  std::vector<T> data;                   // 3 per stored code
};

struct RingCode::HemisphereTables {
  Hemisphere<double> f64;
  Hemisphere<float> f32;
  Hemisphere<int16_t> i16;
  Hemisphere<int8_t> i8;
};

// ---------------------------------------------------------------------------------------------
// Table set-up

RingCode::RingCode(RingTable t) {
  const size_t rows = t.latitude.size();
  if (rows < 2 || t.lngCount.size() != rows)
    throw std::invalid_argument("ring code: need >= 2 rows and one count per row");
  if (t.lngOffset.empty()) t.lngOffset.assign(rows, 0.0);
  if (t.lngOffset.size() != rows) throw std::invalid_argument("ring code: one offset per row");
  lat_ = std::move(t.latitude);
  count_ = std::move(t.lngCount);
  offset_ = std::move(t.lngOffset);
  const int L = rowCount();

  uint64_t total = 0;
  base_.resize(rows + 1);
  for (int r = 0; r < L; ++r) {
    if (!(lat_[r] >= -kHalfPi && lat_[r] <= kHalfPi) || (r > 0 && !(lat_[r] > lat_[r - 1])))
      throw std::invalid_argument("ring code: latitudes must increase within [-pi/2, pi/2]");
    if (count_[r] < 1) throw std::invalid_argument("ring code: a row without codes");
    if (std::fabs(lat_[r]) == kHalfPi && count_[r] != 1)
      throw std::invalid_argument("ring code: a pole row must hold exactly one code");
    if (!(offset_[r] >= 0 && offset_[r] < 1))
      throw std::invalid_argument("ring code: offsets are in cells, 0 <= o < 1");
    base_[r] = static_cast<uint32_t>(total);
    total += count_[r];
    if (total > (uint64_t{1} << 32) - 1) throw std::invalid_argument("ring code: > 2^32 codes");
  }
  base_[L] = static_cast<uint32_t>(total);
  codeCount_ = static_cast<uint32_t>(total);

  symmetric_ = true;
  uniform_ = true;
  minGap_ = kPi;
  for (int r = 0; r < L; ++r) {
    const int m = L - 1 - r;
    if (count_[r] != count_[m] || lat_[r] != -lat_[m] || offset_[r] != offset_[m])
      symmetric_ = false;
    if (std::fabs(lat_[r] - (static_cast<double>(r) / (L - 1) - 0.5) * kPi) > 1e-12)
      uniform_ = false;
    if (r > 0) minGap_ = std::min(minGap_, lat_[r] - lat_[r - 1]);
  }

  // sin and cos of each row's latitude; on a symmetric table the south rows copy the north ones
  // with the sign of sin flipped, so that mirroring y is exact in every decoder.
  sinLat_.resize(L);
  cosLat_.resize(L);
  for (int r = 0; r < L; ++r) {
    if (std::fabs(lat_[r]) == kHalfPi) {
      sinLat_[r] = lat_[r] > 0 ? 1.0 : -1.0;
      cosLat_[r] = 0.0;
    } else {
      sinLat_[r] = std::sin(lat_[r]);
      cosLat_[r] = std::cos(lat_[r]);
    }
  }
  if (symmetric_) {
    for (int r = 0; r < L / 2; ++r) {
      sinLat_[r] = -sinLat_[L - 1 - r];
      cosLat_[r] = cosLat_[L - 1 - r];
    }
  }
  northRow_ = symmetric_ ? L / 2 : 0;
  northBase_ = base_[northRow_];

  // rowOf: buckets of 2^codeShift_ codes, about an eighth of an average row, or smaller (down
  // to 2^16 buckets) until no bucket holds two row boundaries: then one step finishes.
  const double avgRow = static_cast<double>(codeCount_) / L;
  codeShift_ = 0;
  while ((2.0 * (1u << codeShift_)) * 8 <= avgRow && codeShift_ < 24) ++codeShift_;
  auto rowOfCode = [&](uint32_t code) {
    return static_cast<int>(std::upper_bound(base_.begin(), base_.end() - 1, code) - base_.begin() -
                            1);
  };
  for (;;) {
    const uint32_t buckets = ((codeCount_ - 1) >> codeShift_) + 1;
    codeBucketRow_.resize(buckets);
    codeSteps_ = 0;
    for (uint32_t b = 0; b < buckets; ++b) {
      const uint32_t first = b << codeShift_;
      const uint32_t last =
          std::min<uint64_t>(uint64_t(first) + (1u << codeShift_), codeCount_) - 1;
      codeBucketRow_[b] = rowOfCode(first);
      codeSteps_ = std::max(codeSteps_, rowOfCode(last) - codeBucketRow_[b]);
    }
    if (codeSteps_ <= 1 || codeShift_ == 0 || 2 * uint64_t(buckets) > (1u << 16)) break;
    --codeShift_;
  }
  // Decoders: code + shift (mod 2^32) is the code's index in the stored hemisphere; a south
  // row r is stored as row L-1-r with the same j, y negated.
  hemisphereShift_.resize(L);
  hemisphereSign_.resize(L);
  for (int r = 0; r < L; ++r) {
    const bool south = r < northRow_;
    hemisphereShift_[r] = (south ? base_[L - 1 - r] - base_[r] : 0u) - northBase_;
    hemisphereSign_[r] = south ? -1.0 : 1.0;
  }

  decodeRows_.resize(L);
  for (int r = 0; r < L; ++r)
    decodeRows_[r] = {base_[r + 1], hemisphereShift_[r],
                      static_cast<double>(static_cast<float>(sinLat_[r]))};

  // Fast encoder: t = lng * n/(2 pi) + (n/2 - o) per row.
  lngScale_.resize(L);
  lngShift_.resize(L);
  uint32_t maxCount = 1;
  for (int r = 0; r < L; ++r) {
    lngScale_[r] = count_[r] / kTwoPi;
    lngShift_[r] = count_[r] / 2.0 - offset_[r];
    maxCount = std::max(maxCount, count_[r]);
  }
  // The polynomial arctangent's 3e-10 rad must stay far inside the margin (ring_code.h).
  if (maxCount * 3e-10 / kTwoPi > kLngMargin / 64)
    throw std::invalid_argument("ring code: rows too long for the fast encoder's margin");
  // Row search buckets (rowBelow), each narrower than the smallest row gap in its variable:
  // y where |y| < kPolarY, h = cos(lat) beyond. A bucket's row is the highest row below the
  // bucket's lower end (less a rounding allowance), so the search only ever steps up from it.
  const double polarH = std::sqrt(1 - kPolarY * kPolarY);
  double gapY = 2, gapH = 1;
  for (int r = 0; r + 1 < L; ++r) {
    if (std::fabs(sinLat_[r]) < kPolarY || std::fabs(sinLat_[r + 1]) < kPolarY)
      gapY = std::min(gapY, sinLat_[r + 1] - sinLat_[r]);
    if (cosLat_[r] < polarH * 1.01 || cosLat_[r + 1] < polarH * 1.01)
      if ((lat_[r] >= 0) == (lat_[r + 1] >= 0))
        gapH = std::min(gapH, std::fabs(cosLat_[r + 1] - cosLat_[r]));
  }
  int yBuckets = 1, hBuckets = 1;
  while (yBuckets * gapY < 2 * kPolarY) yBuckets *= 2;
  while (hBuckets * gapH < polarH * 1.01) hBuckets *= 2;
  hBucketScale_ = hBuckets / (polarH * 1.01);
  sinLatPadded_ = sinLat_;
  sinLatPadded_.push_back(std::numeric_limits<double>::infinity());
  cosLatPadded_ = cosLat_;
  cosLatPadded_.push_back(std::numeric_limits<double>::quiet_NaN());  // every comparison false
  // Highest r with pass(r), 0 if none; every pass below holds on a prefix of the ascending rows,
  // so a bisection finds it (a scan per bucket was about 0.6 ms of FS264's construction here,
  // paid by every convert; the same rows for every registered ring code, checked when changed).
  auto below = [&](auto pass) {
    int lo = 1, hi = L;  // the first r >= 1 without pass(r) is in [lo, hi]
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (pass(mid))
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo - 1;
  };
  constexpr double kTol = 1e-12;
  // Twice as many y buckets until none holds two row boundaries: the kernel takes one step.
  for (;;) {
    yBucketScale_ = yBuckets / (2 * kPolarY);
    yRowSteps_ = 0;
    yBucketRow_.resize(yBuckets + 1);
    for (int b = 0; b < yBuckets; ++b) {
      const double lo = b / yBucketScale_ - kPolarY - kTol,
                   hi = (b + 1) / yBucketScale_ - kPolarY + kTol;
      yBucketRow_[b] = below([&](int r) { return sinLat_[r] <= lo; });
      yRowSteps_ =
          std::max(yRowSteps_, below([&](int r) { return sinLat_[r] <= hi; }) - yBucketRow_[b]);
    }
    if (yRowSteps_ <= 1 || yBuckets >= (1 << 20)) break;
    yBuckets *= 2;
  }
  yBucketRow_[yBuckets] = yBucketRow_[yBuckets - 1];  // y just below kPolarY may round up to it
  rowSteps_ = yRowSteps_;
  // North: rows with lat >= 0 and cos(lat) >= h; south: rows with lat < 0 and cos(lat) <= h.
  hBucketNorth_.resize(hBuckets);
  hBucketSouth_.resize(hBuckets);
  for (int b = 0; b < hBuckets; ++b) {
    const double lo = b / hBucketScale_ - kTol, hi = (b + 1) / hBucketScale_ + kTol;
    auto north = [&](double h) {
      return below([&](int r) { return lat_[r] < 0 || cosLat_[r] >= h; });
    };
    auto south = [&](double h) {
      return below([&](int r) { return lat_[r] < 0 && cosLat_[r] <= h; });
    };
    hBucketNorth_[b] = north(hi);
    hBucketSouth_[b] = south(lo);
    rowSteps_ = std::max({rowSteps_, north(lo) - hBucketNorth_[b], south(hi) - hBucketSouth_[b]});
  }

  // The kernel's row search (K1): one key, ascending with latitude, for points and rows
  // alike: y where |y| < kPolarY, copysign(2 - h, y) in the polar caps (h = cos(lat); the caps'
  // keys lie in [-2, -1.8] and [1.8, 2], beyond every other), buckets on the key over [-2, 2]
  // (twice as many until none holds two row keys), and one step. The north pole's key is
  // +inf: the kernel never steps onto the pole, whose pair (the row below it, the pole) holds
  // every point up to the pole itself.
  {
    constexpr double inf = std::numeric_limits<double>::infinity();
    kernelKey_.assign(L + 1, inf);
    for (int r = 0; r < L; ++r) {
      const bool pole = cosLat_[r] == 0 && lat_[r] > 0;
      kernelKey_[r] = pole ? inf : kernelKeyOf(sinLat_[r], cosLat_[r]);
    }
    int buckets = 256;
    for (;;) {
      kernelKeyScale_ = buckets / 4.0;
      kernelKeySteps_ = 0;
      kernelBucketRow_.resize(buckets + 1);
      for (int b = 0; b < buckets; ++b) {
        const double lo = b / kernelKeyScale_ - 2 - kTol, hi = (b + 1) / kernelKeyScale_ - 2 + kTol;
        kernelBucketRow_[b] = below([&](int r) { return kernelKey_[r] <= lo; });
        kernelKeySteps_ =
            std::max(kernelKeySteps_,
                     below([&](int r) { return kernelKey_[r] <= hi; }) - kernelBucketRow_[b]);
      }
      if (kernelKeySteps_ <= 1 || buckets >= (1 << 20)) break;
      buckets *= 2;
    }
    kernelBucketRow_[buckets] = kernelBucketRow_[buckets - 1];  // key 2 (the north pole)
  }

  centreTableForEncoder_ = (codeCount_ - northBase_) <= (1u << 17);

  // The kernel's rows (ring_code.h, K2 and K3). The dummy row L keeps row L-1's neighbour in
  // bounds; a pair the kernel must not decide gets pairNaN = NaN, which makes its lead NaN.
  // A pair decides when each row is a pole (one code) or holds >= kKernelMinCount codes, the
  // two rows' approximate scores are within 1e-10 of the definition's together (K3: e(q)), and
  // the within-row margin of each row that is not a pole, 0.0017 hLo cos(lat)/n^2 (K2), is
  // >= 1e-12 for the least h = hLo at which that row's code can win.
  kernelRows_.resize(L + 1);
  const bool kernelUsable = kernelKeySteps_ <= 1 && codeCount_ <= (1u << 31);
  auto isPole = [&](int q) { return cosLat_[q] == 0; };
  auto rowOk = [&](int q) { return isPole(q) ? count_[q] == 1 : count_[q] >= kKernelMinCount; };
  auto scoreError = [&](int q) {  // K3: cos polynomial, arctangent, rounding
    if (isPole(q)) return 1e-15;
    const double x = kPi / count_[q];  // the largest |dlng| the kernel accepts
    return cosLat_[q] * (std::pow(x, 10) / 3628800 + 2.5e-10 * std::sin(x)) + 1e-15;
  };
  auto marginOk = [&](int q, double hLo) {
    const double n = count_[q];
    return isPole(q) || 0.0017 * hLo * cosLat_[q] / (n * n) >= 1e-12;
  };
  auto pairOk = [&](int r) {
    if (!kernelUsable || r + 1 >= L || !rowOk(r) || !rowOk(r + 1)) return false;
    if (!(scoreError(r) + scoreError(r + 1) <= 1e-10)) return false;
    if (isPole(r) && isPole(r + 1)) return false;
    if (!isPole(r) && !isPole(r + 1)) {  // the point is between the rows: h >= the smaller cos
      const double hLo = std::min(cosLat_[r], cosLat_[r + 1]);
      return marginOk(r, hLo) && marginOk(r + 1, hLo);
    }
    // Next to a pole (K2): row q's code beats the pole only where h > s (1 - s) / cos(lat_q),
    // s = |sin(lat_q)|.
    const int q = isPole(r) ? r + 1 : r;
    const double s = std::fabs(sinLat_[q]);
    return marginOk(q, s * (1 - s) / cosLat_[q]);
  };
  for (int r = 0; r <= L; ++r) {
    KernelRow& k = kernelRows_[r];
    const uint32_t n = r < L ? count_[r] : 1;
    if (n == 1) {  // a pole (or the dummy): t + 1.5 = 1.75, so round(t) = 0, never half-way
      k.lngScale = 0;
      k.lngShift = 1.75;
      k.cellRad = 0;
    } else {
      k.lngScale = n / kTwoPi;
      k.lngShift = n / 2.0 - offset_[r] + 1.5;
      k.cellRad = kTwoPi / n;
    }
    k.sinLat = r < L ? sinLat_[r] : 1.0;
    k.cosLat = r < L ? cosLat_[r] : 0.0;
    k.pairNaN = pairOk(r) ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    k.base = r < L ? base_[r] : codeCount_;
    k.count = n;
  }

  eseed_ = computeRoundingMaxError();
  if (!(eseed_ < minGap_))
    throw std::invalid_argument(
        "ring code: rounding worst case not below the row gap; the two-row search is unproven");

  // The band between rows r and r+1 where either may hold the nearest code. A point at
  // latitude phi is at least lat[r+1] - phi from every code of row r+1, and at most
  // D_r(phi) = angle((phi, pi/n_r), (lat[r], 0)) from the nearest code of row r (the longitude
  // difference to it is at most half a cell). So row r wins outright below the root of
  // D_r(phi) = lat[r+1] - phi, and row r+1 above the root of D_{r+1}(phi) = phi - lat[r].
  // Both sides of each equation are 1-Lipschitz in phi with opposite slopes, so bisection finds
  // the roots; a 1e-9 rad allowance covers the rounding of y and sin (FS264's band is about a
  // quarter of the gap, so three points in four need one row).
  yOnlyLower_.assign(L, 2.0);  // the last row (no gap above): never "up", never "both"
  yOnlyUpper_.assign(L, 2.0);
  auto farthest = [&](int row, double phi) {
    const double h = kPi / count_[row];
    return angleRad(latLngDirection(phi, h), latLngDirection(lat_[row], 0.0));
  };
  for (int r = 0; r + 1 < L; ++r) {
    auto root = [&](auto g) {  // g increasing on [lat[r], lat[r+1]], g(lo) < 0 <= g(hi)
      double lo = lat_[r], hi = lat_[r + 1];
      for (int i = 0; i < 200 && lo < hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (g(mid) < 0 ? lo : hi) = mid;
      }
      return lo;
    };
    const double lowerWins =
        root([&](double phi) { return farthest(r, phi) - (lat_[r + 1] - phi); });
    const double upperWins =
        root([&](double phi) { return (phi - lat_[r]) - farthest(r + 1, phi); });
    yOnlyLower_[r] = std::sin(lowerWins - 1e-9);
    yOnlyUpper_[r] = std::sin(upperWins + 1e-9);
  }
  tables_ = std::make_unique<HemisphereTables>();
}

RingCode::~RingCode() = default;

int RingCode::rowOf(uint32_t code) const {
  // A fixed number of branch-free steps (codeSteps_, counted by the constructor): base_[L] is
  // codeCount_, so r never passes the last row.
  int r = codeBucketRow_[code >> codeShift_];
  for (int k = 0; k < codeSteps_; ++k) r += base_[r + 1] <= code;
  return r;
}

Vec3 RingCode::centreOf(int row, uint32_t j) const {
  if (cosLat_[row] == 0) return {0.0, sinLat_[row], 0.0};  // a pole: exactly +-Y
  // The seed's lng = (j/n - 0.5) * 2 pi, with the row's offset in cells.
  const double lng = ((j + offset_[row]) / count_[row] - 0.5) * kTwoPi;
  return {cosLat_[row] * std::cos(lng), sinLat_[row], cosLat_[row] * std::sin(lng)};
}

// ---------------------------------------------------------------------------------------------
// Reference encoders

uint32_t RingCode::encode(RingEncoder e, Vec3 d) const {
  switch (e) {
    case RingEncoder::rounding:
      return encodeRounding(d);
    case RingEncoder::nearestReference:
      return encodeNearestReference(d);
    case RingEncoder::nearest:
      break;
  }
  return encodeNearest(d);
}

uint32_t RingCode::lngRound(int row, double lng) const {
  const uint32_t n = count_[row];
  if (n == 1) return 0;
  // The seed: lngCode = (int)(LC * (lng/(2*M_PI) + 0.5) + 0.5) % LC, here with the row offset
  // (exactly the seed's arithmetic when o = 0; floor because o can make it negative).
  const double t = n * (lng / (2 * kPi) + 0.5) - offset_[row] + 0.5;
  return wrap(static_cast<int64_t>(std::floor(t)), n);
}

uint32_t RingCode::encodeRounding(Vec3 d) const {
  if (!isEncodable(d)) return kRingInvalidInputCode;
  const Vec3 u = normalized(d);
  const double lat = std::atan2(u.y, std::sqrt(u.x * u.x + u.z * u.z));
  const double lng = std::atan2(u.z, u.x);
  const int L = rowCount();
  int r;
  if (uniform_) {
    // The seed: latCode = (int)((LatCount-1) * (lat/M_PI + 0.5) + 0.5).
    r = static_cast<int>((L - 1) * (lat / kPi + 0.5) + 0.5);
  } else {
    r = static_cast<int>(std::upper_bound(lat_.begin(), lat_.end(), lat) - lat_.begin()) - 1;
    if (r >= 0 && r + 1 < L && lat >= (lat_[r] + lat_[r + 1]) / 2) ++r;
  }
  r = std::clamp(r, 0, L - 1);
  return base_[r] + lngRound(r, lng);
}

uint32_t RingCode::encodeNearestReference(Vec3 d) const {
  if (!isEncodable(d)) return kRingInvalidInputCode;
  const Vec3 u = normalized(d);
  const double lat = std::atan2(u.y, std::sqrt(u.x * u.x + u.z * u.z));
  const double lng = std::atan2(u.z, u.x);
  const int L = rowCount();
  // Rows r and r+1 with lat[r] <= lat <= lat[r+1] (ring_code.h: no other row can win).
  int r = static_cast<int>(std::upper_bound(lat_.begin(), lat_.end(), lat) - lat_.begin()) - 1;
  r = std::clamp(r, 0, L - 1);
  uint32_t best = 0;
  double bestScore = -std::numeric_limits<double>::infinity();
  auto consider = [&](uint32_t code, Vec3 c) {
    const double s = score(u, c);
    if (s > bestScore || (s == bestScore && code < best)) {
      bestScore = s;
      best = code;
    }
  };
  for (int q = r; q <= std::min(r + 1, L - 1); ++q) {
    const uint32_t n = count_[q];
    if (n == 1) {
      consider(base_[q], centreOf(q, 0));
      continue;
    }
    // The two longitudes on either side of the point's.
    const double t = n * (lng / kTwoPi + 0.5) - offset_[q];
    const int64_t j0 = static_cast<int64_t>(std::floor(t));
    for (int64_t j : {j0, j0 + 1}) {
      const uint32_t jj = wrap(j, n);
      consider(base_[q] + jj, centreOf(q, jj));
    }
  }
  return best;
}

uint32_t RingCode::encodeBruteForce(Vec3 d) const {
  if (!isEncodable(d)) return kRingInvalidInputCode;
  std::call_once(allOnce_, [this] {
    allX_.resize(codeCount_);
    allY_.resize(codeCount_);
    allZ_.resize(codeCount_);
    for (uint32_t k = 0; k < codeCount_; ++k) {
      const Vec3 c = decodeTrig(k);
      allX_[k] = c.x;
      allY_[k] = c.y;
      allZ_[k] = c.z;
    }
  });
  const Vec3 u = normalized(d);
  uint32_t best = 0;
  double bestScore = -std::numeric_limits<double>::infinity();
  for (uint32_t k = 0; k < codeCount_; ++k) {
    const double s = (u.x * allX_[k] + u.y * allY_[k]) + u.z * allZ_[k];  // = score()
    if (s > bestScore) {  // strict: the lowest code keeps a tie
      bestScore = s;
      best = k;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// The fast nearest encoder

namespace {

// atan(a) for 0 <= a <= 1 as a * P(a^2), P of degree 10 interpolating atan(sqrt(s))/sqrt(s) at
// the 11 Chebyshev nodes of [0, 1] (fitted for this file); then the octant's offset and sign,
// lng = offset + sign * atan(a), one rounding whichever the octant. Max error 2.4e-10 rad,
// measured on 2e6 points and in ring_code_test.
constexpr double kAtanP[11] = {0.9999999995535377,    -0.3333332248891214,  0.1999955810037991,
                               -0.14278576024985387,  0.1105077127687888,   -0.08785043285842423,
                               0.06685281525063631,   -0.0439284108248576,  0.021912945935557822,
                               -0.007030669499898236, 0.0010576074432736777};

// Octant index (|z| > |x|) + 2 (x < 0) + 4 (z < 0): lng = offset + sign * atan(min/max). z = -0
// counts as positive, so that the -X seam gives +pi (the same code as -pi).
constexpr double kOctantOffset[8] = {0, kHalfPi, kPi, kHalfPi, -0.0, -kHalfPi, -kPi, -kHalfPi};
constexpr double kOctantSign[8] = {1, -1, -1, 1, -1, 1, 1, -1};

inline double atanPoly(double a) {
  const auto& kP = kAtanP;
  // Estrin's scheme: a shorter dependency chain than Horner's, same accuracy here.
  const double s = a * a, s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const double p = ((kP[0] + kP[1] * s) + s2 * (kP[2] + kP[3] * s)) +
                   s4 * ((kP[4] + kP[5] * s) + s2 * (kP[6] + kP[7] * s)) +
                   s8 * ((kP[8] + kP[9] * s) + s2 * kP[10]);
  return a * p;
}

// Without a branch: the octant is a coin toss.
inline double atanOctants(double z, double x) {
  const double ax = std::fabs(x), az = std::fabs(z);
  const double mx = std::max(ax, az), mn = std::min(ax, az);
  const double a = mx > 0 ? mn / mx : 0.0;  // the origin: 0 (only the general path's poles)
  const int octant = (az > ax) | (x < 0) << 1 | (z < 0) << 2;
  return kOctantOffset[octant] + kOctantSign[octant] * atanPoly(a);
}

}  // namespace

double RingCode::fastAtan2(double z, double x) {
  return atanOctants(z, x);
}

// The row r below u: lat[r] <= lat(u) < lat[r+1] (up to rounding, which the two-row search
// tolerates). |y| < kPolarY: a bucket on y; nearer the poles, where y bunches the rows up, a
// bucket on h = sqrt(x^2 + z^2) = cos(lat). Each bucket is narrower than any row gap in its
// variable, so one branch-free step (rowSteps_, counted by the constructor) finishes the job;
// the padded arrays end in a value no comparison passes.
int RingCode::rowBelow(Vec3 u) const {
  const double y = u.y;
  int r;
  if (std::fabs(y) < kPolarY) {
    const int last = static_cast<int>(yBucketRow_.size()) - 1;
    r = yBucketRow_[std::clamp(static_cast<int>((y + kPolarY) * yBucketScale_), 0, last)];
    for (int k = 0; k < rowSteps_; ++k) r += sinLatPadded_[r + 1] <= y;
  } else {
    const double h = std::sqrt(u.x * u.x + u.z * u.z);
    const int last = static_cast<int>(hBucketNorth_.size()) - 1;
    const int b = std::clamp(static_cast<int>(h * hBucketScale_), 0, last);
    if (y > 0) {  // north: lat[r] <= lat  <=>  cos(lat[r]) >= h
      r = hBucketNorth_[b];
      for (int k = 0; k < rowSteps_; ++k) r += cosLatPadded_[r + 1] >= h;
    } else {  // south: lat[r] <= lat  <=>  cos(lat[r]) <= h
      r = hBucketSouth_[b];
      for (int k = 0; k < rowSteps_; ++k) r += cosLatPadded_[r + 1] <= h;
    }
  }
  return r;
}

// The kernel (ring_code.h, "The kernel"): rows r and r+1 from the y bucket and one step, the
// rounded code of each row, and the better of the two by approximate score, without a branch.
// False (the general path decides) when the pair is not the kernel's (pairNaN), either row's
// t is within kKernelLngMargin of half-way, or the scores are within 1e-9 of each other. The batch
// loop (kernelMany) does the same arithmetic four directions at a time.
inline RingCode::KernelView RingCode::kernelView() const {
  return {kernelBucketRow_.data(), kernelKey_.data(), kernelRows_.data(), kernelKeyScale_};
}

namespace {

// cos(x) for |x| <= pi/6 (half a cell of a row of >= 6 codes): Taylor to x^8, an alternating
// series whose terms decrease there, so the error is below x^10/10! (< 4.3e-10 at pi/6,
// < 3e-23 at pi/64) and the value is at most 1.
inline double cosHalfCell(double x) {
  const double x2 = x * x;
  return 1 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320))));
}

// round(t) = i - 1, -1 .. n, wrapped into the row: the code base + j.
inline uint32_t wrappedCode(int32_t i, double base, double count) {
  const int32_t n = static_cast<int32_t>(count);
  int32_t j = i - 1;
  j += j < 0 ? n : 0;
  j -= j >= n ? n : 0;
  return static_cast<uint32_t>(base) + static_cast<uint32_t>(j);
}

}  // namespace

inline bool RingCode::kernel(const KernelView& k, double key, double y, double h, double lng,
                             uint32_t* code) {
  int r = k.bucketRow[static_cast<int32_t>((key + 2) * k.keyScale)];
  r += k.key[r + 1] <= key;
  const KernelRow& a = k.rows[r];
  const KernelRow& b = k.rows[r + 1];
  // t + 1.5 > 0.5 (|lng| <= pi), so truncation is floor: i - 1 = floor(t + 1/2) = round(t),
  // and f = t + 1.5 - i - 1/2 = t - round(t), half-way between two codes when |f| is near 1/2.
  const double ta = lng * a.lngScale + a.lngShift, tb = lng * b.lngScale + b.lngShift;
  const int32_t ia = static_cast<int32_t>(ta), ib = static_cast<int32_t>(tb);
  const double fa = (ta - ia) - 0.5, fb = (tb - ib) - 0.5;
  const bool halfway =
      (std::fabs(fa) > 0.5 - kKernelLngMargin) | (std::fabs(fb) > 0.5 - kKernelLngMargin);
  const double sa = (y * a.sinLat + h * a.cosLat * cosHalfCell(fa * a.cellRad)) + a.pairNaN;
  const double sb = y * b.sinLat + h * b.cosLat * cosHalfCell(fb * b.cellRad);
  const double lead = sb - sa;
  const uint32_t ca = wrappedCode(ia, a.base, a.count), cb = wrappedCode(ib, b.base, b.count);
  *code = ca + ((cb - ca) & -uint32_t{lead > 0});  // no branch: a coin toss in the band
  return !halfway & (std::fabs(lead) > 1e-9);
}

template <class Centre>
uint32_t RingCode::nearestFast(Vec3 d, Vec3 u, const Centre& centre) const {
  // Rows: r with sin(lat[r]) <= y < sin(lat[r+1]); only one of r, r+1 outside the band where
  // either can hold the nearest code (see the constructor).
  const int r = rowBelow(u);
  const int up = u.y > yOnlyUpper_[r];  // the last row's entries keep both of these 0
  const int rLo = r + up, rHi = rLo + (!up && u.y >= yOnlyLower_[r]);
  const double lng = fastAtan2(u.z, u.x);
  if (rLo == rHi) {  // one row (three points in four): round t, no branch on which way
    const uint32_t n = count_[rLo];
    if (n == 1) return base_[rLo];
    const double t = lng * lngScale_[rLo] + lngShift_[rLo];
    const int64_t j0 = floorToInt(t);
    const double f = t - static_cast<double>(j0);
    if (!(std::fabs(f - 0.5) < kLngMargin)) return base_[rLo] + wrap(j0 + (f >= 0.5), n);
  }
  int candRow[4];
  int64_t candJ[4];  // unwrapped: -1 .. n+1
  double candT[4];   // t of the candidate's row
  int m = 0;
  for (int q = rLo; q <= rHi; ++q) {
    const uint32_t n = count_[q];
    if (n == 1) {
      candRow[m] = q;
      candT[m] = 0;
      candJ[m++] = 0;
      continue;
    }
    const double t = lng * lngScale_[q] + lngShift_[q];
    const int64_t j0 = floorToInt(t);
    const double f = t - static_cast<double>(j0);
    const bool both = std::fabs(f - 0.5) < kLngMargin;  // near half-way: both neighbours
    if (both || f < 0.5) {
      candRow[m] = q;
      candT[m] = t;
      candJ[m++] = j0;
    }
    if (both || f >= 0.5) {
      candRow[m] = q;
      candT[m] = t;
      candJ[m++] = j0 + 1;
    }
  }
  if (m == 1) return base_[candRow[0]] + wrap(candJ[0], count_[candRow[0]]);  // common case

  // Approximate scores: for the ideal centre, score = y sin(lat_q) + h cos(lat_q) cos(dlng)
  // with h = sqrt(x^2 + z^2) and dlng = (t - j) 2 pi / n, off by at most 3e-10 (the
  // arctangent's error; the rest is ~1e-15). The double scores of the definition are within
  // ~1e-15 of the ideal, so a lead of more than 1e-9 decides; closer calls take the exact ones.
  const double h = std::sqrt(u.x * u.x + u.z * u.z);
  double approx[4];
  int lead = 0;
  for (int i = 0; i < m; ++i) {
    const int q = candRow[i];
    const double dlng = (candT[i] - static_cast<double>(candJ[i])) * (kTwoPi / count_[q]);
    approx[i] = u.y * sinLat_[q] + h * cosLat_[q] * cosNear(dlng);
    if (approx[i] > approx[lead]) lead = i;
  }
  bool decided = true;
  for (int i = 0; i < m; ++i)
    if (i != lead && !(approx[lead] - approx[i] > 1e-9)) decided = false;
  if (decided) return base_[candRow[lead]] + wrap(candJ[lead], count_[candRow[lead]]);

  const Vec3 exact = normalized(d);  // the definition scores povcodec::normalized's vector
  uint32_t best = 0;
  double bestScore = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const uint32_t j = wrap(candJ[i], count_[candRow[i]]);
    const uint32_t code = base_[candRow[i]] + j;
    const double s = score(exact, centre(candRow[i], j));
    if (s > bestScore || (s == bestScore && code < best)) {
      bestScore = s;
      best = code;
    }
  }
  return best;
}

uint32_t RingCode::encodeNearestGeneral(Vec3 d) const {
  if (!isEncodable(d)) return kRingInvalidInputCode;
  // Candidates come from d / |d| by one sqrt and one division (within 1e-15 of normalized(d),
  // far inside every margin above), when d.d neither overflows nor loses precision.
  const double dd = dot(d, d);
  const Vec3 u = (dd > 1e-200 && dd < 1e200) ? (1.0 / std::sqrt(dd)) * d : normalized(d);
  // The candidates' centres from the double table when a decoder has built it, else by
  // centreOf: the same doubles (decodeTrig is centreOf; Fs264Decode.VariantsAgainstTheTrigDecoder),
  // and the exact path is rare (0.023% of uniform directions) while building the table costs 786 KB
  // of sin/cos and page faults, 3 ms of a short convert whose translation would otherwise build it.
  if (centreTableForEncoder_ && tables().f64.ready.load(std::memory_order_acquire)) {
    const double* f64 = f64Table();
    const int last = rowCount() - 1;
    return nearestFast(d, u, [&](int q, uint32_t j) -> Vec3 {
      // The stored row of q and the sign of y: the same doubles as centreOf(q, j).
      const bool south = q < northRow_;
      const double* e = f64 + 3 * size_t(base_[south ? last - q : q] + j - northBase_);
      return {e[0], south ? -e[1] : e[1], e[2]};
    });
  }
  return nearestFast(d, u, [&](int q, uint32_t j) { return centreOf(q, j); });
}

// Step 1 of ring_code.h for one direction: y and h of u = d / |d| (within 1e-15 of
// normalized(d)) when d.d neither overflows nor loses precision (NaN, infinite and zero input
// fail that test too), then the kernel.
bool RingCode::kernelDecides(Vec3 d, uint32_t* code) const {
  const double dd = d.x * d.x + d.y * d.y + d.z * d.z;
  if (!(dd > 1e-200 && dd < 1e200)) return false;
  const double inv = 1 / std::sqrt(dd);
  const double y = d.y * inv;
  const KernelView k = kernelView();
  const double h = std::sqrt(d.x * d.x + d.z * d.z) * inv;
  return kernel(k, kernelKeyOf(y, h), y, h, atanOctants(d.z, d.x), code);
}

uint32_t RingCode::encodeNearest(Vec3 d) const {
  uint32_t code = 0;
  return kernelDecides(d, &code) ? code : encodeNearestGeneral(d);
}

#if POVCODEC_RING_AVX2

namespace {

// Four directions at a time with AVX2, chosen at run time. Every lane does kernelDecides' and
// kernel()'s operations in the same order, so it computes the same doubles (unless a build
// with FMA contracts some of them on one side, which the proof's bounds cover as well). Lanes
// that fail a test hold garbage (NaN, bucket 0) that only reaches results the general path
// replaces. The row type is a template parameter only because RingCode::KernelRow is private.
#define POVCODEC_AVX2 __attribute__((target("avx2")))

POVCODEC_AVX2 inline __m256d select4(__m256d mask, __m256d a, __m256d b) {
  return _mm256_blendv_pd(b, a, mask);
}
POVCODEC_AVX2 inline __m256d absolute4(__m256d v) {
  return _mm256_and_pd(v, _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffff)));
}
POVCODEC_AVX2 inline __m256d constant4(double c) {
  return _mm256_set1_pd(c);
}

struct alignas(32) Block4 {
  static constexpr size_t kSize = 64;  // directions; a multiple of 4
  double y[kSize], h[kSize], lng[kSize], ok[kSize], key[kSize];
  int32_t bucket[kSize], row[kSize];
  int decided[kSize / 4];
};

POVCODEC_AVX2 void blockInputs4(const Vec3* d, size_t m, double keyScale, double polarY,
                                Block4& o) {
  const __m256d zero = _mm256_setzero_pd(), one = constant4(1.0);
  for (size_t i = 0; i < m; i += 4) {
    const double* p = &d[i].x;
    // (x0 y0 x2 y2), (z0 x1 z2 x3), (y1 z1 y3 z3)
    const __m256d a =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)), _mm_loadu_pd(p + 6), 1);
    const __m256d b =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 2)), _mm_loadu_pd(p + 8), 1);
    const __m256d c =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 4)), _mm_loadu_pd(p + 10), 1);
    const __m256d x = _mm256_shuffle_pd(a, b, 0b1010), y = _mm256_shuffle_pd(a, c, 0b0101),
                  z = _mm256_shuffle_pd(b, c, 0b1010);
    const __m256d xx = _mm256_mul_pd(x, x), zz = _mm256_mul_pd(z, z);
    const __m256d dd = _mm256_add_pd(_mm256_add_pd(xx, _mm256_mul_pd(y, y)), zz);
    const __m256d inv = _mm256_div_pd(one, _mm256_sqrt_pd(dd));
    const __m256d uy = _mm256_mul_pd(y, inv);
    const __m256d ok = _mm256_and_pd(_mm256_cmp_pd(dd, constant4(1e-200), _CMP_GT_OQ),
                                     _mm256_cmp_pd(dd, constant4(1e200), _CMP_LT_OQ));
    const __m256d uh = _mm256_mul_pd(_mm256_sqrt_pd(_mm256_add_pd(xx, zz)), inv);
    _mm256_store_pd(o.y + i, uy);
    _mm256_store_pd(o.h + i, uh);
    _mm256_store_pd(o.ok + i, ok);
    // kernelDecides' K1: key y, or copysign(2 - h, y) where |y| >= kPolarY; its bucket.
    // Failed lanes get bucket 0.
    const __m256d polar = _mm256_cmp_pd(absolute4(uy), constant4(polarY), _CMP_GE_OQ);
    const __m256d capKey =
        _mm256_or_pd(_mm256_sub_pd(constant4(2.0), uh), _mm256_and_pd(uy, constant4(-0.0)));
    const __m256d key = select4(polar, capKey, uy);
    _mm256_store_pd(o.key + i, key);
    const __m128i bk = _mm256_cvttpd_epi32(
        _mm256_and_pd(ok, _mm256_mul_pd(_mm256_add_pd(key, constant4(2.0)), constant4(keyScale))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o.bucket + i), bk);
    const __m256d ax = absolute4(x), az = absolute4(z);
    const __m256d mx = _mm256_max_pd(ax, az), mn = _mm256_min_pd(ax, az);
    const __m256d at = _mm256_div_pd(mn, select4(_mm256_cmp_pd(mx, zero, _CMP_GT_OQ), mx, one));
    const __m256d s = _mm256_mul_pd(at, at), s2 = _mm256_mul_pd(s, s), s4 = _mm256_mul_pd(s2, s2),
                  s8 = _mm256_mul_pd(s4, s4);
    auto lin = [&](int k) POVCODEC_AVX2 {
      return _mm256_add_pd(constant4(kAtanP[k]), _mm256_mul_pd(constant4(kAtanP[k + 1]), s));
    };
    const __m256d p0 = _mm256_add_pd(lin(0), _mm256_mul_pd(s2, lin(2)));
    const __m256d p1 = _mm256_add_pd(lin(4), _mm256_mul_pd(s2, lin(6)));
    const __m256d p2 = _mm256_add_pd(lin(8), _mm256_mul_pd(s2, constant4(kAtanP[10])));
    const __m256d poly =
        _mm256_add_pd(_mm256_add_pd(p0, _mm256_mul_pd(s4, p1)), _mm256_mul_pd(s8, p2));
    // atanOctants' offset + sign * atan: sign -1 when an odd number of (|z| > |x|), (x < 0),
    // (z < 0) hold; offset pi/2, pi or 0 by the first two, negated when z < 0.
    const __m256d zAbove = _mm256_cmp_pd(az, ax, _CMP_GT_OQ),
                  xNeg = _mm256_cmp_pd(x, zero, _CMP_LT_OQ),
                  zNeg = _mm256_cmp_pd(z, zero, _CMP_LT_OQ), sign = constant4(-0.0);
    const __m256d offset = select4(zAbove, constant4(kHalfPi), _mm256_and_pd(xNeg, constant4(kPi)));
    const __m256d negate = _mm256_and_pd(_mm256_xor_pd(_mm256_xor_pd(zAbove, xNeg), zNeg), sign);
    const __m256d r = _mm256_add_pd(_mm256_xor_pd(offset, _mm256_and_pd(zNeg, sign)),
                                    _mm256_xor_pd(_mm256_mul_pd(at, poly), negate));
    _mm256_store_pd(o.lng + i, r);
  }
}

// Fields f .. f+3 of four rows, transposed: out[k] holds field f+k of rows q0 .. q3.
POVCODEC_AVX2 inline void fields4(const double* q0, const double* q1, const double* q2,
                                  const double* q3, __m256d out[4]) {
  const __m256d r0 = _mm256_load_pd(q0), r1 = _mm256_load_pd(q1), r2 = _mm256_load_pd(q2),
                r3 = _mm256_load_pd(q3);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1),
                t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

template <bool kLowerRow, class Row>
POVCODEC_AVX2 inline void rowSide4(const Row* const q[4], __m256d lng, __m256d y, __m256d h,
                                   __m256d& score, __m256d& code, __m256d& halfway) {
  __m256d f0[4], f1[4];  // lngScale, lngShift, sinLat, cosLat; cellRad, pairNaN, base, count
  fields4(&q[0]->lngScale, &q[1]->lngScale, &q[2]->lngScale, &q[3]->lngScale, f0);
  fields4(&q[0]->cellRad, &q[1]->cellRad, &q[2]->cellRad, &q[3]->cellRad, f1);
  const __m256d t = _mm256_add_pd(_mm256_mul_pd(lng, f0[0]), f0[1]);
  const __m256d i = _mm256_cvtepi32_pd(_mm256_cvttpd_epi32(t));
  const __m256d f = _mm256_sub_pd(_mm256_sub_pd(t, i), constant4(0.5));
  halfway = _mm256_cmp_pd(absolute4(f), constant4(0.5 - RingCode::kKernelLngMargin), _CMP_GT_OQ);
  const __m256d x = _mm256_mul_pd(f, f1[0]), x2 = _mm256_mul_pd(x, x);
  // cosHalfCell, Horner in the same order.
  __m256d c = _mm256_add_pd(constant4(-1.0 / 720), _mm256_mul_pd(x2, constant4(1.0 / 40320)));
  c = _mm256_add_pd(constant4(1.0 / 24), _mm256_mul_pd(x2, c));
  c = _mm256_add_pd(constant4(-0.5), _mm256_mul_pd(x2, c));
  c = _mm256_add_pd(constant4(1.0), _mm256_mul_pd(x2, c));
  score = _mm256_add_pd(_mm256_mul_pd(y, f0[2]), _mm256_mul_pd(_mm256_mul_pd(h, f0[3]), c));
  if constexpr (kLowerRow) score = _mm256_add_pd(score, f1[1]);
  __m256d j = _mm256_sub_pd(i, constant4(1.0));
  j = _mm256_add_pd(j, _mm256_and_pd(_mm256_cmp_pd(j, _mm256_setzero_pd(), _CMP_LT_OQ), f1[3]));
  j = _mm256_sub_pd(j, _mm256_and_pd(_mm256_cmp_pd(j, f1[3], _CMP_GE_OQ), f1[3]));
  code = _mm256_add_pd(f1[2], j);
}

template <class Row>
POVCODEC_AVX2 void blockKernel4(const Row* rows, const int32_t* bucketRow, const double* key,
                                size_t m, Block4& o, uint32_t* codes) {
  for (size_t i = 0; i < m; ++i) {
    const int r = bucketRow[o.bucket[i]];
    o.row[i] = r + (key[r + 1] <= o.key[i]);
  }
  for (size_t i = 0; i < m; i += 4) {
    const Row* qa[4] = {rows + o.row[i], rows + o.row[i + 1], rows + o.row[i + 2],
                        rows + o.row[i + 3]};
    const Row* qb[4] = {qa[0] + 1, qa[1] + 1, qa[2] + 1, qa[3] + 1};
    const __m256d lng = _mm256_load_pd(o.lng + i), y = _mm256_load_pd(o.y + i),
                  h = _mm256_load_pd(o.h + i);
    __m256d sa, ca, ha, sb, cb, hb;
    rowSide4<true>(qa, lng, y, h, sa, ca, ha);
    rowSide4<false>(qb, lng, y, h, sb, cb, hb);
    const __m256d lead = _mm256_sub_pd(sb, sa);
    const __m256d code = select4(_mm256_cmp_pd(lead, _mm256_setzero_pd(), _CMP_GT_OQ), cb, ca);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(codes + i), _mm256_cvttpd_epi32(code));
    const __m256d decided = _mm256_andnot_pd(
        _mm256_or_pd(ha, hb),
        _mm256_and_pd(_mm256_load_pd(o.ok + i),
                      _mm256_cmp_pd(absolute4(lead), constant4(1e-9), _CMP_GT_OQ)));
    o.decided[i / 4] = _mm256_movemask_pd(decided);
  }
}

bool haveAvx2() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return have;
}

}  // namespace

#endif

// The kernel over every direction of `in`: four at a time with AVX2 where the CPU has it, one
// by one otherwise and for the last few. out[i] is the kernel's code where it decides;
// declined(i) is called for each direction it leaves to the general path.
template <class Declined>
void RingCode::kernelMany(std::span<const Vec3> in, uint32_t* out, Declined declined) const {
  size_t first = 0;
#if POVCODEC_RING_AVX2
  if (haveAvx2()) {
    const KernelView k = kernelView();
    Block4 o;
    for (size_t m; (m = std::min(Block4::kSize, (in.size() - first) & ~size_t{3})) > 0;
         first += m) {
      blockInputs4(in.data() + first, m, k.keyScale, kPolarY, o);
      blockKernel4(k.rows, k.bucketRow, k.key, m, o, out + first);
      for (size_t i = 0; i < m; i += 4) {
        const int decided = o.decided[i / 4];
        if (decided == 15) continue;
        for (size_t lane = 0; lane < 4; ++lane)
          if (!(decided >> lane & 1)) declined(first + i + lane);
      }
    }
  }
#endif
  for (; first < in.size(); ++first)
    if (!kernelDecides(in[first], out + first)) declined(first);
}

void RingCode::encodeNearestMany(std::span<const Vec3> in, std::span<uint32_t> out) const {
  kernelMany(in, out.data(), [&](size_t i) { out[i] = encodeNearestGeneral(in[i]); });
}

void RingCode::kernelDecidesMany(std::span<const Vec3> in, std::span<uint32_t> out,
                                 std::span<uint8_t> decided) const {
  std::fill(decided.begin(), decided.begin() + in.size(), 1);
  kernelMany(in, out.data(), [&](size_t i) { decided[i] = 0; });
}

// ---------------------------------------------------------------------------------------------
// Decoders

Vec3 RingCode::decodeTrig(uint32_t code) const {
  if (code >= codeCount_) code = 0;
  const int r = rowOf(code);
  return centreOf(r, code - base_[r]);
}

uint32_t RingCode::hemisphereIndex(uint32_t code, double* ySign) const {
  const int r = rowOf(code);
  *ySign = hemisphereSign_[r];
  return code + hemisphereShift_[r];
}

RingCode::HemisphereTables& RingCode::tables() const {
  return *tables_;
}

// The stored hemisphere's trig-decoded directions, each coordinate through `convert`.
template <class T, class Convert>
const T* RingCode::storedTable(Hemisphere<T>& h, Convert convert) const {
  if (const T* p = h.ready.load(std::memory_order_acquire)) return p;
  std::lock_guard<std::mutex> lock(h.building);
  if (const T* p = h.ready.load(std::memory_order_relaxed)) return p;
  h.data.resize(3 * size_t(codeCount_ - northBase_));
  for (uint32_t k = northBase_; k < codeCount_; ++k) {
    const Vec3 c = decodeTrig(k);
    T* e = &h.data[3 * size_t(k - northBase_)];
    e[0] = convert(c.x);
    e[1] = convert(c.y);
    e[2] = convert(c.z);
  }
  h.ready.store(h.data.data(), std::memory_order_release);
  return h.data.data();
}

const double* RingCode::f64Table() const {
  return storedTable(tables().f64, [](double v) { return v; });
}
// The float table holds x and z of each stored code (8 bytes, 256 KiB for FS264 instead of the
// seed's 384 KiB of x, y, z): y is the same float for a whole row, so it comes from
// decodeRows_ (its float, as double, with the sign of the row's hemisphere: the very double
// the three-float table gives, since a south row's sin(lat) is the north one's negated).
const float* RingCode::f32Table() const {
  Hemisphere<float>& h = tables().f32;
  if (const float* p = h.ready.load(std::memory_order_acquire)) return p;
  std::lock_guard<std::mutex> lock(h.building);
  if (const float* p = h.ready.load(std::memory_order_relaxed)) return p;
  h.data.resize(2 * size_t(codeCount_ - northBase_));
  for (uint32_t k = northBase_; k < codeCount_; ++k) {
    const Vec3 c = decodeTrig(k);
    h.data[2 * size_t(k - northBase_)] = static_cast<float>(c.x);
    h.data[2 * size_t(k - northBase_) + 1] = static_cast<float>(c.z);
  }
  h.ready.store(h.data.data(), std::memory_order_release);
  return h.data.data();
}
const int16_t* RingCode::i16Table() const {
  return storedTable(tables().i16,
                     [](double v) { return static_cast<int16_t>(std::lround(v * 32767)); });
}
const int8_t* RingCode::i8Table() const {
  return storedTable(tables().i8,
                     [](double v) { return static_cast<int8_t>(std::lround(v * 127)); });
}

namespace {

// One decoded table entry: the stored hemisphere's e, y signed, scaled back (int tables) and
// renormalised (int tables but i8). Every multiplication by the sign is exact.
template <RingDecoder D, class T>
inline Vec3 tableEntry(const T* e, double ySign) {
  if constexpr (D == RingDecoder::tableF64 || D == RingDecoder::tableF32) {
    return {static_cast<double>(e[0]), ySign * static_cast<double>(e[1]),
            static_cast<double>(e[2])};
  } else {
    constexpr double kScale = D == RingDecoder::tableI16 ? 1.0 / 32767 : 1.0 / 127;
    const Vec3 v{e[0] * kScale, ySign * (e[1] * kScale), e[2] * kScale};
    if constexpr (D == RingDecoder::tableI8) {
      return v;
    } else {
      // |v| >= 1 - sqrt(3)/254 > 0 (i8; i16 closer still): never a division by zero.
      const double s = 1.0 / length(v);
      return {v.x * s, v.y * s, v.z * s};
    }
  }
}

}  // namespace

// One code from a stored hemisphere table (f64, i16, i8; f32 keeps y per row and has its own):
// its index there and the sign of its y.
template <RingDecoder D, class T>
inline Vec3 RingCode::decodeTable(const T* table, uint32_t code) const {
  if (code >= codeCount_) code = 0;
  double sign;
  const uint32_t k = hemisphereIndex(code, &sign);
  return tableEntry<D>(table + 3 * size_t(k), sign);
}

Vec3 RingCode::decodeF64(uint32_t code) const {
  return decodeTable<RingDecoder::tableF64>(f64Table(), code);
}

Vec3 RingCode::decodeF32(uint32_t code) const {
  const float* t = f32Table();
  if (code >= codeCount_) code = 0;
  const DecodeRow& row = decodeRows_[rowOf(code)];
  const float* e = t + 2 * size_t(code + row.shift);
  return {static_cast<double>(e[0]), row.yF32, static_cast<double>(e[1])};
}

Vec3 RingCode::decodeI16(uint32_t code) const {
  return decodeTable<RingDecoder::tableI16>(i16Table(), code);
}

Vec3 RingCode::decodeI8(uint32_t code) const {
  return decodeTable<RingDecoder::tableI8>(i8Table(), code);
}

Vec3 RingCode::decodeI8Renormalised(uint32_t code) const {
  return decodeTable<RingDecoder::tableI8Renormalised>(i8Table(), code);
}

void RingCode::decodeF32Many(std::span<const uint32_t> in, std::span<Vec3> out) const {
  const float* table = f32Table();
  const uint32_t count = codeCount_;
  const DecodeRow* rows = decodeRows_.data();
  auto decodeAll = [&](auto rowOf) {
    for (size_t i = 0; i < in.size(); ++i) {
      const uint32_t code = in[i] < count ? in[i] : 0;
      const DecodeRow& row = rows[rowOf(code)];
      const float* e = table + 2 * size_t(code + row.shift);
#if POVCODEC_RING_AVX2  // x86-64: both floats in one load and one conversion (SSE2)
      const __m128d xz =
          _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(e))));
      _mm_storeu_pd(&out[i].x, _mm_unpacklo_pd(xz, _mm_set_sd(row.yF32)));
      _mm_storeh_pd(&out[i].z, xz);
#else
      out[i] = {static_cast<double>(e[0]), row.yF32, static_cast<double>(e[1])};
#endif
    }
  };
  if (codeSteps_ <= 1) {  // rowOf with its one step written out (FS264)
    const int32_t* bucketRow = codeBucketRow_.data();
    const int bucketShift = codeShift_;
    decodeAll([&](uint32_t code) {
      const int r = bucketRow[code >> bucketShift];
      return r + (rows[r].nextBase <= code);
    });
  } else {
    decodeAll([&](uint32_t code) { return rowOf(code); });
  }
}

template <RingDecoder D, class T>
void RingCode::decodeTableMany(const T* table, std::span<const uint32_t> in,
                               std::span<Vec3> out) const {
  const uint32_t count = codeCount_;
  const int32_t* bucketRow = codeBucketRow_.data();
  const uint32_t* base = base_.data();
  const uint32_t* shift = hemisphereShift_.data();
  const double* sign = hemisphereSign_.data();
  const int bucketShift = codeShift_;
  auto decodeAll = [&](auto rowOf) {
    for (size_t i = 0; i < in.size(); ++i) {
      const uint32_t code = in[i] < count ? in[i] : 0;
      const int r = rowOf(code);
      out[i] = tableEntry<D>(table + 3 * size_t(code + shift[r]), sign[r]);
    }
  };
  if (codeSteps_ <= 1) {  // rowOf with its one step written out (FS264)
    decodeAll([&](uint32_t code) {
      const int r = bucketRow[code >> bucketShift];
      return r + (base[r + 1] <= code);
    });
  } else {
    decodeAll([&](uint32_t code) { return rowOf(code); });
  }
}

void RingCode::decodeMany(RingDecoder dec, std::span<const uint32_t> in,
                          std::span<Vec3> out) const {
  switch (dec) {
    case RingDecoder::trig:
      for (size_t i = 0; i < in.size(); ++i) out[i] = decodeTrig(in[i]);
      return;
    case RingDecoder::tableF64:
      return decodeTableMany<RingDecoder::tableF64>(f64Table(), in, out);
    case RingDecoder::tableF32:
      return decodeF32Many(in, out);
    case RingDecoder::tableI16:
      return decodeTableMany<RingDecoder::tableI16>(i16Table(), in, out);
    case RingDecoder::tableI8:
      return decodeTableMany<RingDecoder::tableI8>(i8Table(), in, out);
    case RingDecoder::tableI8Renormalised:
      break;
  }
  decodeTableMany<RingDecoder::tableI8Renormalised>(i8Table(), in, out);
}

Vec3 RingCode::decode(RingDecoder dec, uint32_t code) const {
  switch (dec) {
    case RingDecoder::trig:
      return decodeTrig(code);
    case RingDecoder::tableF64:
      return decodeF64(code);
    case RingDecoder::tableF32:
      return decodeF32(code);
    case RingDecoder::tableI16:
      return decodeI16(code);
    case RingDecoder::tableI8:
      return decodeI8(code);
    case RingDecoder::tableI8Renormalised:
      break;
  }
  return decodeI8Renormalised(code);
}

// ---------------------------------------------------------------------------------------------
// Exact worst cases (ring_code.h). Each candidate point v is scored against the codes it may
// belong to; a code counts when no code is closer to v than it (within 1e-14 in score, i.e.
// ~1e-12 rad), since v is then in the closure of its cell and the error there is a supremum.

namespace {

constexpr int kDecoders = 6;
constexpr std::array<RingDecoder, kDecoders> kAllDecoders = {
    RingDecoder::trig,     RingDecoder::tableF64, RingDecoder::tableF32,
    RingDecoder::tableI16, RingDecoder::tableI8,  RingDecoder::tableI8Renormalised};

struct WorstTracker {
  std::vector<RingDecoder> decoders;
  std::vector<RingWorstCase> worst;
  void add(const RingCode& ring, Vec3 v, uint32_t code) {
    for (size_t i = 0; i < decoders.size(); ++i) {
      const double e = angleRad(v, ring.decode(decoders[i], code));
      if (e > worst[i].maxDeg) worst[i] = {e, v, code};  // radians until finish()
    }
  }
  void finish() {
    for (auto& w : worst) w.maxDeg *= kDegPerRad;
  }
};

}  // namespace

double RingCode::computeRoundingMaxError() const {
  // The trig decoder's cells are rotations of one another within a row: one code per row.
  const int L = rowCount();
  double worst = 0;
  for (int r = 0; r < L; ++r) {
    const double lo = r == 0 ? -kHalfPi : (lat_[r - 1] + lat_[r]) / 2;
    const double hi = r == L - 1 ? kHalfPi : (lat_[r] + lat_[r + 1]) / 2;
    const Vec3 p = centreOf(r, 0);
    if (cosLat_[r] == 0) {
      worst = std::max(worst, kHalfPi - std::fabs(lat_[r] > 0 ? lo : hi));
      continue;
    }
    const double lng = (offset_[r] / count_[r] - 0.5) * kTwoPi, h = kPi / count_[r];
    for (double phi : {lo, hi})
      for (double l : {lng - h, lng + h})
        worst = std::max(worst, angleRad(latLngDirection(phi, l), p));
  }
  return worst;
}

void RingCode::forEachVoronoiVertex(
    const std::function<void(Vec3 vertex, uint32_t code)>& visit) const {
  const int L = rowCount();
  const auto lat = latitude();
  const auto count = lngCount();
  const auto base = latBase();
  auto offset = [&](int r) { return lngOffset().empty() ? 0.0 : lngOffset()[r]; };
  // The sites: the nearest encoder's definition (ring_code.h) scores the trig centres. Only
  // rows r - 1 .. r + 1 are held (window[q - r + 1]), so memory stays a few rows' worth at any
  // code count (fs24: 2^24 codes).
  std::array<std::vector<Vec3>, 3> window;
  auto fill = [&](std::vector<Vec3>& sites, int q) {
    sites.clear();
    if (q < 0 || q >= L) return;
    for (uint32_t j = 0; j < count[q]; ++j) sites.push_back(decodeTrig(base[q] + j));
  };
  fill(window[1], 0);
  fill(window[2], 1);
  int windowRow = 0;
  auto centre = [&](int q, uint32_t j) { return window[q - windowRow + 1][j]; };
  const double limitCos = std::cos(2 * roundingMaxErrorRad() + 1e-9);
  const double vertexCos = std::cos(roundingMaxErrorRad() + 1e-9);

  // A circumcentre is a vertex of the cells of those of its codes that no code beats (ties
  // within 1e-14 in score count as equal, for co-circular codes); otherwise of none.
  auto vertex = [&](Vec3 v, std::array<uint32_t, 3> triple, std::array<Vec3, 3> sites) {
    const uint32_t nearest = encodeNearest(v);
    const double best = score(v, decodeTrig(nearest));
    for (size_t i = 0; i < 3; ++i)
      if (triple[i] == nearest || score(v, sites[i]) >= best - 1e-14) visit(v, triple[i]);
  };
  for (int r = 0; r < L; ++r) {
    if (r > 0) {
      std::rotate(window.begin(), window.begin() + 1, window.end());
      fill(window[2], r + 1);
      windowRow = r;
    }
    const uint32_t n = count[r];
    if (n < 2) continue;
    for (int q : {r - 1, r + 1}) {
      if (q < 0 || q >= L) continue;
      const int64_t nq = count[q];
      for (uint32_t j = 0; j < n; ++j) {
        const uint32_t jb = (j + 1) % n;
        const Vec3 a = centre(r, j), b = centre(r, jb);
        auto apex = [&](uint32_t k) {
          const Vec3 c = centre(q, k);
          const Vec3 nrm = cross(b - a, c - a);
          const double len = length(nrm);
          if (len == 0) return;
          Vec3 v = (1.0 / len) * nrm;
          if (dot(v, a) < 0) v = -1.0 * v;
          // A Voronoi vertex is at most Eseed from its codes (ring_code.h): most triples are
          // farther apart than that, and cost no search.
          if (dot(v, a) < vertexCos) return;
          vertex(v, {base[r] + j, base[r] + jb, base[q] + k}, {a, b, c});
        };
        // Row q's codes by longitude distance from a, both ways, until beyond 2 Eseed.
        const double lngA = ((j + offset(r)) / n - 0.5) * 2 * kPi;
        const int64_t k0 =
            static_cast<int64_t>(std::floor(nq * (lngA / (2 * kPi) + 0.5) - offset(q) + 0.5));
        auto wrapped = [&](int64_t k) { return static_cast<uint32_t>(((k % nq) + nq) % nq); };
        for (int64_t s = 0; s < nq; ++s) {
          const uint32_t k = wrapped(k0 + s);
          if (s >= 2 && dot(a, centre(q, k)) < limitCos) break;
          apex(k);
        }
        for (int64_t s = 1; s < nq; ++s) {
          const uint32_t k = wrapped(k0 - s);
          if (s >= 2 && dot(a, centre(q, k)) < limitCos) break;
          apex(k);
        }
      }
    }
  }
  // A ring whose end row holds several codes has a vertex on the pole itself: the pole's score
  // is -sin(lat) (south) or sin(lat) (north), highest for every code of the end row alike.
  for (int r : {0, L - 1}) {
    if (count[r] < 2) continue;
    const Vec3 pole{0, lat[r] > 0 ? 1.0 : -1.0, 0};
    const uint32_t nearest = encodeNearest(pole);
    const double best = score(pole, decodeTrig(nearest));
    for (uint32_t j = 0; j < count[r]; ++j)
      if (score(pole, decodeTrig(base[r] + j)) >= best - 1e-14) visit(pole, base[r] + j);
  }
}

RingWorstCase RingCode::exactMaxError(RingEncoder e, RingDecoder dec) const {
  const bool nearest = e != RingEncoder::rounding;
  const size_t slot = (nearest ? kDecoders : 0) + static_cast<size_t>(dec);
  std::lock_guard<std::mutex> lock(worstMutex_);
  if (worstCache_[slot]) return *worstCache_[slot];

  // Up to 2^16 codes every decoder in one pass (its tables are small); beyond, just `dec`.
  WorstTracker track;
  if (codeCount_ <= (1u << 16))
    track.decoders.assign(kAllDecoders.begin(), kAllDecoders.end());
  else
    track.decoders = {dec};
  track.worst.assign(track.decoders.size(), RingWorstCase{});
  const int L = rowCount();

  if (!nearest) {
    // Rounding: a cell is the rectangle [lo, hi] x [lng - pi/n, lng + pi/n]; along its edges
    // the distance to any point is largest at an end (ring_code.h), so at a corner. A pole cell
    // is a cap: its farthest point from p is on the rim opposite p, colat(rim) + colat(p) away.
    for (int r = 0; r < L; ++r) {
      const double lo = r == 0 ? -kHalfPi : (lat_[r - 1] + lat_[r]) / 2;
      const double hi = r == L - 1 ? kHalfPi : (lat_[r] + lat_[r + 1]) / 2;
      const uint32_t n = count_[r];
      for (uint32_t j = 0; j < n; ++j) {
        const uint32_t code = base_[r] + j;
        if (cosLat_[r] == 0) {
          const double rim = lat_[r] > 0 ? lo : hi;
          for (size_t i = 0; i < track.decoders.size(); ++i) {
            const Vec3 p = decode(track.decoders[i], code);
            const Vec3 pole{0, sinLat_[r], 0};
            const double err = (kHalfPi - std::fabs(rim)) + angleRad(p, pole);
            const double lngP = (p.x == 0 && p.z == 0) ? 0.0 : std::atan2(p.z, p.x);
            if (err > track.worst[i].maxDeg)
              track.worst[i] = {err, latLngDirection(rim, lngP + kPi), code};
          }
          continue;
        }
        const double lng = ((j + offset_[r]) / n - 0.5) * kTwoPi, h = kPi / n;
        for (double phi : {lo, hi})
          for (double l : {lng - h, lng + h}) track.add(*this, latLngDirection(phi, l), code);
      }
    }
  } else {
    forEachVoronoiVertex([&](Vec3 v, uint32_t k) { track.add(*this, v, k); });
  }
  track.finish();
  for (size_t i = 0; i < track.decoders.size(); ++i)
    worstCache_[(nearest ? kDecoders : 0) + static_cast<size_t>(track.decoders[i])] =
        track.worst[i];
  return *worstCache_[slot];
}

// ---------------------------------------------------------------------------------------------
// The DirectionCodec over a ring code

std::string ringEncoderName(RingEncoder e) {
  switch (e) {
    case RingEncoder::rounding:
      return "rounding";
    case RingEncoder::nearestReference:
      return "nearest-reference";
    case RingEncoder::nearest:
      break;
  }
  return "nearest";
}

std::string ringDecoderName(RingDecoder d) {
  switch (d) {
    case RingDecoder::trig:
      return "trig";
    case RingDecoder::tableF64:
      return "table-f64";
    case RingDecoder::tableF32:
      return "table-f32";
    case RingDecoder::tableI16:
      return "table-i16";
    case RingDecoder::tableI8:
      return "table-i8";
    case RingDecoder::tableI8Renormalised:
      break;
  }
  return "table-i8n";
}

namespace {

template <RingEncoder E, RingDecoder D>
class RingCodec final : public CodecBase<RingCodec<E, D>> {
 public:
  RingCodec(std::shared_ptr<const RingCode> code, RingCodecSpec spec)
      : code_(std::move(code)), spec_(std::move(spec)) {}

  std::string name() const override { return spec_.name; }
  std::string summary() const override { return spec_.summary; }
  int bits() const override { return spec_.bits; }
  uint64_t codeCount() const override { return code_->codeCount(); }
  uint32_t invalidInputCode() const override { return kRingInvalidInputCode; }
  // The int8 table rounds each component of a unit vector to a multiple of 1/127, an error of at
  // most 1/254 per component, so |v| is within sqrt(3)/254 = 6.8e-3 of 1 (measured: 6.2e-3).
  // Every other decoder renormalises or stores at least float precision: the default 1e-6.
  double lengthTolerance() const override {
    if constexpr (D == RingDecoder::tableI8) return std::sqrt(3.0) / 254;
    return DirectionCodec::lengthTolerance();
  }

  uint32_t encodeOne(Vec3 d) const {
    if constexpr (E == RingEncoder::rounding)
      return code_->encodeRounding(d);
    else if constexpr (E == RingEncoder::nearestReference)
      return code_->encodeNearestReference(d);
    else
      return code_->encodeNearest(d);
  }
  Vec3 decodeOne(uint32_t c) const {
    if constexpr (D == RingDecoder::trig)
      return code_->decodeTrig(c);
    else if constexpr (D == RingDecoder::tableF64)
      return code_->decodeF64(c);
    else if constexpr (D == RingDecoder::tableF32)
      return code_->decodeF32(c);
    else if constexpr (D == RingDecoder::tableI16)
      return code_->decodeI16(c);
    else if constexpr (D == RingDecoder::tableI8)
      return code_->decodeI8(c);
    else
      return code_->decodeI8Renormalised(c);
  }

  // The batch forms through the ring code's own: one table look-up per batch, and the nearest
  // encoder's vectorised kernel.
  void encodeMany(std::span<const Vec3> in, std::span<uint32_t> out) const override {
    if constexpr (E == RingEncoder::nearest)
      code_->encodeNearestMany(in, out);
    else
      CodecBase<RingCodec<E, D>>::encodeMany(in, out);
  }
  void decodeMany(std::span<const uint32_t> in, std::span<Vec3> out) const override {
    code_->decodeMany(D, in, out);
  }

  ErrorBound maxError() const override {
    if (spec_.tabulatedMaxDeg) return {*spec_.tabulatedMaxDeg, true, spec_.tabulatedHow};
    const RingWorstCase w = code_->exactMaxError(E, D);
    return {w.maxDeg, true,
            E == RingEncoder::rounding
                ? "farthest cell corner from its decoded code"
                : "farthest Voronoi vertex from its decoded code (circumcentres of code triples)"};
  }

 private:
  std::shared_ptr<const RingCode> code_;
  RingCodecSpec spec_;
};

template <RingEncoder E>
std::unique_ptr<DirectionCodec> makeWithEncoder(std::shared_ptr<const RingCode> c,
                                                RingCodecSpec s) {
  switch (s.decoder) {
    case RingDecoder::trig:
      return std::make_unique<RingCodec<E, RingDecoder::trig>>(std::move(c), std::move(s));
    case RingDecoder::tableF64:
      return std::make_unique<RingCodec<E, RingDecoder::tableF64>>(std::move(c), std::move(s));
    case RingDecoder::tableF32:
      return std::make_unique<RingCodec<E, RingDecoder::tableF32>>(std::move(c), std::move(s));
    case RingDecoder::tableI16:
      return std::make_unique<RingCodec<E, RingDecoder::tableI16>>(std::move(c), std::move(s));
    case RingDecoder::tableI8:
      return std::make_unique<RingCodec<E, RingDecoder::tableI8>>(std::move(c), std::move(s));
    case RingDecoder::tableI8Renormalised:
      break;
  }
  return std::make_unique<RingCodec<E, RingDecoder::tableI8Renormalised>>(std::move(c),
                                                                          std::move(s));
}

}  // namespace

std::unique_ptr<DirectionCodec> makeRingCodec(std::shared_ptr<const RingCode> code,
                                              RingCodecSpec spec) {
  switch (spec.encoder) {
    case RingEncoder::rounding:
      return makeWithEncoder<RingEncoder::rounding>(std::move(code), std::move(spec));
    case RingEncoder::nearestReference:
      return makeWithEncoder<RingEncoder::nearestReference>(std::move(code), std::move(spec));
    case RingEncoder::nearest:
      break;
  }
  return makeWithEncoder<RingEncoder::nearest>(std::move(code), std::move(spec));
}

}  // namespace povcodec
