#include "povcodec/codecs/fibonacci.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace povcodec {

namespace {

constexpr double kTwoPi = 2 * kPi;

// frac(a * b) with the product kept exact until the subtraction (the paper's madfrac).
inline double madfrac(double a, double b) {
  return std::fma(a, b, -std::floor(a * b));
}

}  // namespace

Vec3 sphericalFibonacciPoint(uint32_t i, uint32_t n) {
  const double phi = kTwoPi * madfrac(double(i), kGoldenRatio - 1);
  const double a = 2.0 * i + 1, b = 2.0 * n - a;  // n (1 - y), n (1 + y): exact integers
  const double y = (b - a) / (2.0 * n);
  const double s = std::sqrt(a * b) / n;
  return {std::cos(phi) * s, y, std::sin(phi) * s};
}

namespace {

// The Voronoi cell of point i, clipped out of its neighbours' bisectors in the gnomonic
// projection at p = point i (x = p + a e1 + b e2 on the tangent plane, where great circles are
// straight lines, so the cell is an exact convex polygon). Neighbours are the points within
// `radius` of p; the cell is exact when its own radius is below radius / 2 (a Voronoi neighbour
// of a cell of radius rho lies within 2 rho), which the callers check.
class CellClipper {
 public:
  struct Corner {
    double a, b;
  };

