// The ring code itself (ring_code.h has the formulas, ranges and bounds; docs/ring-code.md the
// proofs of the encoders and of the exact worst cases, steps 1-4 and K1-K3 below). Private to the
// library, its tests and tools (not installed): the layout, the kernel's rows, the caches and the
// test hooks are the implementation, and a renderer reaches the codes through fs264.h, tuned16.h
// and smith.h or the C interface.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "povcodec/codecs/ring_code.h"
#include "povcodec/vec3.h"

namespace povcodec {

class RingCode {
 public:
  // Validates the table (throws std::invalid_argument: rows not increasing, a pole row with
  // more than one code, more than 2^32 codes, or Eseed not below the smallest row gap).
  explicit RingCode(RingTable table);
  ~RingCode();
  RingCode(const RingCode&) = delete;
  RingCode& operator=(const RingCode&) = delete;

  int rowCount() const { return static_cast<int>(lat_.size()); }
  uint32_t codeCount() const { return codeCount_; }
  std::span<const double> latitude() const { return lat_; }
  std::span<const uint32_t> lngCount() const { return count_; }
  std::span<const uint32_t> latBase() const { return base_; }
  std::span<const double> lngOffset() const { return offset_; }
  // Mirror-symmetric between hemispheres (row r and row L-1-r alike but for the sign of lat).
  bool symmetric() const { return symmetric_; }
  // Rows equally spaced from pole to pole (lat[r] = (r/(L-1) - 0.5) pi): the seed's formula.
  bool uniform() const { return uniform_; }

  // Row of a code, code < codeCount(): a coarse table of code >> k, then a few steps.
  int rowOf(uint32_t code) const;

  uint32_t encode(RingEncoder e, Vec3 d) const;
  uint32_t encodeRounding(Vec3 d) const;
  uint32_t encodeNearestReference(Vec3 d) const;
  uint32_t encodeNearest(Vec3 d) const;
  // encodeNearest of each of `in` (out.size() >= in.size()): the same codes, the kernel on four
  // directions at a time (AVX2, where the CPU has it).
  void encodeNearestMany(std::span<const Vec3> in, std::span<uint32_t> out) const;
  // encodeNearest's two halves, for their tests: the general path (steps 1 to 4), and
  // whether the kernel decides d (then *code is encodeNearest(d)) or leaves it to the former.
  uint32_t encodeNearestGeneral(Vec3 d) const;
  bool kernelDecides(Vec3 d, uint32_t* code) const;
  // kernelDecides of each of `in` the way encodeNearestMany runs it (decided[i] 0 or 1; out[i]
  // the kernel's code where decided). The tests check it lane for lane against kernelDecides.
  void kernelDecidesMany(std::span<const Vec3> in, std::span<uint32_t> out,
                         std::span<uint8_t> decided) const;
  // The nearest-encoder definition itself: every code scored. O(codeCount()); for tests.
  uint32_t encodeBruteForce(Vec3 d) const;

  // score(u, c) of the header comment, the one the nearest encoders maximise.
  static double score(Vec3 u, Vec3 c) { return (u.x * c.x + u.y * c.y) + u.z * c.z; }

  Vec3 decode(RingDecoder dec, uint32_t code) const;
  Vec3 decodeTrig(uint32_t code) const;  // the reference decoder
  Vec3 decodeF64(uint32_t code) const;
  Vec3 decodeF32(uint32_t code) const;
  Vec3 decodeI16(uint32_t code) const;
  Vec3 decodeI8(uint32_t code) const;
  Vec3 decodeI8Renormalised(uint32_t code) const;
  // decode(dec, in[i]) for each i (out.size() >= in.size()), the table looked up once.
  void decodeMany(RingDecoder dec, std::span<const uint32_t> in, std::span<Vec3> out) const;

