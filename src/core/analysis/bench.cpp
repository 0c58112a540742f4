#include "povcodec/analysis/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "povcodec/codecs/float3.h"

namespace povcodec {

namespace {

class RegisteredCodec final : public BenchCodec {
 public:
  explicit RegisteredCodec(const DirectionCodec& c) : c_(c) {}
  std::string name() const override { return c_.name(); }
  int bits() const override { return c_.bits(); }
  ErrorBound maxError() const override { return c_.maxError(); }
  const DirectionCodec* codec() const override { return &c_; }
  void encodeMany(std::span<const Vec3> in) override {
    if (codes_.size() < in.size()) codes_.resize(in.size());
    c_.encodeMany(in, std::span(codes_.data(), in.size()));
  }
  void decodeMany(std::span<Vec3> out) const override {
    c_.decodeMany(std::span(codes_.data(), out.size()), out);
  }
  Probe probe(Vec3 d) const override {
    const uint32_t code = c_.encode(d);
    const bool inRange = c_.producesCode(code) && (c_.bits() >= 32 || code >> c_.bits() == 0);
    return {std::to_string(code), inRange, code == c_.invalidInputCode(), c_.decode(code)};
  }

 private:
  const DirectionCodec& c_;
  std::vector<uint32_t> codes_;
};

class ReferenceCodec final : public BenchCodec {
 public:
  std::string name() const override { return r_.name(); }
  int bits() const override { return r_.bits(); }
  ErrorBound maxError() const override { return r_.maxError(); }
  const DirectionCodec* codec() const override { return nullptr; }
  void encodeMany(std::span<const Vec3> in) override {
    if (codes_.size() < in.size()) codes_.resize(in.size());
    r_.encodeMany(in, std::span(codes_.data(), in.size()));
  }
  void decodeMany(std::span<Vec3> out) const override {
    r_.decodeMany(std::span(codes_.data(), out.size()), out);
  }
  Probe probe(Vec3 d) const override {
    const Float3 c = r_.encode(d);
    char text[80];
    std::snprintf(text, sizeof text, "(%.9g, %.9g, %.9g)", c.x, c.y, c.z);
    return {text, true, c == r_.invalidInputCode(), r_.decode(c)};
  }

 private:
  Float3Reference r_;
  std::vector<Float3> codes_;
};

std::unique_ptr<BenchCodec> makeOne(std::string_view name) {
  if (name == "float3") return std::make_unique<ReferenceCodec>();
  if (const DirectionCodec* c = findCodec(name)) return std::make_unique<RegisteredCodec>(*c);
  return nullptr;
}

using Clock = std::chrono::steady_clock;

double nsPerItem(Clock::duration d, size_t n) {
  return std::chrono::duration<double, std::nano>(d).count() / double(n);
}

}  // namespace

std::unique_ptr<BenchCodec> wrapCodec(const DirectionCodec& codec) {
  return std::make_unique<RegisteredCodec>(codec);
}

std::vector<std::string> benchCodecNames() {
  std::vector<std::string> names;
  for (const auto& c : codecRegistry()) names.push_back(c->name());
  names.push_back("float3");
  return names;
}

Result<std::vector<std::unique_ptr<BenchCodec>>> makeBenchCodecs(
    const std::vector<std::string>& names) {
  std::vector<std::unique_ptr<BenchCodec>> out;
  for (const auto& n : names.empty() ? benchCodecNames() : names) {
    auto c = makeOne(n);
    if (!c) return fail("", "unknown codec '" + n + "'");
    out.push_back(std::move(c));
  }
  return out;
}

ErrorStats measureErrors(BenchCodec& codec, std::span<const Vec3> directions) {
  constexpr size_t kChunk = 1 << 16;
  std::vector<Vec3> decoded(std::min(kChunk, directions.size()));
  double sum = 0, sum2 = 0, worst = 0;
  for (size_t first = 0; first < directions.size(); first += kChunk) {
    const auto in = directions.subspan(first, std::min(kChunk, directions.size() - first));
    codec.encodeMany(in);
    codec.decodeMany(std::span(decoded.data(), in.size()));
    for (size_t i = 0; i < in.size(); ++i) {
      const double e = angleDeg(normalized(in[i]), decoded[i]);
      sum += e, sum2 += e * e, worst = std::max(worst, e);
    }
  }
  const double n = double(std::max<size_t>(1, directions.size()));
  return {sum / n, std::sqrt(sum2 / n), worst};
}

Result<BenchReport> runBench(const BenchOptions& o) {
  POVCODEC_ASSIGN_OR_RETURN(auto made, makeBenchCodecs(o.codecs));
  std::vector<std::unique_ptr<BenchCodec>> codecs = std::move(made);
  const size_t reported = codecs.size();
  // The baseline is timed even when it is not reported.
  size_t baseline = reported;
  for (size_t c = 0; c < reported; ++c)
    if (codecs[c]->name() == kBenchBaseline) baseline = c;
  if (baseline == reported) {
    if (auto b = makeOne(kBenchBaseline)) codecs.push_back(std::move(b));
  }
  const bool haveBaseline = baseline < codecs.size();

  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };

