// Ring codes: the machinery FS264, the FS family and Smith et al. 2012 share. The math, and
// why each step is exact, is in ring_code.h. Order: table set-up, reference encoders, the fast
// encoder, decoders, exact worst cases, the DirectionCodec wrapper.
#include "povcodec/codecs/ring_code.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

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

  // rowOf: buckets of 2^codeShift_ codes, about an eighth of an average row.
  const double avgRow = static_cast<double>(codeCount_) / L;
  codeShift_ = 0;
  while ((2.0 * (1u << codeShift_)) * 8 <= avgRow && codeShift_ < 24) ++codeShift_;
  const uint32_t buckets = ((codeCount_ - 1) >> codeShift_) + 1;
  codeBucketRow_.resize(buckets);
  for (uint32_t b = 0; b < buckets; ++b) {
    const uint32_t first = b << codeShift_;
    codeBucketRow_[b] = static_cast<int32_t>(
        std::upper_bound(base_.begin(), base_.end() - 1, first) - base_.begin() - 1);
  }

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
  yBucketScale_ = yBuckets / (2 * kPolarY);
  hBucketScale_ = hBuckets / (polarH * 1.01);
  sinLatPadded_ = sinLat_;
  sinLatPadded_.push_back(std::numeric_limits<double>::infinity());
  cosLatPadded_ = cosLat_;
  cosLatPadded_.push_back(std::numeric_limits<double>::quiet_NaN());  // every comparison false
  auto below = [&](auto pass) {  // highest r with pass(r), rows ascending; 0 if none
    int r = 0;
    while (r + 1 < L && pass(r + 1)) ++r;
    return r;
  };
  constexpr double kTol = 1e-12;
  rowSteps_ = 0;
  yBucketRow_.resize(yBuckets);
  for (int b = 0; b < yBuckets; ++b) {
    const double lo = b / yBucketScale_ - kPolarY - kTol,
                 hi = (b + 1) / yBucketScale_ - kPolarY + kTol;
    yBucketRow_[b] = below([&](int r) { return sinLat_[r] <= lo; });
    rowSteps_ =
        std::max(rowSteps_, below([&](int r) { return sinLat_[r] <= hi; }) - yBucketRow_[b]);
  }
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

  centreTableForEncoder_ = (codeCount_ - northBase_) <= (1u << 17);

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
  int r = codeBucketRow_[code >> codeShift_];
  while (base_[r + 1] <= code) ++r;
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

