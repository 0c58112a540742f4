// Ring codes: a direction is quantised to one of a set of latitude rows ("rings"), each row
// holding a number of equally spaced longitudes. FS264 (bugs.povray.org task 264), the FS family
// at other sizes and Smith, Petrova & Schaefer 2012 (smith.h) are all tables for this one
// structure; this file holds the machinery they share.
//
// Conventions (POV-Ray's, docs/format.md): Y is the pole; for a unit vector u
//   latitude  = atan2(u.y, sqrt(u.x^2 + u.z^2))   -pi/2 .. pi/2 (stable at the poles, unlike asin)
//   longitude = atan2(u.z, u.x)                    -pi .. pi, from +X toward +Z
//
// The table (RingTable): rows r = 0 .. L-1 from the south pole up, at strictly increasing
// latitudes lat[r]; row r holds n[r] = lngCount[r] codes. Codes are numbered row by row:
//   code = latBase[r] + j,  latBase[r] = n[0] + ... + n[r-1],  0 <= j < n[r]
// Code j of row r is the direction at latitude lat[r] and longitude (the seed's formula, with an
// optional per-row offset o[r] in cells, 0 unless a table asks for it):
//   lng(r, j) = ((j + o[r]) / n[r] - 0.5) * 2 pi      (j = 0, o = 0 is -pi, the -X seam)
// A row at latitude +-pi/2 is a pole: it must hold exactly one code, decoded to exactly (0,+-1,0).
//
// Encoders (every one returns kRingInvalidInputCode = 0 for NaN, infinite or zero input, and
// normalises any other input with povcodec::normalized first, so scale does not matter):
//  - rounding: the seed's encoder. Nearest row in latitude, then nearest longitude in that row:
//      latCode = (int)((L-1) * (lat/pi + 0.5) + 0.5)           (rows uniform from pole to pole)
//      lngCode = (int)(n * (lng/(2 pi) + 0.5) - o + 0.5) mod n
//    Its cell is a latitude/longitude rectangle; the worst case is a corner of one.
//  - nearest: the code whose decoded direction c (the trig decoder's, in double) is closest to u,
//    i.e. the largest score(u, c) = (u.x*c.x + u.y*c.y) + u.z*c.z, evaluated in double exactly
//    in that order; ties (equal scores) go to the lowest code. This definition over all codes IS
//    the specification; encodeNearestReference() and encodeNearest() are proven equal to it
//    (see below) and checked against a search over all codes in tests/unit/ring_code_test.cpp.
//
// Why two rows suffice (encodeNearestReference): let Eseed be the rounding encoder's exact worst
// case, so every point has a code within Eseed and the nearest code is within E <= Eseed. The
// angle between two directions is at least the difference of their latitudes. For a point at
// latitude lat[r] <= phi <= lat[r+1], every code of rows r-1 and below or r+2 and above is at
// least min(lat[k+1] - lat[k]) away, so when Eseed < that minimum row gap (the constructor
// checks it; FS264: 0.563 < 0.8 degrees) only rows r and r+1 can hold the nearest code. Within
// a row, the distance to code j grows with the longitude difference (for |dlng| <= pi), so only
// the two codes on either side of the point's longitude, floor(t) and floor(t)+1 with
// t = n (lng/(2 pi) + 0.5) - o, can be nearest. Both bracket choices tolerate rounding: if the
// computed bracket is off by one, the point lies within rounding of a row (or longitude) of the
// bracket, and the row (longitude) left out is a full gap away, far beyond double rounding.
//
// encodeNearest() (the fast one) returns the same code without atan2. Its general path:
//  1. u = d / sqrt(d.d) (within 1e-15 of normalized(d)); the row r below u from a bucket on y
//     (on h = sqrt(x^2 + z^2) within 11.5 degrees of a pole) and one branch-free step.
//  2. Which of rows r, r+1 can win: a point at latitude phi is at least lat[r+1] - phi from
//     every code of row r+1 and at most D_r(phi) = angle((phi, pi/n_r), (lat[r], 0)) from the
//     nearest of row r, so below the root of D_r(phi) = lat[r+1] - phi (less 1e-9 rad) only row
//     r can, above the mirror-image root only row r+1 (FS264: outside ~24% of each gap).
//  3. The longitude from a polynomial arctangent (error < 2.4e-10 rad, measured in the test),
//     t = lng n/(2 pi) + n/2 - o, and the code round(t); both neighbours only when t is within
//     kLngMargin = 1/1024 cell of half-way (the arctangent moves t by < 3e-7 cells at 7300
//     codes a row; the constructor checks the row length).
//  4. One candidate left: that is the code. Else approximate scores
//     y sin(lat_q) + h cos(lat_q) cos(dlng), dlng = (t - j) 2 pi / n, within 3e-10 of the
//     definition's (the arctangent's error; the rest is ~1e-15): a lead of more than 1e-9
//     decides, and only closer calls compute the definition's scores (double table or cos/sin).
// What a step leaves out is farther by a margin (1e-9 rad, 1/1024 cell, 1e-9 in score) far
// beyond double rounding (~1e-16): the 1/1024-cell margin is worth >= 7e-8 in score on FS264
// and >= 3e-10 at 2^24 codes, for every point whose nearest code is not a pole (those points
// are at least 0.4 row gaps from the pole).
//
// The kernel, which decides about 99.97% of uniform directions before the general path (FS264),
// the polar caps included, and takes no data-dependent branch:
//  K1. u as in step 1; r from a bucket and exactly one step on a key ascending with
//      latitude, the same function of (y, h = sqrt(x^2 + z^2)) for points and rows: y where
//      |y| < kPolarY = 0.98, copysign(2 - h, y) in the polar caps, where y bunches the rows
//      up (h = cos(lat) there; the caps' keys lie in [-2, -1.8] and [1.8, 2], beyond all
//      others, so a point and a row in different regions compare as their latitudes do). The
//      buckets are uniform in the key over [-2, 2], doubled by the constructor until none
//      holds two row keys (FS264: 2048). The north pole's key is +inf, so the kernel never
//      steps onto the pole: a point up to and on the pole has the pair (row below, pole).
//      Rounding (of y, h and 2 - h: ~2e-16, worth ~2e-16 rad of latitude in the caps) can put
//      r one row off only for a point within ~1e-15 of a row, for which the left-out row is a
//      full gap away.
//  K2. In each of rows r and r+1, the code round(t) (step 3's t; a pole row, one code, has
//      t = 0.25 by construction). A row is a pole or holds at least kKernelMinCount = 6 codes.
//      If either row's t is within kKernelLngMargin = 1/16384 cell of half-way (16 times
//      closer than the general path's kLngMargin: the kernel leaves only 0.025% of points to
//      it), the general path decides. Otherwise round(t) is that row's nearest code, by a
//      score margin of at least 0.0017 h cos(lat)/n^2 over every other code of the row: the
//      arctangent moves t by < 1/65536 cell (the constructor checks it: kLngMargin / 64), so
//      the point is at most a = (1/2 - 1/16384 + 1/65536) cells from round(t), at least
//      b = (1/2 + 1/16384 - 1/65536) from the others, and h cos(lat) (cos a - cos b) =
//      2 h cos(lat) sin(pi/n) sin((b-a) pi/n) >= 0.0017 h cos(lat)/n^2 for n >= 6
//      (sin(pi/n) >= 0.954 pi/n). Only the winning row needs the margin (the losing row's
//      every code scores below its round(t)); the constructor requires it >= 1e-12 (far
//      beyond rounding) at the least h where the row can win: between two rows that are not
//      poles, the point's latitude lies between theirs, so h >= min(cos(lat[r]),
//      cos(lat[r+1])) (FS264: margin >= 3.9e-9); next to a pole,
//      the row's code (score <= y s + h cos(lat), s = |sin(lat)|) beats the pole's (exactly
//      |y| >= s) only where h > s (1 - s)/cos(lat) (FS264: 7.0e-3, margin 4.6e-9).
//  K3. Step 4's approximate score for both candidates, y sin(lat) + h cos(lat) cos(dlng),
//      cos(dlng) by Taylor to dlng^8 (|dlng| <= pi/n <= pi/6: error < (pi/n)^10/10!, below
//      4.3e-10 and 3e-23 at n = 64). The arctangent moves dlng by < 2.5e-10, worth
//      < 2.5e-10 sin(pi/n) h cos(lat), so each score is within e(q) = cos(lat)((pi/n)^10/10! +
//      2.5e-10 sin(pi/n)) + 1e-15 of the definition's (a pole's is y sin(lat) exactly). The
//      constructor requires e(r) + e(r+1) <= 1e-10 (FS264: <= 9.4e-12), so a lead of more
//      than 1e-9 decides, by step 2's two-row argument without its band; closer calls go to
//      the general path. A pair of rows the kernel must not decide (failing K2's or K3's
//      conditions; tables of more than 2^31 codes) carries a NaN that makes the lead NaN.
// encodeNearestMany() runs the kernel on four directions at a time with AVX2 where the CPU has
// it (chosen at run time; each lane does the scalar kernel's operations in the same order), and
// the general path on the directions it leaves. Tests check fast == reference == all-codes
// search, one by one and in batches, on every code centre, every cell edge and one ulp either
// side, Voronoi vertices, special inputs and millions of random directions (the polar caps
// separately: their code centres, cell edges and corners, Voronoi vertices, the exact poles and
// one ulp off, 10^6 random directions; 10^8 in DISABLED_ManyRandomPolar), and that the kernel
// declines each case it must.
//
// Decoders: trig (the reference: cos/sin per call, double) and tables of the decoded directions
// for one hemisphere (the seed's 2^15-entry list for FS264), the other hemisphere by mirroring y:
// in double (bit-identical to trig), float (x and z per code, 8 bytes, and y per row: the very
// floats of the seed's three-float list in two thirds of its bytes, since y is one float per
// row; 256 KiB for FS264), int16 scaled by 32767 and renormalised (unit length
// within 1e-15, as codec.h asks), and int8 scaled by 127, with or without renormalisation (the
// seed's "live with the consequences": length off by up to 6.2e-3). A mirrored code is not at a
// fixed offset (rows are numbered from the south pole, so row r maps to row L-1-r with the same
// j); its row comes from a coarse table of code >> k plus a fixed number of branch-free steps,
// then a per-row shift and sign. Codes >= codeCount() decode like code 0 (the south pole, which
// is also what all-zero bytes hold). No decoder reads out of bounds.
//
// Exact worst cases (exactMaxError): rounding encoder: the farthest corner of any cell from its
// decoded direction (pole cells: the rim of the cap). Nearest encoder: the farthest Voronoi
// vertex of any cell from its decoded direction. A Voronoi vertex is the circumcentre of a
// Delaunay triangle; when Eseed < the row gap, every Delaunay triangle has two codes adjacent in
// one row and the third in the next row within 2 Eseed of them (three codes in one row lie on
// that row's circle, whose radius is a full row gap; two codes of a row that are not adjacent
// have a code of the row between them strictly inside their circle). So the circumcentres of
// those triples, kept when no code is closer than the triple, are all the vertices.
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

