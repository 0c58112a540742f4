// Checks, in one streaming pass with O(log n) memory, that a section's record order is the
// kd-tree POV-Ray builds (PhotonMap::sortAndSubdivide in POV-Ray's photons.cpp):
//   the range [lo, hi] has its node at mid = (lo + hi) >> 1, whose info byte is the axis
//   (0 X, 1 Y, 2 Z) with the greatest extent over the range (X unless Y is strictly larger,
//   then Z unless strictly larger still); records in [lo, mid) are <= the node on that axis,
//   records in (mid, hi] are >=; both halves recursively. A one-record range is a leaf, axis 0.
// The loader does not rebuild the tree, so a converter must keep this order; this check is how
// `info` shows that a map is one POV-Ray can gather from.
#pragma once

#include <cstdint>
#include <vector>

namespace povcodec {

struct KdTreeReport {
  uint64_t records = 0;
  uint64_t infoAbove2 = 0;       // info byte not an axis
  uint64_t leafNonZero = 0;      // a leaf whose info byte is not 0
  uint64_t orderViolations = 0;  // a record on the wrong side of its node
  uint64_t axisMismatches = 0;   // a node split on an axis that is not the widest
  bool ok() const { return infoAbove2 + leafNonZero + orderViolations + axisMismatches == 0; }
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