  template <class PointAt>
  void clip(uint32_t i, uint32_t n, double radius, PointAt pointAt) {
    p_ = pointAt(i);
    const Vec3 helper = std::fabs(p_.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    e1_ = cross(helper, p_);
    e1_ = (1 / length(e1_)) * e1_;
    e2_ = cross(p_, e1_);
    const double start = std::tan(std::min(radius, 1.5));
    poly_ = {{-start, -start}, {start, -start}, {start, start}, {-start, start}};
    // Points within radius have |y_j - y_i| < radius, so |j - i| < radius n / 2.
    const uint32_t band = uint32_t(std::ceil(radius * n / 2)) + 1;
    const double minDot = std::cos(radius);
    const uint32_t lo = i > band ? i - band : 0, hi = std::min(n - 1, i + band);
    for (uint32_t j = lo; j <= hi; ++j) {
      if (j == i) continue;
      const Vec3 q = pointAt(j);
      if (dot(p_, q) < minDot) continue;
      // Nearer p than q: a (q.e1) + b (q.e2) <= 1 - p.q = |p - q|^2 / 2.
      const double qa = dot(q, e1_), qb = dot(q, e2_);
      const Vec3 pq = p_ - q;
      const double limit = dot(pq, pq) / 2;
      next_.clear();
      for (size_t v = 0; v < poly_.size(); ++v) {
        const Corner s = poly_[v], t = poly_[(v + 1) % poly_.size()];
        const double fs = qa * s.a + qb * s.b - limit, ft = qa * t.a + qb * t.b - limit;
        if (fs <= 0) next_.push_back(s);
        if ((fs < 0) != (ft < 0) && fs != 0 && ft != 0) {
          const double w = fs / (fs - ft);
          next_.push_back({s.a + w * (t.a - s.a), s.b + w * (t.b - s.b)});
        }
      }
      std::swap(poly_, next_);
    }
  }
  // Largest distance from p to its cell, radians.
  double cellRadius() const {
    double r = 0;
    for (const Corner& v : poly_) r = std::max(r, std::atan(std::hypot(v.a, v.b)));
    return r;
  }
  std::vector<Vec3> vertices() const {
    std::vector<Vec3> out;
    for (const Corner& v : poly_) out.push_back(normalized(p_ + v.a * e1_ + v.b * e2_));
    return out;
  }

 private:
  Vec3 p_, e1_, e2_;
  std::vector<Corner> poly_, next_;
};

double startRadius(uint32_t n) {
  return 2.5 * std::sqrt(4 * kPi / n);  // 2.5 mean spacings
}

}  // namespace

double sphericalFibonacciCoveringRadiusDeg(uint32_t n) {
  // Remembered per n: the formula and table codecs share it.
  static std::mutex mutex;
  static std::map<uint32_t, double> known;
  std::lock_guard lock(mutex);
  if (auto it = known.find(n); it != known.end()) return it->second;
  std::vector<Vec3> pts(n);
  for (uint32_t i = 0; i < n; ++i) pts[i] = sphericalFibonacciPoint(i, n);
  CellClipper clipper;
  for (double radius = startRadius(n);; radius *= 1.5) {
    double worst = 0;
    for (uint32_t i = 0; i < n; ++i) {
      clipper.clip(i, n, radius, [&](uint32_t j) { return pts[j]; });
      worst = std::max(worst, clipper.cellRadius());
    }
    if (2 * worst < radius) return known[n] = worst * kDegPerRad;
  }
}

std::vector<Vec3> sphericalFibonacciCellVertices(uint32_t i, uint32_t n) {
  CellClipper clipper;
  for (double radius = startRadius(n);; radius *= 1.5) {
    clipper.clip(i, n, radius, [&](uint32_t j) { return sphericalFibonacciPoint(j, n); });
    if (2 * clipper.cellRadius() < radius) return clipper.vertices();
  }
}

SphericalFibonacciCodec::SphericalFibonacciCodec(uint32_t n, FibonacciDecode how)
    : n_(n), how_(how) {
  if (n < 16) throw std::invalid_argument("spherical Fibonacci: at least 16 points");
  double f0 = 1, f1 = 1;  // Fib(k), Fib(k+1), starting at k = 1
  for (int k = 1; k <= kMaxLevel; ++k, f1 += f0, f0 = f1 - f0) {
    const double b00 = kTwoPi * madfrac(f0 + 1, kGoldenRatio - 1) - kTwoPi * (kGoldenRatio - 1);
    const double b01 = kTwoPi * madfrac(f1 + 1, kGoldenRatio - 1) - kTwoPi * (kGoldenRatio - 1);
    const double b10 = -2 * f0 / n, b11 = -2 * f1 / n;
    const double det = b00 * b11 - b01 * b10;
    levels_[k] = {b10, b11, b11 / det, -b01 / det, -b10 / det, b00 / det};
  }
  // By formula (the table's points are the same doubles), so that the table stays unbuilt.
  how_ = FibonacciDecode::formula;
  invalidCode_ = index({1, 0, 0});
  how_ = how;
}

uint32_t SphericalFibonacciCodec::encodeOne(Vec3 d) const {
  const double n2 = dot(d, d);
  if (n2 > 0.25 && n2 < 4) [[likely]]  // also false for NaN and infinities
    d = (1 / std::sqrt(n2)) * d;
  else if (isEncodable(d))
    d = normalized(d);
  else
    return invalidCode_;
  return index(d);
}

uint32_t SphericalFibonacciCodec::index(Vec3 p) const {
  const double dn = n_;
  const double phi = std::min(std::atan2(p.z, p.x), kPi);
  const double cosTheta = p.y;
  const double sin2 = p.x * p.x + p.z * p.z;  // 1 - y^2 without the cancellation
  const double kf = std::floor(std::log(dn * kPi * std::sqrt(5.0) * sin2) /
                               std::log(kGoldenRatio * kGoldenRatio));
  const int k = std::clamp(std::isnan(kf) ? 2 : int(std::max(kf, 2.0)), 2, kMaxLevel);
  const Level& L = levels_[k];
  const double y0 = 1 - 1 / dn;
  const double cu = std::floor(L.i00 * phi + L.i01 * (cosTheta - y0));
  const double cv = std::floor(L.i10 * phi + L.i11 * (cosTheta - y0));
  double best = INFINITY;
  uint32_t bestIndex = 0;
  for (int s = 0; s < 4; ++s) {
    double y = L.b10 * (cu + (s & 1)) + L.b11 * (cv + (s >> 1)) + y0;
    y = std::clamp(y, -1.0, 1.0) * 2 - y;  // reflect at the poles
    const double fi = std::floor(dn * 0.5 - y * dn * 0.5);
    const uint32_t i = uint32_t(std::clamp(fi, 0.0, dn - 1));
    // The table variant reads its four candidates from the table too (the same doubles).
    const Vec3 q = how_ == FibonacciDecode::formula ? sphericalFibonacciPoint(i, n_) : points()[i];
    const Vec3 e = q - p;
    const double d2 = dot(e, e);
    if (d2 < best) best = d2, bestIndex = i;
  }
  return bestIndex;
}

const Vec3* SphericalFibonacciCodec::buildPoints() const {
  std::call_once(tableOnce_, [&] {
    table_.resize(n_);
    for (uint32_t i = 0; i < n_; ++i) table_[i] = sphericalFibonacciPoint(i, n_);
    points_.store(table_.data(), std::memory_order_release);
  });
  return table_.data();
}

int SphericalFibonacciCodec::bits() const {
  int b = 0;
  while ((uint64_t(1) << b) < n_) ++b;
  return b;
}

std::string SphericalFibonacciCodec::name() const {
  std::string s = n_ == 65536 ? "sf16" : "sf" + std::to_string(n_);
  return how_ == FibonacciDecode::table ? s + "-table" : s;
}

std::string SphericalFibonacciCodec::summary() const {
  return "spherical Fibonacci, " + std::to_string(n_) + " points, " +
         (how_ == FibonacciDecode::table ? "table decode (and encode candidates)"
                                         : "decoded by formula") +
         " (Keinert et al., ACM TOG 2015)";
}

ErrorBound SphericalFibonacciCodec::maxError() const {
  std::call_once(boundOnce_, [&] { boundDeg_ = sphericalFibonacciCoveringRadiusDeg(n_); });
  return {boundDeg_, true, "largest Voronoi-cell radius over all points"};
}

}  // namespace povcodec