  BenchReport report;
  report.count = o.count;
  report.timingBatch = std::max<size_t>(1, std::min(o.timingBatch, o.count));
  report.timingRounds = std::max(1, o.timingRounds);

  const size_t nSets = o.sets.size();
  std::vector<std::vector<Vec3>> directions;
  for (DirectionSet s : o.sets) directions.push_back(makeDirections(s, o.count, o.seed));

  // Accuracy.
  for (size_t c = 0; c < reported; ++c) {
    const ErrorBound bound = codecs[c]->maxError();
    for (size_t s = 0; s < nSets; ++s) {
      say("accuracy: " + codecs[c]->name() + ", " + std::string(directionSetName(o.sets[s])));
      const ErrorStats e = measureErrors(*codecs[c], directions[s]);
      BenchRow row;
      row.codec = codecs[c]->name();
      row.bits = codecs[c]->bits();
      row.set = o.sets[s];
      row.meanDeg = e.meanDeg, row.rmsDeg = e.rmsDeg, row.sampledMaxDeg = e.maxDeg;
      row.bound = bound;
      report.rows.push_back(row);
    }
  }

  // Speed: best of the rounds, interleaved over codecs and sets.
  const size_t batch = report.timingBatch;
  constexpr double kUntimed = std::numeric_limits<double>::infinity();
  std::vector<double> encodeNs(codecs.size() * nSets, kUntimed), decodeNs = encodeNs;
  std::vector<Vec3> out(batch);
  if (o.count > 0) {
    for (int round = 0; round <= report.timingRounds; ++round) {
      say("timing: round " + std::to_string(round) + " of " + std::to_string(report.timingRounds));
      for (size_t s = 0; s < nSets; ++s) {
        const std::span<const Vec3> in(directions[s].data(), batch);
        for (size_t c = 0; c < codecs.size(); ++c) {
          // One untimed pass first: each codec is timed with its own tables in cache, as in a
          // long loop over one map (convert, a renderer's gather), not cold after the other
          // codecs of the round evicted them, which made a 256 KiB decode table look several
          // times slower than it is in use (0.36x oct8 here against 1.6-1.9x warm).
          codecs[c]->encodeMany(in);
          codecs[c]->decodeMany(out);
          const auto t0 = Clock::now();
          codecs[c]->encodeMany(in);
          const auto t1 = Clock::now();
          codecs[c]->decodeMany(out);
          const auto t2 = Clock::now();
          if (round == 0) continue;  // warm-up: caches, branch predictors, lazy tables
          double& e = encodeNs[c * nSets + s];
          double& d = decodeNs[c * nSets + s];
          e = std::min(e, nsPerItem(t1 - t0, batch));
          d = std::min(d, nsPerItem(t2 - t1, batch));
        }
      }
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t c = 0; c < reported; ++c)
    for (size_t s = 0; s < nSets; ++s) {
      BenchRow& row = report.rows[c * nSets + s];
      row.encodeNs = encodeNs[c * nSets + s];
      row.decodeNs = decodeNs[c * nSets + s];
      const bool timed = haveBaseline && o.count > 0;
      row.encodeVsBaseline = timed ? encodeNs[baseline * nSets + s] / row.encodeNs : nan;
      row.decodeVsBaseline = timed ? decodeNs[baseline * nSets + s] / row.decodeNs : nan;
      if (o.count == 0) row.encodeNs = row.decodeNs = nan;
    }
  return report;
}

}  // namespace povcodec
