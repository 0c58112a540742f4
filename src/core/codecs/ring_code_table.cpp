// Ring codes, the table: the checks a table must pass and the set-up every encoder and decoder
// reads, one named step each, in the order they depend on one another (ring_code.h has the
// math each step serves).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "povcodec/codecs/ring_code.h"
#include "ring_code_internal.h"

namespace povcodec {

using namespace ring_internal;

namespace {

// Highest r in [0, L) with pass(r), 0 if none; every pass used below holds on a prefix of the
// ascending rows, so a bisection finds it (a scan per bucket was about 0.6 ms of FS264's
// construction here, paid by every convert; the same rows for every registered ring code,
// checked when changed).
template <class Pass>
int highestPassing(int L, Pass pass) {
  int lo = 1, hi = L;  // the first r >= 1 without pass(r) is in [lo, hi]
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (pass(mid))
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo - 1;
}

// Rounding allowance of the bucket bounds.
constexpr double kTol = 1e-12;

// [lo, hi] around the root of g, increasing on [a, b]: g(lo) < 0 <= g(hi) and hi - lo <= 1e-9
// rad, or both ends at a (g(a) >= 0) or at b (g(b) < 0). Regula falsi with the Illinois step (an
// end kept twice has its value halved, so both ends close in): on FS264's 225 gaps, 442 of the
// 450 roots take 8 evaluations of g. Bisection to adjacent doubles (some 47 halvings of a
// 0.8-degree gap) took 6.9 of the construction's 10.3 million instructions, this 1.2 (callgrind),
// paid by every convert and by a renderer on its first photon. How narrow the bracket is only
// sets how much of a gap the general path treats as "both rows" (about a quarter, give or take
// 1e-9 rad); either end is on the safe side of the root it stands for.
struct Bracket {
  double lo, hi;
};
template <class G>
Bracket bracketRoot(G g, double a, double b) {
  double lo = a, hi = b, gLo = g(a), gHi = g(b);
  if (!(gLo < 0)) return {a, a};
  if (gHi < 0) return {b, b};
  int kept = 0;  // -1: lo moved last, +1: hi moved last
  for (int i = 0; i < 200 && hi - lo > 1e-9; ++i) {
    double x = hi - gHi * (hi - lo) / (gHi - gLo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    if (x <= lo || x >= hi) break;  // lo and hi adjacent doubles
    const double gx = g(x);
    if (gx < 0) {
      lo = x, gLo = gx;
      if (kept == -1) gHi *= 0.5;
      kept = -1;
    } else {
      hi = x, gHi = gx;
      if (kept == 1) gLo *= 0.5;
      kept = 1;
    }
  }
  return {lo, hi};
}

}  // namespace

RingCode::RingCode(RingTable t) {
  const size_t rows = t.latitude.size();
  if (rows < 2 || t.lngCount.size() != rows)
    throw std::invalid_argument("ring code: need >= 2 rows and one count per row");
  if (t.lngOffset.empty()) t.lngOffset.assign(rows, 0.0);
  if (t.lngOffset.size() != rows) throw std::invalid_argument("ring code: one offset per row");
  lat_ = std::move(t.latitude);
  count_ = std::move(t.lngCount);
  offset_ = std::move(t.lngOffset);
  checkRowsAndCountCodes();
  findSymmetry();
  computeRowTrig();
  buildCodeBuckets();
  buildDecodeRows();
  buildRowSearch();
  buildKernelKeys();
  centreTableForEncoder_ = (codeCount_ - northBase_) <= (1u << 17);
  buildKernelRows();
  eseed_ = computeRoundingMaxError();
  if (!(eseed_ < minGap_))
    throw std::invalid_argument(
        "ring code: rounding worst case not below the row gap; the two-row search is unproven");

  buildWinnerBands();
  tables_ = std::make_unique<HemisphereTables>();
}

// Rows in ascending latitude, poles of one code, offsets within a cell; latBase and the total.
void RingCode::checkRowsAndCountCodes() {
  const int L = rowCount();
  uint64_t total = 0;
  base_.resize(L + 1);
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
}

// Mirror symmetry (the decode tables then store one hemisphere), the seed's uniform row spacing
// (its rounding encoder needs it) and the smallest row gap (the two-row search needs eseed below
// it).
void RingCode::findSymmetry() {
  const int L = rowCount();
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
}

// sin and cos of each row's latitude, and where the stored hemisphere starts.
void RingCode::computeRowTrig() {
  const int L = rowCount();
  // On a symmetric table the south rows copy the north ones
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
}

void RingCode::buildCodeBuckets() {
  const int L = rowCount();
  // rowOf: buckets of 2^codeShift_ codes, about an eighth of an average row, or smaller (down
  // to 2^16 buckets) until no bucket holds two row boundaries: then one step finishes.
  const double avgRow = static_cast<double>(codeCount_) / L;
  codeShift_ = 0;
  while ((2.0 * (1u << codeShift_)) * 8 <= avgRow && codeShift_ < 24) ++codeShift_;
  // One step finishes when no bucket holds two row boundaries after its first code (rowOf's
  // steps count the boundaries base_[1] .. base_[L-1] in (first code, code]): a test of the L
  // boundaries per size tried, then one sweep fills the buckets of the size chosen (the sweep
  // per size tried was 1.7 million instructions of FS264's construction, callgrind).
  auto steps = [&](int shift) {  // the most boundaries after a bucket's first code, capped at 2
    int most = 0;
    for (int r = 1; r + 1 < L && most < 2; ++r) {
      const bool afterFirst = (base_[r] & ((1u << shift) - 1)) != 0;
      most = std::max(most, afterFirst ? 1 : 0);
      if (afterFirst && (base_[r] >> shift) == (base_[r + 1] >> shift)) most = 2;
    }
    return most;
  };
  for (;;) {
    const uint32_t buckets = ((codeCount_ - 1) >> codeShift_) + 1;
    if (steps(codeShift_) <= 1 || codeShift_ == 0 || 2 * uint64_t(buckets) > (1u << 16)) break;
    --codeShift_;
  }
  // The row of each bucket's first code (the highest r < L with base_[r] <= code) by a sweep, as
  // the buckets' codes ascend (a search per bucket was 5.7 million instructions), and the steps
  // after it, counted.
  const uint32_t buckets = ((codeCount_ - 1) >> codeShift_) + 1;
  codeBucketRow_.resize(buckets);
  codeSteps_ = 0;
  auto rowFrom = [&](int r, uint32_t code) {
    while (r + 1 < L && base_[r + 1] <= code) ++r;
    return r;
  };
  int first = 0;  // the row of the bucket's first code
  for (uint32_t b = 0; b < buckets; ++b) {
    const uint32_t firstCode = b << codeShift_;
    const uint32_t last =
        std::min<uint64_t>(uint64_t(firstCode) + (1u << codeShift_), codeCount_) - 1;
    first = rowFrom(first, firstCode);
    codeBucketRow_[b] = first;
    codeSteps_ = std::max(codeSteps_, rowFrom(first, last) - first);
  }
}

void RingCode::buildDecodeRows() {
  const int L = rowCount();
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
}

// The general path's row search (rowBelow): per-row longitude scale and shift, y and h buckets.
void RingCode::buildRowSearch() {
  const int L = rowCount();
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
  // Twice as many y buckets until none holds two row boundaries: the kernel takes one step.
  for (;;) {
    yBucketScale_ = yBuckets / (2 * kPolarY);
    yRowSteps_ = 0;
    yBucketRow_.resize(yBuckets + 1);
    for (int b = 0; b < yBuckets; ++b) {
      const double lo = b / yBucketScale_ - kPolarY - kTol,
                   hi = (b + 1) / yBucketScale_ - kPolarY + kTol;
      yBucketRow_[b] = highestPassing(L, [&](int r) { return sinLat_[r] <= lo; });
      yRowSteps_ = std::max(
          yRowSteps_, highestPassing(L, [&](int r) { return sinLat_[r] <= hi; }) - yBucketRow_[b]);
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
      return highestPassing(L, [&](int r) { return lat_[r] < 0 || cosLat_[r] >= h; });
    };
    auto south = [&](double h) {
      return highestPassing(L, [&](int r) { return lat_[r] < 0 && cosLat_[r] <= h; });
    };
    hBucketNorth_[b] = north(hi);
    hBucketSouth_[b] = south(lo);
    rowSteps_ = std::max({rowSteps_, north(lo) - hBucketNorth_[b], south(hi) - hBucketSouth_[b]});
  }
}

void RingCode::buildKernelKeys() {
  const int L = rowCount();
  // The kernel's row search (K1): one key, ascending with latitude, for points and rows
  // alike: y where |y| < kPolarY, copysign(2 - h, y) in the polar caps (h = cos(lat); the caps'
  // keys lie in [-2, -1.8] and [1.8, 2], beyond every other), buckets on the key over [-2, 2]
  // (twice as many until none holds two row keys), and one step. The north pole's key is
  // +inf: the kernel never steps onto the pole, whose pair (the row below it, the pole) holds
  // every point up to the pole itself.
  constexpr double inf = std::numeric_limits<double>::infinity();
  kernelKey_.assign(L + 1, inf);
  for (int r = 0; r < L; ++r) {
    const bool pole = cosLat_[r] == 0 && lat_[r] > 0;
    kernelKey_[r] = pole ? inf : kernelKeyOf(sinLat_[r], cosLat_[r]);
  }
  int buckets = 256;
  std::vector<int32_t> bucketRow;
  for (;;) {
    kernelKeyScale_ = buckets / 4.0;
    kernelKeySteps_ = 0;
    bucketRow.resize(buckets + 1);
    for (int b = 0; b < buckets; ++b) {
      const double lo = b / kernelKeyScale_ - 2 - kTol, hi = (b + 1) / kernelKeyScale_ - 2 + kTol;
      bucketRow[b] = highestPassing(L, [&](int r) { return kernelKey_[r] <= lo; });
      kernelKeySteps_ =
          std::max(kernelKeySteps_,
                   highestPassing(L, [&](int r) { return kernelKey_[r] <= hi; }) - bucketRow[b]);
    }
    if (kernelKeySteps_ <= 1 || buckets >= (1 << 20)) break;
    buckets *= 2;
  }
  bucketRow[buckets] = bucketRow[buckets - 1];  // key 2 (the north pole)
  kernelBuckets_.resize(buckets + 1);
  for (int b = 0; b <= buckets; ++b)
    kernelBuckets_[b] = {kernelKey_[bucketRow[b] + 1], bucketRow[b]};
}

void RingCode::buildKernelRows() {
  const int L = rowCount();
  // The kernel's rows and which row pairs it may decide (ring_code.h, K2 and K3). The dummy row L
  // keeps row L-1's neighbour in bounds; a pair the kernel must not decide gets pairNaN = NaN,
  // which makes its lead NaN. A pair decides when each row is a pole (one code) or holds >=
  // kKernelMinCount codes, the two rows' approximate scores are within 1e-10 of the definition's
  // together (K3: e(q)), and the within-row margin of each row that is not a pole, 0.0017 hLo
  // cos(lat)/n^2 (K2), is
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
}

void RingCode::buildWinnerBands() {
  const int L = rowCount();
  // Where one row alone can hold the nearest code. The band between rows r and r+1 where either may
  // hold the nearest code. A point at latitude phi is at least lat[r+1] - phi from every code of
  // row r+1, and at most D_r(phi) = angle((phi, pi/n_r), (lat[r], 0)) from the nearest code of row
  // r (the longitude difference to it is at most half a cell). So row r wins outright below the
  // root of D_r(phi) = lat[r+1] - phi, and row r+1 above the root of D_{r+1}(phi) = phi - lat[r].
  // Both sides of each equation are 1-Lipschitz in phi with opposite slopes, so each difference is
  // increasing and its root is bracketed: row r's band ends at the bracket's lower end, row r+1's
  // starts at its upper end, so a bracket of any width leaves the bands on the safe side, and a
  // 1e-9 rad allowance covers the rounding of y and sin (FS264's band is about a quarter of the
  // gap, so three points in four need one row).
  yOnlyLower_.assign(L, 2.0);  // the last row (no gap above): never "up", never "both"
  yOnlyUpper_.assign(L, 2.0);
  // farthest(row)(phi) = angleRad(latLngDirection(phi, pi/n), latLngDirection(lat[row], 0)), the
  // same doubles with the row's constants out of the root search (its sines and cosines were 80%
  // of the construction, which a renderer pays on its first photon).
  auto farthest = [&](int row) {
    const double h = kPi / count_[row], cosH = std::cos(h), sinH = std::sin(h);
    const Vec3 centre = latLngDirection(lat_[row], 0.0);
    return [=](double phi) {
      const double c = std::cos(phi);
      return angleRad({c * cosH, std::sin(phi), c * sinH}, centre);
    };
  };
  for (int r = 0; r + 1 < L; ++r) {
    const auto farthestLower = farthest(r), farthestUpper = farthest(r + 1);
    const Bracket lowerWins = bracketRoot(
        [&](double phi) { return farthestLower(phi) - (lat_[r + 1] - phi); }, lat_[r], lat_[r + 1]);
    const Bracket upperWins = bracketRoot(
        [&](double phi) { return (phi - lat_[r]) - farthestUpper(phi); }, lat_[r], lat_[r + 1]);
    yOnlyLower_[r] = std::sin(lowerWins.lo - 1e-9);
    yOnlyUpper_[r] = std::sin(upperWins.hi + 1e-9);
  }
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

}  // namespace povcodec
