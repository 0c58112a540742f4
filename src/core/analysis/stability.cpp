#include "povcodec/analysis/stability.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>

#include "codecs/ring_code_private.h"
#include "povcodec/codecs/fibonacci.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/codecs/ring_code.h"
#include "povcodec/codecs/snorm.h"

namespace povcodec {

namespace {

constexpr double kDefaultLengthTolerance = 1e-6;  // the reference (float3) has no codec
constexpr double kBoundEpsilonDeg = 1e-7;

std::string text(Vec3 v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.17g, %.17g, %.17g)", v.x, v.y, v.z);
  return b;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::vector<Vec3> someDirections(size_t n, uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Vec3> out;
  for (size_t i = 0; i < n; ++i) out.push_back(uniformDirection(rng));
  return out;
}

std::vector<Vec3> axesAndDiagonals() {
  std::vector<Vec3> out;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) out.push_back({double(x), double(y), double(z)});
  return out;
}

std::vector<Vec3> scaled(double s) {
  std::vector<Vec3> out;
  for (Vec3 d : axesAndDiagonals()) out.push_back(s * d);
  for (Vec3 d : someDirections(50, 7)) out.push_back(s * d);
  return out;
}

std::vector<StabilityFamily> generic() {
  const double ulp = std::nextafter(1.0, 2.0) - 1.0;  // 2^-52
  const double below = std::nextafter(1.0, 0.0);
  const double sub = std::numeric_limits<double>::denorm_min();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<StabilityFamily> f;

  f.push_back({"poles", true, {}});
  for (double y : {1.0, -1.0})
    for (double x : {0.0, -0.0})
      for (double z : {0.0, -0.0}) f.back().inputs.push_back({x, y, z});

  f.push_back({"pole-ulp", true, {}});
  for (double y : {1.0, -1.0}) {
    auto& in = f.back().inputs;
    in.push_back({0, y * below, 0});
    in.push_back({0, std::nextafter(y, 2 * y), 0});
    for (double e : {ulp, -ulp, sub, -sub, ulp / 2}) {
      in.push_back({e, y, 0});
      in.push_back({0, y, e});
      in.push_back({e, y, e});
      in.push_back({e, y * below, -e});
    }
  }

  f.push_back({"seam", true, {}});
  for (double z : {0.0, -0.0})
    for (double y : {0.0, 0.3, -0.3, 0.8, -0.8, 0.999, -0.999, 1e-300, -1e-300})
      f.back().inputs.push_back({-std::sqrt(1 - y * y), y, z});

  f.push_back({"signed-0", true, {}});
  for (double s : {1.0, -1.0})
    for (double a : {0.0, -0.0})
      for (double b : {0.0, -0.0}) {
        auto& in = f.back().inputs;
        in.push_back({s, a, b}), in.push_back({a, s, b}), in.push_back({a, b, s});
      }
  for (double sa : {0.6, -0.6})
    for (double sb : {0.8, -0.8})
      for (double z : {0.0, -0.0}) {
        auto& in = f.back().inputs;
        in.push_back({sa, sb, z}), in.push_back({sa, z, sb}), in.push_back({z, sa, sb});
      }

  f.push_back({"axes", true, axesAndDiagonals()});

  f.push_back({"tiny", true, scaled(1e-30)});
  for (Vec3 d : scaled(1e-300)) f.back().inputs.push_back(d);

  f.push_back({"huge", true, scaled(1e30)});
  for (double s : {1e300, DBL_MAX})
    for (Vec3 d : scaled(s)) f.back().inputs.push_back(d);

  f.push_back({"denormal", true, {}});
  for (double s : {1.0, -1.0}) {
    auto& in = f.back().inputs;
    in.push_back({s * sub, 0, 0}), in.push_back({0, s * sub, 0}), in.push_back({0, 0, s * sub});
    in.push_back({s * 1e-310, 2e-310, -3e-310});
    in.push_back({3 * sub, s * 5 * sub, -7 * sub});
    in.push_back({1, s * 1e-310, 0}), in.push_back({s * 1e-310, 1, -1e-310});
    in.push_back({0.6, s * sub, 0.8}), in.push_back({-0.6, 0.8, s * sub});
  }

  f.push_back({"edges", true, {}});
  f.push_back({"cells", true, {}});
  f.push_back({"random", true, someDirections(2000, 11)});

  f.push_back({"nan", false, {}});
  for (double n : {nan, -nan}) {
    auto& in = f.back().inputs;
    in.push_back({n, 0, 0}), in.push_back({0, n, 0}), in.push_back({0, 0, n});
    in.push_back({n, n, n}), in.push_back({1, n, 0}), in.push_back({n, inf, 1});
  }
  for (double s : {1.0, -1.0}) {
    const char* name = s > 0 ? "+inf" : "-inf";
    const double i = s * inf;
    f.push_back({name, false, {{i, 0, 0}, {0, i, 0}, {0, 0, i}, {i, i, i}, {1, 1, i}, {i, -i, 0}}});
  }
  f.push_back({"zero", false, {}});
  for (double x : {0.0, -0.0})
    for (double y : {0.0, -0.0})
      for (double z : {0.0, -0.0}) f.back().inputs.push_back({x, y, z});
  return f;
}

void checkValid(const BenchCodec& codec, double bound, double lengthTolerance, Vec3 in,
                StabilityCell& cell) {
  ++cell.inputs;
  const BenchCodec::Probe a = codec.probe(in), b = codec.probe(in);
  const Vec3 want = normalized(in);
  const double err = angleDeg(want, a.decoded);
  const double len = length(a.decoded);
  std::string what;
  if (!a.inRange)
    what = "range: code " + a.code + " not one the encoder produces (codeCount() " +
           (codec.codec() ? std::to_string(codec.codec()->codeCount()) : "") + ", 2^bits())";
  else if (a.code != b.code)
    what = "nondet: codes " + a.code + " then " + b.code;
  else if (!(std::fabs(len - 1) <= lengthTolerance))
    what = "length: |decoded| - 1 = " + fmt(len - 1);
  else if (!(err <= bound + kBoundEpsilonDeg))
    what = "err " + fmt(err) + ">" + fmt(bound) + ": error " + fmt(err) + " deg above the bound";
  if (std::isfinite(err)) cell.worstDeg = std::max(cell.worstDeg, err);
  if (what.empty()) return;
  if (cell.failures++ == 0) cell.failure = what + " (input " + text(in) + ", code " + a.code + ")";
}

void checkInvalid(const BenchCodec& codec, double lengthTolerance, Vec3 in, StabilityCell& cell) {
  ++cell.inputs;
  const BenchCodec::Probe a = codec.probe(in), b = codec.probe(in);
  std::string what;
  if (a.code != b.code)
    what = "nondet: codes " + a.code + " then " + b.code;
  else if (!a.isInvalidCode)
    what = "code: " + a.code + " is not invalidInputCode()";
  else if (!(std::fabs(length(a.decoded) - 1) <= lengthTolerance))
    what = "length: the invalid code decodes to |d| - 1 = " + fmt(length(a.decoded) - 1);
  if (what.empty()) return;
  if (cell.failures++ == 0) cell.failure = what + " (input " + text(in) + ")";
}

Vec3 fromAngles(double lat, double lng) {
  const double c = std::cos(lat);
  return {c * std::cos(lng), std::sin(lat), c * std::sin(lng)};
}

std::vector<Vec3> octahedralBoundaries(const OctahedralCodec& c) {
  const double m = (1 << (c.bitsPerAxis() - 1)) - 1;
  SplitMix64 rng(3);
  auto r = [&] { return 2 * rng.uniform() - 1; };
  std::vector<Vec3> out;
  auto add = [&](double u, double v) { out.push_back(octahedralUnproject({u, v})); };
  const int steps = 64;
  for (int s = 0; s <= steps; ++s) {
    // Rounding ties k + 1/2 across the whole axis, ends included.
    const double k = std::round(-m + (2 * m - 1) * s / steps);
    const double t = (k + 0.5) / m;
    for (int j = 0; j < 3; ++j) add(t, r()), add(r(), t);
    add(t, (std::round(r() * m) + 0.5) / m);  // a cell corner
  }
  for (int j = 0; j < 100; ++j) {
    const double u = r();
    add(u, 1 - std::fabs(u)), add(u, std::fabs(u) - 1);  // the fold: |u| + |v| = 1
    add(0, u), add(-0.0, u), add(u, 0), add(u, -0.0);    // the axes of the square
    add(1, u), add(-1, u), add(u, 1), add(u, -1);        // its edges (all in the -Y half)
  }
  return out;
}

std::vector<Vec3> fibonacciBoundaries(const DirectionCodec& c) {
  const uint32_t n = uint32_t(c.codeCount());
  std::vector<uint32_t> cells;
  for (uint32_t i = 0; i < 8; ++i) cells.push_back(i), cells.push_back(n - 1 - i);
  SplitMix64 rng(5);
  for (int j = 0; j < 48; ++j) cells.push_back(uint32_t(rng.uniform() * n));
  std::vector<Vec3> out;
  for (uint32_t i : cells)
    for (Vec3 v : sphericalFibonacciCellVertices(i, n)) out.push_back(v);
  return out;
}

std::vector<Vec3> snormBoundaries() {
  SplitMix64 rng(9);
  std::vector<Vec3> out;
  for (int k = -127; k < 127; k += 3) {
    const double t = (k + 0.5) / 127;
    const double r = std::sqrt(1 - t * t), a = 2 * kPi * rng.uniform();
    const double p = r * std::cos(a), q = r * std::sin(a);
    out.push_back({t, p, q}), out.push_back({p, t, q}), out.push_back({p, q, t});
  }
  return out;
}

std::vector<Vec3> legacyBoundaries() {
  SplitMix64 rng(13);
  std::vector<Vec3> out;
  const double step = kPi / 127;
  for (int k = -127; k <= 127; ++k) {
    const double edge = k * step;
    for (double a : {std::nextafter(edge, -10.0), edge, std::nextafter(edge, 10.0)}) {
      if (std::fabs(k) <= 63) out.push_back(fromAngles(a, kPi * (2 * rng.uniform() - 1)));
      out.push_back(fromAngles((kPi / 2) * (2 * rng.uniform() - 1), a));
    }
  }
  return out;
}

// Bisects from a to b (directions with different codes) down to adjacent doubles across one
// cell edge and keeps both sides; nothing when a and b share a code.
void addEdgeAcross(const BenchCodec& codec, Vec3 a, Vec3 b, std::vector<Vec3>& out) {
  const std::string ca = codec.probe(a).code;
  if (codec.probe(b).code == ca) return;
  for (int i = 0; i < 80; ++i) {
    const Vec3 m = normalized(a + b);
    if ((m.x == a.x && m.y == a.y && m.z == a.z) || (m.x == b.x && m.y == b.y && m.z == b.z))
      break;  // adjacent: nothing representable between them
    (codec.probe(m).code == ca ? a : b) = m;
  }
  out.push_back(a), out.push_back(b);
}

// Ring codes (ring_code.h), whatever the encoder, on rows near both poles and spread between:
// the longitude edge between adjacent codes of a row (the seam pair n-1, 0 included), on the
// row and halfway to the next; the latitude edge to the next row, at a code's longitude and at a
// cell edge's (with the rounding encoder the latter ends on a cell corner, its worst case); and,
// for the nearest encoders up to 2^16 codes (the search is 0.04 s there, seconds beyond), the
// Voronoi vertices of one code in 97 and of the first and last eight, where the nearest
// encoder's worst case lies.
std::vector<Vec3> ringBoundaries(const BenchCodec& codec, const RingCode& ring,
                                 RingEncoder encoder) {
  const auto lat = ring.latitude();
  const auto count = ring.lngCount();
  const auto offset = ring.lngOffset();
  const int rows = ring.rowCount();
  auto lngOf = [&](int r, double j) {
    return ((j + (offset.empty() ? 0.0 : offset[r])) / count[r] - 0.5) * 2 * kPi;
  };
  SplitMix64 rng(19);
  std::vector<Vec3> out;
  const int stride = std::max(1, rows / 40);
  for (int r = 0; r < rows; ++r) {
    if (r >= 3 && r < rows - 3 && r % stride != 0) continue;
    const uint32_t n = count[r];
    const double between = r + 1 < rows ? (lat[r] + lat[r + 1]) / 2 : lat[r];
    for (int k = 0; n > 1 && k < 4; ++k) {
      const double j = k == 0 ? n - 1 : std::floor(rng.uniform() * n);
      for (double l : {lat[r], between})
        addEdgeAcross(codec, fromAngles(l, lngOf(r, j)), fromAngles(l, lngOf(r, j + 1)), out);
    }
    for (int k = 0; r + 1 < rows && k < 4; ++k) {
      const double lng = lngOf(r, std::floor(rng.uniform() * n) + (k % 2 ? 0.5 : 0.0));
      addEdgeAcross(codec, fromAngles(lat[r], lng), fromAngles(lat[r + 1], lng), out);
    }
  }
  const uint32_t codes = ring.codeCount();
  if (encoder != RingEncoder::rounding && codes <= 65536)
    ring.forEachVoronoiVertex([&](Vec3 v, uint32_t code) {
      if (code % 97 == 0 || code < 8 || code >= codes - 8) out.push_back(v);
    });
  return out;
}

// float3: components halfway between two adjacent floats, the ties of its round-to-nearest: x
// and z such ties, y completing the unit vector (so normalising leaves them where they are).
std::vector<Vec3> float3RoundingTies() {
  SplitMix64 rng(23);
  auto tie = [](double v) {
    const float f = static_cast<float>(v);
    return (double(f) + double(std::nextafter(f, v < f ? -2.0f : 2.0f))) / 2;
  };
  std::vector<Vec3> out;
  for (int i = 0; i < 500; ++i) {
    const Vec3 d = uniformDirection(rng);
    const double x = tie(d.x), z = tie(d.z);
    out.push_back({x, std::copysign(std::sqrt(std::max(0.0, 1 - x * x - z * z)), d.y), z});
  }
  return out;
}

}  // namespace

