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
#include <vector>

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
  struct Frame {
    uint64_t lo, hi, mid;
    float mn[3], mx[3];  // extent of the records of this range seen so far
    float pivot = 0;
    uint8_t axis = 0;
    bool nodeSeen = false;
  };
  void pushLeftSpine(uint64_t lo, uint64_t hi);
  void close(Frame& f);

  std::vector<Frame> stack_;
  uint64_t next_ = 0;
  uint64_t count_;
  KdTreeReport report_;
};

}  // namespace povcodec
