// Speed against accuracy, every codec in one harness (`povcodec bench`, tools/bench_chart.py).
//
// For each codec and direction set (direction_sets.h):
//  - accuracy: mean, RMS and largest angular error (degrees) over `count` directions, each
//    encoded and decoded once, the error measured against the normalised input by angleDeg;
//  - speed: nanoseconds per direction of one encodeMany / decodeMany call over a batch of
//    `timingBatch` directions of that set (the decode batch is the encoded one), the best of
//    `timingRounds` rounds after a warm-up round. Rounds are interleaved over every codec, so
//    a load that comes and goes reaches all codecs alike. (This machine also changes speed by
//    up to 1.5x for stretches of milliseconds to seconds with no load to show for it: short
//    batches and many rounds give every codec many chances at the fast phase.)
//  - horizon safety (horizon.h): the share of directions within 1 degree of the horizon that
//    decode to y = 0 or across it, on horizonDirections() (the same for every set);
//  - the speeds as ratios to oct8-rtn timed in the same run: oct8-rtn's ns / this codec's ns,
//    so above 1 is faster than oct8-rtn. Compare ratios between runs, not raw nanoseconds.
// Everything runs on the calling thread: the figures do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "povcodec/analysis/direction_sets.h"
#include "povcodec/analysis/horizon.h"
#include "povcodec/codec.h"
#include "povcodec/error.h"

namespace povcodec {

// What bench and stability measure: a registered codec, or the float3 reference (float3.h),
// whose 96-bit code does not fit DirectionCodec. Holds its own code buffer.
class BenchCodec {
 public:
  virtual ~BenchCodec() = default;
  virtual std::string name() const = 0;
  virtual int bits() const = 0;
  virtual ErrorBound maxError() const = 0;
  // The registered codec, or nullptr for the reference.
  virtual const DirectionCodec* codec() const = 0;

  // Batch forms over the held buffer: encode in[] into codes 0 .. in.size()-1, decode those.
  virtual void encodeMany(std::span<const Vec3> in) = 0;
  virtual void decodeMany(std::span<Vec3> out) const = 0;

  // One direction, for stability: the code as text, whether it is in range (producesCode() and
  // below 2^bits()), whether it is invalidInputCode(), and its decode.
  struct Probe {
    std::string code;
    bool inRange = true;
    bool isInvalidCode = false;
    Vec3 decoded;
  };
  virtual Probe probe(Vec3 d) const = 0;
};

// A BenchCodec over any DirectionCodec (which must outlive it): for codecs made in tests.
std::unique_ptr<BenchCodec> wrapCodec(const DirectionCodec& codec);

// Every codec bench knows, in table order: the registry's, then "float3".
std::vector<std::string> benchCodecNames();
// The named codecs (empty: all of benchCodecNames()), or an error naming the first unknown one.
Result<std::vector<std::unique_ptr<BenchCodec>>> makeBenchCodecs(
    const std::vector<std::string>& names);

inline constexpr const char* kBenchBaseline = "oct8-rtn";
inline constexpr size_t kBenchDefaultCount = 400000;

struct BenchOptions {
  std::vector<std::string> codecs;  // empty: every codec
  std::vector<DirectionSet> sets = {kDirectionSets.begin(), kDirectionSets.end()};
  size_t count = kBenchDefaultCount;  // directions per set for the error statistics
  size_t timingBatch = 4096;          // directions per timed call (at most count)
  int timingRounds = 31;              // best of these, after one warm-up round
  uint64_t seed = 1;
  // Called with a short description before each step; may be empty.
  std::function<void(const std::string&)> progress;
};

struct BenchRow {
  std::string codec;
  int bits = 0;
  DirectionSet set = DirectionSet::uniform;
  double meanDeg = 0, rmsDeg = 0;
  double sampledMaxDeg = 0;  // largest error seen on this set
  ErrorBound bound;          // the codec's stated bound (all inputs)
  HorizonSafety horizon;     // the codec's, on horizonDirections() (not per set)
  double encodeNs = 0, decodeNs = 0;
  double encodeVsBaseline = 0, decodeVsBaseline = 0;  // baseline ns / this ns; NaN if untimed

  // The bound when it is exact, else the sampled maximum.
  double maxDeg() const { return bound.exact ? bound.maxDeg : sampledMaxDeg; }
  std::string_view maxKind() const { return bound.exact ? "exact" : "sampled"; }
};

struct BenchReport {
  std::vector<BenchRow> rows;  // codec-major, in table order; sets in options order
  size_t count = 0;
  size_t timingBatch = 0;
  int timingRounds = 0;
  std::string baseline = kBenchBaseline;
};

// Unknown codec names are an Error (message "unknown codec 'NAME'").
Result<BenchReport> runBench(const BenchOptions& options);

// Mean, RMS and max angular error of d -> decode(encode(d)) over directions (degrees).
struct ErrorStats {
  double meanDeg = 0, rmsDeg = 0, maxDeg = 0;
};
ErrorStats measureErrors(BenchCodec& codec, std::span<const Vec3> directions);

// Horizon safety (horizon.h) of d -> decode(encode(d)) over directions (horizonDirections()).
HorizonSafety measureHorizon(BenchCodec& codec, std::span<const Vec3> directions);

}  // namespace povcodec
