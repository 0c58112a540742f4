#include "povcodec/kd_tree_check.h"

#include <algorithm>
#include <limits>

namespace povcodec {

KdTreeCheck::KdTreeCheck(uint64_t count) : count_(count) {
  if (count > 0) pushLeftSpine(0, count - 1);
}

void KdTreeCheck::pushLeftSpine(uint64_t lo, uint64_t hi) {
  // In-order traversal: the first record of a range is reached by going left to the end.
  for (;;) {
    Frame f;
    f.lo = lo;
    f.hi = hi;
    f.mid = (lo + hi) >> 1;
    std::fill(f.mn, f.mn + 3, std::numeric_limits<float>::infinity());
    std::fill(f.mx, f.mx + 3, -std::numeric_limits<float>::infinity());
    stack_.push_back(f);
    if (f.mid == lo) break;
    hi = f.mid - 1;
  }
}

void KdTreeCheck::close(Frame& f) {
  // The axis POV-Ray would have chosen over this range's extent (same float arithmetic).
  int axis = 0;
  if ((f.mx[1] - f.mn[1]) > (f.mx[axis] - f.mn[axis])) axis = 1;
  if ((f.mx[2] - f.mn[2]) > (f.mx[axis] - f.mn[axis])) axis = 2;
  if (f.axis <= 2 && f.axis != axis) ++report_.axisMismatches;
}

void KdTreeCheck::add(const float loc[3], uint8_t info) {
  if (next_ >= count_ || stack_.empty()) return;
  Frame& node = stack_.back();  // the top frame's node is always the next record in order
  ++report_.records;
  if (info > 2) ++report_.infoAbove2;
  if (node.lo == node.hi && info != 0) ++report_.leafNonZero;
  node.axis = info;
  node.nodeSeen = true;
  if (info <= 2) {
    node.pivot = loc[info];
    // The left half's extent is complete: everything in it must lie at or below the node.
    if (node.lo < node.mid && node.mx[info] > node.pivot) ++report_.inexactNodes;
  }
  for (int a = 0; a < 3; ++a) {
    node.mn[a] = std::min(node.mn[a], loc[a]);
    node.mx[a] = std::max(node.mx[a], loc[a]);
  }
  const uint64_t index = next_++;
  if (node.mid < node.hi) {
    pushLeftSpine(node.mid + 1, node.hi);
    return;
  }
  // Close every range that ends with this record, merging its extent into its parent.
  while (!stack_.empty() && stack_.back().nodeSeen && stack_.back().hi == index) {
    Frame done = stack_.back();
    stack_.pop_back();
    close(done);
    if (stack_.empty()) break;
    Frame& parent = stack_.back();
    if (parent.nodeSeen && parent.axis <= 2 && done.mn[parent.axis] < parent.pivot)
      ++report_.inexactNodes;  // right half below the node
    for (int a = 0; a < 3; ++a) {
      parent.mn[a] = std::min(parent.mn[a], done.mn[a]);
      parent.mx[a] = std::max(parent.mx[a], done.mx[a]);
    }
  }
}

const KdTreeReport& KdTreeCheck::finish() {
  return report_;
}

}  // namespace povcodec
