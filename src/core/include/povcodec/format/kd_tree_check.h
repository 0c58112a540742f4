// Checks, in one streaming pass with O(log n) memory, that a section's record order is the
// kd-tree POV-Ray builds (PhotonMap::sortAndSubdivide in POV-Ray's photons.cpp):
//   the range [lo, hi] has its node at mid = (lo + hi) >> 1, whose info byte is the axis
//   (0 X, 1 Y, 2 Z) with the greatest extent over the range (X unless Y is strictly larger,
//   then Z unless strictly larger still), both halves recursively; a one-record range is a
//   leaf, axis 0. The records of [lo, mid) are meant to be <= the node on that axis and those
//   of (mid, hi] >=, but POV-Ray's median selection (halfSortRec) is not exact, and a
//   two-record range is not sorted at all: real maps have nodes with a record on the wrong side
//   (the bundled mirror scene: 577 of its 4390 nodes). Those are counted, not held against the
//   map. What POV-Ray always produces, and what a shuffled or re-sorted map breaks, is the
//   structure: every split axis matches the widest extent of its range.
// The loader does not rebuild the tree, so a converter must keep this order; this check is how
// `info` shows that a map is still one POV-Ray built.
//
// Two ways in, same counts: add() takes one record at a time through a stack of the ranges
// still open; addMany() takes a chunk of records and checks every range that lies wholly inside
// it by direct recursion over the chunk (no stack frames, no per-record bookkeeping; only the
// few ranges that straddle a chunk's edge go through the stack). Either way memory is O(log n).
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include "povcodec/format/photon_map.h"

namespace povcodec {

struct KdTreeReport {
  uint64_t records = 0;
  uint64_t infoAbove2 = 0;      // info byte not an axis
  uint64_t leafNonZero = 0;     // a leaf whose info byte is not 0
  uint64_t inexactNodes = 0;    // nodes with a record on the wrong side (POV-Ray makes them)
  uint64_t axisMismatches = 0;  // a node split on an axis that is not the widest
  bool ok() const { return infoAbove2 + leafNonZero + axisMismatches == 0; }
};

class KdTreeCheck {
 public:
  explicit KdTreeCheck(uint64_t count);
  // Records in file order: location (native floats) and the info byte.
  void add(const float loc[3], uint8_t info);
  // The next records in file order (as stored: locations in byte order `e`).
  void addMany(std::span<const PhotonRecord> records, Endian e);
  // Call after the last record.
  const KdTreeReport& finish();

  // The check of a range from its parts, when they were checked apart (info checks a large
  // map's two halves on two threads): `left` the check of the records before the root
  // (mid = (n - 1) >> 1 of them), the root record itself, `right` the check of the records
  // after it. A range's shape depends only on its length, so each half is checked as a range
  // of its own length. Both checks must have had all their records.
  static KdTreeReport joinAtRoot(const KdTreeCheck& left, const float loc[3], uint8_t info,
                                 const KdTreeCheck& right);

 private:
  // A range [lo, hi] of two or more records whose node (at mid) or right half is still to come.
  // A range the records at hand cover whole (a leaf always does: about half of all records)
  // gets no frame: it is checked by recursion over those records on the spot.
  struct Frame {
    uint64_t hi, mid;
    float mn[3], mx[3];  // extent of the records of this range seen so far
    float pivot;         // the node's coordinate on its axis (set with nodeSeen, if axis <= 2)
    uint8_t axis;        // the node's info byte (set with nodeSeen)
    bool hasLeft;        // lo < mid: the range has a left half
    bool nodeSeen;
  };
  // A range's halves have at most half its records, and a frame's range has two or more, so a
  // root-to-node path holds at most 63 frames for any 64-bit count: a fixed array, no vector.
  static constexpr int kMaxDepth = 64;
  // Runs n records through the check; at(i) gives record i's location and info byte.
  template <class At>
  void run(const At& at, size_t n);
  // Opens the range [pendingLo_, pendingHi_] one level: a frame, and its left half pending.
  void descend();
  // A complete range [lo, hi] whose extent is (mn, mx): merged into its parent, and every frame
  // it completes closed.
  void closeRange(uint64_t hi, const float mn[3], const float mx[3]);
  // Inlined into add(): each runs about once per record.
  [[gnu::always_inline]] inline void mergeInto(Frame& parent, const float mn[3], const float mx[3]);
  [[gnu::always_inline]] inline void closeEndingAt(uint64_t index);

  Frame stack_[kMaxDepth];
  int depth_ = 0;
  // The range whose first record comes next, not opened yet (pending_), or none: then the next
  // record is the top frame's node.
  bool pending_ = false;
  uint64_t pendingLo_ = 0, pendingHi_ = 0;
  uint64_t next_ = 0;
  uint64_t count_;
  KdTreeReport report_;
  // The whole range's extent, once its last record is in (+-inf before, and with no record).
  float extentMn_[3] = {kInf, kInf, kInf};
  float extentMx_[3] = {-kInf, -kInf, -kInf};
  static constexpr float kInf = std::numeric_limits<float>::infinity();
};

}  // namespace povcodec