std::vector<StabilityFamily> genericStabilityFamilies() {
  std::vector<StabilityFamily> f = generic();
  std::erase_if(f, [](const StabilityFamily& s) { return s.name == "edges" || s.name == "cells"; });
  return f;
}

std::vector<std::string> stabilityFamilyNames() {
  std::vector<std::string> names;
  for (const auto& f : generic()) names.push_back(f.name);
  return names;
}

std::string StabilityCell::brief() const {
  if (inputs == 0) return "-";
  if (failures == 0) return "ok";
  return failure.substr(0, failure.find(':'));
}

bool StabilityReport::validInputsPass() const {
  for (const auto& r : rows)
    for (size_t f = 0; f < r.cells.size(); ++f)
      if (familyValid[f] && !r.cells[f].pass()) return false;
  return true;
}

bool StabilityReport::allPass() const {
  for (const auto& r : rows)
    for (const auto& c : r.cells)
      if (!c.pass()) return false;
  return true;
}

std::vector<std::string> StabilityReport::notRun() const {
  std::vector<std::string> out;
  for (const auto& r : rows)
    for (size_t f = 0; f < r.cells.size(); ++f)
      if (familyValid[f] && r.cells[f].inputs == 0) out.push_back(r.codec + ": " + families[f]);
  return out;
}

