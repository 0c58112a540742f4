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
#pragma once

#include <cstdint>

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
  // Call after the last record.
  const KdTreeReport& finish();

 private:
  // A range [lo, hi] of two or more records whose node (at mid) or right half is still to come.
  // One-record ranges, the leaves (about half of all records), get no frame: leafNext_ says the
  // next record is one, and add() closes it on the spot.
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
  void pushLeftSpine(uint64_t lo, uint64_t hi);
  // Inlined into add(): each runs about once per record.
  [[gnu::always_inline]] inline void mergeInto(Frame& parent, const float mn[3], const float mx[3]);
  [[gnu::always_inline]] inline void closeEndingAt(uint64_t index);

  Frame stack_[kMaxDepth];
  int depth_ = 0;
  bool leafNext_ = false;
  uint64_t next_ = 0;
  uint64_t count_;
  KdTreeReport report_;
};

}  // namespace povcodec