  // Exact supremum of the error of encoder `e` followed by decoder `dec` (rounding, or either
  // nearest encoder), computed from the cell geometry as the header comment says, and cached.
  // The nearest encoder's is forEachVoronoiVertex's search, for all six decoders at once up to
  // 2^16 codes, beyond for `dec` alone (docs/ring-code.md gives its cost).
  RingWorstCase exactMaxError(RingEncoder e, RingDecoder dec) const;
  // Calls visit(v, k) for every vertex v of the Voronoi cell of every code k (the nearest
  // encoder: sites the trig centres, ties within 1e-14 in score). A vertex shared by several
  // cells is visited once for each, and a vertex of co-circular codes may be visited more than
  // once for one cell. This is the one search for those vertices: exactMaxError(nearest, ...)
  // takes the supremum over all of them of the angle to decode(k), and scheme_geometry.cpp's
  // nearestGeometry each row's worst case and each cell's polygon (its test checks the search
  // against an independent construction of the cells by clipping, for fs264, tuned16 and
  // smith16). Memory: a few rows.
  void forEachVoronoiVertex(const std::function<void(Vec3 vertex, uint32_t code)>& visit) const;
  // Eseed with the trig decoder: cheap, computed by the constructor.
  double roundingMaxErrorRad() const { return eseed_; }
  // Smallest latitude gap between adjacent rows, radians.
  double minRowGapRad() const { return minGap_; }

  // The polynomial arctangent the fast encoder uses, exposed for its test: |error| < 2.4e-10 rad.
  static double fastAtan2(double z, double x);
  static constexpr double kLngMargin = 1.0 / 1024;  // cells, see the header comment
  // The kernel's (K2): the arctangent moves t by < kLngMargin / 64 (the constructor checks it).
  static constexpr double kKernelLngMargin = 1.0 / 16384;

 private:
  struct HemisphereTables;  // lazily built decode tables
  template <class T>
  struct Hemisphere;

  // The constructor's steps (ring_code_table.cpp), in this order.
  void checkRowsAndCountCodes();
  void findSymmetry();
  void computeRowTrig();
  void buildCodeBuckets();
  void buildDecodeRows();
  void buildRowSearch();
  void buildKernelKeys();
  void buildKernelRows();
  void buildWinnerBands();

  Vec3 centreOf(int row, uint32_t j) const;  // trig, the definition of every decoder
  uint32_t lngRound(int row, double lng) const;
  int rowBelow(Vec3 u) const;
  // Index of a code (< codeCount()) in the stored hemisphere, and the sign of its y there.
  uint32_t hemisphereIndex(uint32_t code, double* ySign) const;
  // The kernel (docs/ring-code.md): the code of u = d/|d| from K1's key (kernelKeyOf), y = u.y,
  // h = sqrt(u.x^2 + u.z^2) and lng = fastAtan2(u.z, u.x); false leaves u to the general path.
  struct KernelRow;
  // K1's bucket: its row and the key of the row above it, so that the bucket and the one step
  // take one load (a renderer encodes a photon now and then, its caches cold).
  struct KernelBucket {
    double nextKey;  // K1's key of row + 1 (+inf after the last row)
    int32_t row;
  };
  struct KernelView {  // what the kernel reads, out of the vectors (kept in registers)
    const KernelBucket* bucket;
    const KernelRow* rows;
    double keyScale;
  };
  // K1's key: y where |y| < kPolarY, copysign(2 - h, y) beyond.
  static double kernelKeyOf(double y, double h) {
    return std::fabs(y) < kPolarY ? y : std::copysign(2 - h, y);
  }
  KernelView kernelView() const;
  // kernelDecides' body, inlined into it and into encodeNearest (one call fewer per direction).
  bool kernelDecidesInline(Vec3 d, uint32_t* code) const;
  static bool kernel(const KernelView& k, double key, double y, double h, double lng,
                     uint32_t* code);
  template <class Declined>
  void kernelMany(std::span<const Vec3> in, uint32_t* out, Declined declined) const;
  void decodeF32Many(std::span<const uint32_t> in, std::span<Vec3> out) const;
  template <RingDecoder D, class T>
  Vec3 decodeTable(const T* table, uint32_t code) const;
  template <RingDecoder D, class T>
  void decodeTableMany(const T* table, std::span<const uint32_t> in, std::span<Vec3> out) const;
  HemisphereTables& tables() const;
  template <class T, class Convert>
  const T* storedTable(Hemisphere<T>& h, Convert convert) const;
  const double* f64Table() const;
  const float* f32Table() const;
  const int16_t* i16Table() const;
  const int8_t* i8Table() const;
  template <class Centre>
  uint32_t nearestFast(Vec3 d, Vec3 u, const Centre& centre) const;
  double computeRoundingMaxError() const;