std::vector<Vec3> cellBoundaryInputs(const BenchCodec& codec) {
  const DirectionCodec* c = codec.codec();
  if (!c) return codec.name() == "float3" ? float3RoundingTies() : std::vector<Vec3>{};
  RingEncoder encoder;
  if (const RingCode* ring = ringCodeOf(*c, &encoder)) return ringBoundaries(codec, *ring, encoder);
  if (auto* oct = dynamic_cast<const OctahedralCodec*>(c)) return octahedralBoundaries(*oct);
  if (dynamic_cast<const SphericalFibonacciCodec*>(c)) return fibonacciBoundaries(*c);
  if (dynamic_cast<const SnormCodec*>(c)) return snormBoundaries();
  if (dynamic_cast<const LegacyCodec*>(c)) return legacyBoundaries();
  return {};
}

std::vector<Vec3> edgeInputs(const BenchCodec& codec, size_t pairs, uint64_t seed) {
  SplitMix64 rng(seed);
  // Partners about two cell widths away, so most pairs straddle at least one edge.
  const double reach = 2 * std::max(codec.maxError().maxDeg, 1e-9) / kDegPerRad;
  std::vector<Vec3> out;
  for (size_t p = 0; p < pairs; ++p) {
    const Vec3 a = uniformDirection(rng);
    const Vec3 t = uniformDirection(rng);
    addEdgeAcross(codec, a, normalized(a + reach * normalized(cross(a, t))), out);
  }
  return out;
}

