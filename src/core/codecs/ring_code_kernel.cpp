// Ring codes, the fast nearest encoder: bit-identical to encodeNearestReference (ring_code.h,
// K1-K3, proves it). One direction: the branch-free kernel, else the general path's candidates
// and approximate scores, else the exact scores. Many: the same kernel four lanes at a time
// with AVX2 where the CPU has it.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>

#include "povcodec/codecs/ring_code.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define POVCODEC_RING_AVX2 1
#include <immintrin.h>
#else
#define POVCODEC_RING_AVX2 0
#endif

#include "ring_code_internal.h"

namespace povcodec {

using namespace ring_internal;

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
  return {kernelBuckets_.data(), kernelRows_.data(), kernelKeyScale_};
}

namespace {

// 1/sqrt(dd) for |dd - 1| < 2^-26 as 1 - (dd - 1)/2 = 1.5 - 0.5 dd, the series of
// (1 + e)^(-1/2) to first order: the first term left out is 3 e^2 / 8 < 8.4e-17 and the one
// rounding of the subtraction adds at most 1.2e-16, so u = d * inv is within 3e-16 of d / |d|,
// inside step 1's 1e-15. It saves a square root and a division (about 35 cycles of latency)
// on the input a renderer gives, already normalised (dd within a few ulps of 1).
constexpr double kNearUnit = 0x1p-26;
inline bool nearUnit(double dd) {
  return std::fabs(dd - 1) < kNearUnit;
}
inline double nearUnitInverseLength(double dd) {
  return 1.5 - 0.5 * dd;
}

// cos(x) for |x| <= pi/6 (half a cell of a row of >= 6 codes): Taylor to x^8, an alternating
// series whose terms decrease there, so the error is below x^10/10! (< 4.3e-10 at pi/6,
// < 3e-23 at pi/64) and the value is at most 1.
inline double cosHalfCell(double x) {
  // Estrin's scheme (x^2 and x^4 side by side): three multiply-add steps of latency where
  // Horner's takes four, the same polynomial; the batch loop evaluates it in the same order.
  const double x2 = x * x, x4 = x2 * x2;
  return (1 + x2 * -0.5) + x4 * ((1.0 / 24 + x2 * (-1.0 / 720)) + x4 * (1.0 / 40320));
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
  const KernelBucket& bucket = k.bucket[static_cast<int32_t>((key + 2) * k.keyScale)];
  const int r = bucket.row + (bucket.nextKey <= key);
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
  // Row b's code when lead > 0, from the sign bit of -lead (1 for lead > 0, also for lead = +0,
  // which fails the test below): GCC compiles the comparison "lead > 0" here into a
  // conditional jump, a coin toss in the band between the rows whose mispredictions made the
  // scalar encoder's throughput no better than its latency.
  const uint32_t takeB = static_cast<uint32_t>(std::bit_cast<uint64_t>(-lead) >> 63);
  *code = ca + ((cb - ca) & -takeB);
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
// fail that test too), then the kernel. Input already of unit length (a renderer's, the bench
// sets) skips the square root and the division (nearUnit).
[[gnu::always_inline]] inline bool RingCode::kernelDecidesInline(Vec3 d, uint32_t* code) const {
  const double dd = d.x * d.x + d.y * d.y + d.z * d.z;
  double inv;
  if (nearUnit(dd)) {
    inv = nearUnitInverseLength(dd);
  } else {
    if (!(dd > 1e-200 && dd < 1e200)) return false;
    inv = 1 / std::sqrt(dd);
  }
  const double y = d.y * inv;
  const KernelView k = kernelView();
  const double h = std::sqrt(d.x * d.x + d.z * d.z) * inv;
  return kernel(k, kernelKeyOf(y, h), y, h, atanOctants(d.z, d.x), code);
}

bool RingCode::kernelDecides(Vec3 d, uint32_t* code) const {
  return kernelDecidesInline(d, code);
}

uint32_t RingCode::encodeNearest(Vec3 d) const {
  uint32_t code = 0;
  return kernelDecidesInline(d, &code) ? code : encodeNearestGeneral(d);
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
    // kernelDecides' inverse length, lane for lane: nearUnitInverseLength where nearUnit holds,
    // else the square root and division (skipped when every lane is near unit length).
    const __m256d near =
        _mm256_cmp_pd(absolute4(_mm256_sub_pd(dd, one)), constant4(kNearUnit), _CMP_LT_OQ);
    __m256d inv = _mm256_sub_pd(constant4(1.5), _mm256_mul_pd(constant4(0.5), dd));
    if (_mm256_movemask_pd(near) != 15)
      inv = select4(near, inv, _mm256_div_pd(one, _mm256_sqrt_pd(dd)));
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
  const __m256d x = _mm256_mul_pd(f, f1[0]), x2 = _mm256_mul_pd(x, x), x4 = _mm256_mul_pd(x2, x2);
  // cosHalfCell, Estrin in the same order.
  const __m256d inner =
      _mm256_add_pd(_mm256_add_pd(constant4(1.0 / 24), _mm256_mul_pd(x2, constant4(-1.0 / 720))),
                    _mm256_mul_pd(x4, constant4(1.0 / 40320)));
  const __m256d c = _mm256_add_pd(_mm256_add_pd(constant4(1.0), _mm256_mul_pd(x2, constant4(-0.5))),
                                  _mm256_mul_pd(x4, inner));
  score = _mm256_add_pd(_mm256_mul_pd(y, f0[2]), _mm256_mul_pd(_mm256_mul_pd(h, f0[3]), c));
  if constexpr (kLowerRow) score = _mm256_add_pd(score, f1[1]);
  __m256d j = _mm256_sub_pd(i, constant4(1.0));
  j = _mm256_add_pd(j, _mm256_and_pd(_mm256_cmp_pd(j, _mm256_setzero_pd(), _CMP_LT_OQ), f1[3]));
  j = _mm256_sub_pd(j, _mm256_and_pd(_mm256_cmp_pd(j, f1[3], _CMP_GE_OQ), f1[3]));
  code = _mm256_add_pd(f1[2], j);
}

template <class Row, class Bucket>
POVCODEC_AVX2 void blockKernel4(const Row* rows, const Bucket* buckets, size_t m, Block4& o,
                                uint32_t* codes) {
  for (size_t i = 0; i < m; ++i) {
    const Bucket& b = buckets[o.bucket[i]];
    o.row[i] = b.row + (b.nextKey <= o.key[i]);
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
      blockKernel4(k.rows, k.bucket, m, o, out + first);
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

}  // namespace povcodec
