#include "povcodec/format/kd_tree_check.h"

#include <algorithm>
#include <limits>

namespace povcodec {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The axis POV-Ray would have chosen over this extent (PhotonMap::sortAndSubdivide: X unless Y
// is strictly wider, then Z unless strictly wider still; same float arithmetic).
inline int widestAxis(const float mn[3], const float mx[3]) {
  int axis = 0;
  if ((mx[1] - mn[1]) > (mx[axis] - mn[axis])) axis = 1;
  if ((mx[2] - mn[2]) > (mx[axis] - mn[axis])) axis = 2;
  return axis;
}

}  // namespace

KdTreeCheck::KdTreeCheck(uint64_t count) : count_(count) {
  if (count > 0) pushLeftSpine(0, count - 1);
}

void KdTreeCheck::pushLeftSpine(uint64_t lo, uint64_t hi) {
  // In-order traversal: the first record of a range is reached by going left to the end.
  for (;;) {
    if (lo == hi) {  // a leaf: no frame, add() takes it from here
      leafNext_ = true;
      return;
    }
    Frame& f = stack_[depth_++];
    f.hi = hi;
    // (lo + hi) >> 1 as POV-Ray computes it, written so that it cannot overflow.
    f.mid = lo + ((hi - lo) >> 1);
    f.hasLeft = lo < f.mid;
    f.nodeSeen = false;
    for (int a = 0; a < 3; ++a) f.mn[a] = kInf, f.mx[a] = -kInf;
    if (!f.hasLeft) return;  // the next record is this frame's node
    hi = f.mid - 1;
  }
}

void KdTreeCheck::mergeInto(Frame& parent, const float mn[3], const float mx[3]) {
  // A child range is complete. If the parent's node is already seen, this is its right half,
  // which must lie at or above the node.
  if (parent.nodeSeen && parent.axis <= 2) report_.inexactNodes += mn[parent.axis] < parent.pivot;
  for (int a = 0; a < 3; ++a) {
    parent.mn[a] = std::min(parent.mn[a], mn[a]);
    parent.mx[a] = std::max(parent.mx[a], mx[a]);
  }
}

void KdTreeCheck::closeEndingAt(uint64_t index) {
  // Close every range that ends with this record, innermost first, merging its extent into its
  // parent. A frame whose node is not seen yet ends after its node, so the loop stops there.
  while (depth_ > 0) {
    Frame& f = stack_[depth_ - 1];
    if (!f.nodeSeen || f.hi != index) return;
    report_.axisMismatches += f.axis <= 2 && f.axis != widestAxis(f.mn, f.mx);
    if (--depth_ == 0) return;
    mergeInto(stack_[depth_ - 1], f.mn, f.mx);
  }
}

void KdTreeCheck::add(const float loc[3], uint8_t info) {
  // The traversal ends with the last record: anything after it is not counted.
  if (next_ >= count_) return;
  ++report_.records;
  report_.infoAbove2 += info > 2;
  const uint64_t index = next_++;
  if (leafNext_) {
    // A one-record range: a leaf, which POV-Ray writes with info 0. Its extent is the record's
    // own as min/max from +-inf make it (a NaN coordinate leaves that axis at inf .. -inf, so
    // the widest-axis rule sees extent -inf there, exactly as with a frame).
    leafNext_ = false;
    report_.leafNonZero += info != 0;
    float mn[3], mx[3];
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::min(kInf, loc[a]);
      mx[a] = std::max(-kInf, loc[a]);
    }
    report_.axisMismatches += info <= 2 && info != widestAxis(mn, mx);
    if (depth_ == 0) return;  // the whole section is this one record
    mergeInto(stack_[depth_ - 1], mn, mx);
    closeEndingAt(index);
    return;
  }
  Frame& node = stack_[depth_ - 1];  // the top frame's node is the next record in order
  node.axis = info;
  node.nodeSeen = true;
  if (info <= 2) {
    node.pivot = loc[info];
    // The left half's extent is complete: everything in it must lie at or below the node.
    report_.inexactNodes += node.hasLeft && node.mx[info] > node.pivot;
  }
  for (int a = 0; a < 3; ++a) {
    node.mn[a] = std::min(node.mn[a], loc[a]);
    node.mx[a] = std::max(node.mx[a], loc[a]);
  }
  if (node.mid < node.hi) {
    pushLeftSpine(node.mid + 1, node.hi);
    return;
  }
  closeEndingAt(index);
}

const KdTreeReport& KdTreeCheck::finish() {
  return report_;
}

}  // namespace povcodec
