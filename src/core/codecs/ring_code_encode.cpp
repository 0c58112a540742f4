// Ring codes, the reference encoders: the seed's rounding encoder, the nearest code by its
// definition (two rows, two longitudes each: ring_code.h proves no other code can win), and the
// brute-force search over every code that the tests hold both against.
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "povcodec/codecs/ring_code.h"
#include "ring_code_internal.h"

namespace povcodec {

using namespace ring_internal;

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

}  // namespace povcodec