// atan(a) for 0 <= a <= 1 as a * P(a^2), P of degree 10 interpolating atan(sqrt(s))/sqrt(s) at
// the 11 Chebyshev nodes of [0, 1] (fitted for this file). Max error 2.4e-10 rad, measured on
// 2e6 points and in ring_code_test; the fast encoder needs < 1e-6 cells (ring_code.h).
double RingCode::fastAtan2(double z, double x) {
  static constexpr std::array<double, 11> kP = {
      0.9999999995535377,   -0.3333332248891214,   0.1999955810037991,   -0.14278576024985387,
      0.1105077127687888,   -0.08785043285842423,  0.06685281525063631,  -0.0439284108248576,
      0.021912945935557822, -0.007030669499898236, 0.0010576074432736777};
  const double ax = std::fabs(x), az = std::fabs(z);
  const double mx = std::max(ax, az), mn = std::min(ax, az);
  const double a = mx > 0 ? mn / mx : 0.0;
  // Estrin's scheme: a shorter dependency chain than Horner's, same accuracy here.
  const double s = a * a, s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const double p = ((kP[0] + kP[1] * s) + s2 * (kP[2] + kP[3] * s)) +
                   s4 * ((kP[4] + kP[5] * s) + s2 * (kP[6] + kP[7] * s)) +
                   s8 * ((kP[8] + kP[9] * s) + s2 * kP[10]);
  double r = a * p;
  if (az > ax) r = kHalfPi - r;
  if (x < 0) r = kPi - r;
  return z < 0 ? -r : r;  // z = -0 gives +pi on the -X seam: the same code as -pi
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

uint32_t RingCode::encodeNearest(Vec3 d) const {
  if (!isEncodable(d)) return kRingInvalidInputCode;
  // Candidates come from d / |d| by one sqrt and one division (within 1e-15 of normalized(d),
  // far inside every margin above), when d.d neither overflows nor loses precision.
  const double dd = dot(d, d);
  const Vec3 u = (dd > 1e-200 && dd < 1e200) ? (1.0 / std::sqrt(dd)) * d : normalized(d);
  if (centreTableForEncoder_) {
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

// ---------------------------------------------------------------------------------------------
// Decoders

Vec3 RingCode::decodeTrig(uint32_t code) const {
  if (code >= codeCount_) code = 0;
  const int r = rowOf(code);
  return centreOf(r, code - base_[r]);
}

uint32_t RingCode::hemisphereIndex(uint32_t code, bool* south) const {
  if (code >= northBase_) {
    *south = false;
    return code - northBase_;
  }
  const int r = rowOf(code);
  *south = true;
  return base_[rowCount() - 1 - r] + (code - base_[r]) - northBase_;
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
const float* RingCode::f32Table() const {
  return storedTable(tables().f32, [](double v) { return static_cast<float>(v); });
}
const int16_t* RingCode::i16Table() const {
  return storedTable(tables().i16,
                     [](double v) { return static_cast<int16_t>(std::lround(v * 32767)); });
}
const int8_t* RingCode::i8Table() const {
  return storedTable(tables().i8,
                     [](double v) { return static_cast<int8_t>(std::lround(v * 127)); });
}

Vec3 RingCode::decodeF64(uint32_t code) const {
  const double* t = f64Table();
  if (code >= codeCount_) code = 0;
  bool south;
  const double* e = t + 3 * size_t(hemisphereIndex(code, &south));
  return {e[0], south ? -e[1] : e[1], e[2]};
}

Vec3 RingCode::decodeF32(uint32_t code) const {
  const float* t = f32Table();
  if (code >= codeCount_) code = 0;
  bool south;
  const float* e = t + 3 * size_t(hemisphereIndex(code, &south));
  return {e[0], south ? -e[1] : e[1], e[2]};
}

Vec3 RingCode::decodeI16(uint32_t code) const {
  const int16_t* t = i16Table();
  if (code >= codeCount_) code = 0;
  bool south;
  const int16_t* e = t + 3 * size_t(hemisphereIndex(code, &south));
  constexpr double kScale = 1.0 / 32767;
  const double y = e[1] * kScale;
  return {e[0] * kScale, south ? -y : y, e[2] * kScale};
}

Vec3 RingCode::decodeI8(uint32_t code) const {
  const int8_t* t = i8Table();
  if (code >= codeCount_) code = 0;
  bool south;
  const int8_t* e = t + 3 * size_t(hemisphereIndex(code, &south));
  constexpr double kScale = 1.0 / 127;
  const double y = e[1] * kScale;
  return {e[0] * kScale, south ? -y : y, e[2] * kScale};
}

Vec3 RingCode::decodeI8Renormalised(uint32_t code) const {
  const Vec3 v = decodeI8(code);
  const double s = 1.0 / length(v);  // |v| >= 1 - sqrt(3)/254 > 0: never a division by zero
  return {v.x * s, v.y * s, v.z * s};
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
    const double limitCos = std::cos(2 * eseed_ + 1e-9);
    std::vector<uint32_t> sites;
    auto vertex = [&](Vec3 v) {
      const uint32_t nearestCode = encodeNearest(v);
      const double best = score(v, decodeTrig(nearestCode));
      track.add(*this, v, nearestCode);
      for (uint32_t k : sites)
        if (k != nearestCode && score(v, decodeTrig(k)) >= best - 1e-14) track.add(*this, v, k);
    };
    // The poles: the circumcentre of three codes of one row (only matters without pole rows).
    for (int side : {0, 1}) {
      sites.clear();
      const int r0 = side == 0 ? 0 : L - 2;
      for (uint32_t k = base_[r0]; k < base_[r0 + 2]; ++k) sites.push_back(k);
      vertex({0.0, side == 0 ? -1.0 : 1.0, 0.0});
    }
    // Two codes adjacent in row r and one of row q = r +- 1 within 2 Eseed of them.
    for (int r = 0; r < L; ++r) {
      const uint32_t n = count_[r];
      if (n < 2) continue;
      for (int q : {r - 1, r + 1}) {
        if (q < 0 || q >= L) continue;
        const uint32_t nq = count_[q];
        for (uint32_t j = 0; j < n; ++j) {
          const uint32_t jb = (j + 1) % n;
          const Vec3 a = centreOf(r, j), b = centreOf(r, jb);
          const double lngA = ((j + offset_[r]) / n - 0.5) * kTwoPi;
          const uint32_t k0 = lngRound(q, lngA);
          auto apex = [&](uint32_t k) {
            const Vec3 c = centreOf(q, k);
            Vec3 nrm = cross(b - a, c - a);
            const double len = length(nrm);
            if (len == 0) return;
            Vec3 v = (1.0 / len) * nrm;
            if (dot(v, a) < 0) v = -1.0 * v;
            sites = {base_[r] + j, base_[r] + jb, base_[q] + k};
            vertex(v);
          };
          // Distance from a grows with the longitude difference: scan out both ways.
          for (uint32_t s = 0; s < nq; ++s) {
            const uint32_t k = (k0 + s) % nq;
            if (s >= 2 && dot(a, centreOf(q, k)) < limitCos) break;
            apex(k);
          }
          for (uint32_t s = 1; s < nq; ++s) {
            const uint32_t k = wrap(int64_t(k0) - s, nq);
            if (s >= 2 && dot(a, centreOf(q, k)) < limitCos) break;
            apex(k);
          }
        }
      }
    }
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