Result<StabilityReport> runStability(const std::vector<std::string>& names) {
  POVCODEC_ASSIGN_OR_RETURN(auto codecs, makeBenchCodecs(names));
  std::vector<const BenchCodec*> list;
  for (const auto& c : codecs) list.push_back(c.get());
  return runStability(list);
}

StabilityReport runStability(const std::vector<const BenchCodec*>& codecs) {
  const std::vector<StabilityFamily> families = generic();
  StabilityReport report;
  for (const auto& f : families)
    report.families.push_back(f.name), report.familyValid.push_back(f.valid);
  for (const BenchCodec* codec : codecs) {
    StabilityRow row;
    row.codec = codec->name();
    const double bound = codec->maxError().maxDeg;
    row.lengthTolerance =
        codec->codec() ? codec->codec()->lengthTolerance() : kDefaultLengthTolerance;
    for (const auto& f : families) {
      StabilityCell cell;
      std::vector<Vec3> inputs = f.inputs;
      if (f.name == "edges") inputs = edgeInputs(*codec, 300, 17);
      if (f.name == "cells") inputs = cellBoundaryInputs(*codec);
      for (Vec3 in : inputs) {
        if (f.valid)
          checkValid(*codec, bound, row.lengthTolerance, in, cell);
        else
          checkInvalid(*codec, row.lengthTolerance, in, cell);
      }
      row.cells.push_back(cell);
    }
    report.rows.push_back(std::move(row));
  }
  return report;
}

}  // namespace povcodec