  std::vector<double> lat_, sinLat_, cosLat_, offset_;
  std::vector<uint32_t> count_, base_;
  uint32_t codeCount_ = 0;
  bool symmetric_ = false, uniform_ = false;
  int northRow_ = 0;        // first row of the stored hemisphere (symmetric tables)
  uint32_t northBase_ = 0;  // latBase[northRow_]
  double eseed_ = 0, minGap_ = 0;

  // The kernel's rows r and r+1, side by side in memory; a dummy row L after the last. One
  // cache line each: the batch loop loads fields 0-3 and 4-7 of four rows and transposes them.
  struct alignas(64) KernelRow {
    double lngScale, lngShift;  // t + 1.5 = lng n/(2 pi) + n/2 - o + 1.5
    double sinLat, cosLat;
    double cellRad;      // 2 pi / n
    double pairNaN;      // 0 when rows r and r+1 both pass K2's conditions, else NaN
    double base, count;  // latBase and n, exactly (codes below 2^31)
  };
  static constexpr uint32_t kKernelMinCount = 6;
  std::vector<KernelRow> kernelRows_;
  std::vector<KernelBucket> kernelBuckets_;  // KernelView::bucket, on the key over [-2, 2]
  std::vector<double> kernelKey_;            // per row, K1's key; +inf after the last
  double kernelKeyScale_ = 0;
  int kernelKeySteps_ = 0;
  int yRowSteps_ = 0;  // steps after the y bucket's row: at most 1 (the constructor sees to it)
  // Decoders: per row, code + hemisphereShift = index in the stored hemisphere, and the sign
  // of y; rowOf's steps after the bucket's row.
  std::vector<uint32_t> hemisphereShift_;  // mod 2^32
  std::vector<double> hemisphereSign_;
  int codeSteps_ = 0;
  // The float decoder's per-row data in one 16-byte entry: latBase[r+1] (rowOf's step), the
  // hemisphere shift, and y as the table's float (signed).
  struct DecodeRow {
    uint32_t nextBase, shift;
    double yF32;
  };
  std::vector<DecodeRow> decodeRows_;

  // General path: per row n/(2 pi) and n/2 - o, and a coarse table on y.
  std::vector<double> lngScale_, lngShift_;
  std::vector<double> yOnlyLower_, yOnlyUpper_;  // per gap r: below, only row r; above, only r+1
  static constexpr double kPolarY = 0.98;        // |y| beyond: the h buckets
  std::vector<int32_t> yBucketRow_, hBucketNorth_, hBucketSouth_;
  std::vector<double> sinLatPadded_, cosLatPadded_;
  double yBucketScale_ = 0, hBucketScale_ = 0;
  int rowSteps_ = 0;
  // rowOf: first row of each bucket of 2^codeShift_ codes.
  std::vector<int32_t> codeBucketRow_;
  int codeShift_ = 0;
  // Full-sphere centres in double for the brute-force search (built on first use).
  mutable std::once_flag allOnce_;
  mutable std::vector<double> allX_, allY_, allZ_;

  mutable std::mutex worstMutex_;
  mutable std::array<std::optional<RingWorstCase>, 12> worstCache_;  // [nearest][decoder]

  std::unique_ptr<HemisphereTables> tables_;
  bool centreTableForEncoder_ = false;  // small enough to keep the f64 table for encodeNearest
};

}  // namespace povcodec