#include "povcodec/vec3.h"

namespace povcodec {

class DirectionCodec;

inline constexpr uint32_t kRingInvalidInputCode = 0;

struct RingTable {
  std::vector<double> latitude;    // radians, strictly increasing, south to north
  std::vector<uint32_t> lngCount;  // codes per row, >= 1; exactly 1 on a pole row
  std::vector<double> lngOffset;   // per row, in cells of that row; empty means all 0
};

enum class RingEncoder { rounding, nearestReference, nearest };
enum class RingDecoder { trig, tableF64, tableF32, tableI16, tableI8, tableI8Renormalised };

// Where the worst case of an encoder/decoder pair is, and how large it is.
struct RingWorstCase {
  double maxDeg = 0;  // supremum of the angle between an input and its decoded code
  Vec3 where;         // a point where it is reached (a cell corner or Voronoi vertex)
  uint32_t code = 0;  // the code that point encodes to (one of them, on a tie)
};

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
  // The nearest encoder's is forEachVoronoiVertex's search, about 0.2 s for 65536 codes with
  // all six decoders at once (done up to 2^16 codes; beyond, `dec` alone: fs18 0.35 s, fs24
  // 22 s), the rounding encoder's a fifth of that.
  RingWorstCase exactMaxError(RingEncoder e, RingDecoder dec) const;
  // Calls visit(v, k) for every vertex v of the Voronoi cell of every code k (the nearest
  // encoder: sites the trig centres, ties within 1e-14 in score). A vertex shared by several
  // cells is visited once for each, and a vertex of co-circular codes may be visited more than
  // once for one cell. This is the one search for those vertices: exactMaxError(nearest, ...)
  // takes the supremum over all of them of the angle to decode(k), and scheme_geometry.cpp's
  // nearestGeometry each row's worst case and each cell's polygon (its test checks the search
  // against an independent construction of the cells by clipping, for fs264, tuned16 and
  // smith16). Memory a few rows; about 0.04 s for 65536 codes (tuned16, fs264).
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
  // The kernel (ring_code.h): the code of u = d/|d| from K1's key (kernelKeyOf), y = u.y,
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

// A DirectionCodec over a ring code (the registry's ring codecs are all made here).
struct RingCodecSpec {
  std::string name;
  std::string summary;
  int bits = 16;
  RingEncoder encoder = RingEncoder::nearest;
  RingDecoder decoder = RingDecoder::trig;
  // When set, maxError() returns this (tabulated from exactMaxError, see the codec's file)
  // instead of computing the exact case on first call.
  std::optional<double> tabulatedMaxDeg;
  std::string tabulatedHow;
};
std::unique_ptr<DirectionCodec> makeRingCodec(std::shared_ptr<const RingCode> code,
                                              RingCodecSpec spec);
// The ring code (and, when `encoder` is given, the encoder) behind a codec makeRingCodec made;
// nullptr for any other codec. For the stability matrix's cell boundaries (stability.h).
const RingCode* ringCodeOf(const DirectionCodec& codec, RingEncoder* encoder = nullptr);

std::string ringEncoderName(RingEncoder e);
std::string ringDecoderName(RingDecoder d);

}  // namespace povcodec
