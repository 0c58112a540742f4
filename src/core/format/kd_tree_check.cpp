#include "povcodec/format/kd_tree_check.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "povcodec/format/map_reader.h"

namespace povcodec {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The axis POV-Ray would have chosen over this extent (PhotonMap::sortAndSubdivide: X unless Y
// is strictly wider, then Z unless strictly wider still; same float arithmetic).
// Without branches: on maps that are not trees (or not yet known to be) these comparisons are
// coin flips, and mispredicted branches were most of the check's time. `w` is the extent on
// the axis chosen so far, the same float the branches compared with.
inline int widestAxis(const float mn[3], const float mx[3]) {
  const float e0 = mx[0] - mn[0], e1 = mx[1] - mn[1], e2 = mx[2] - mn[2];
  const bool y = e1 > e0;
  const float w = y ? e1 : e0;
  return e2 > w ? 2 : static_cast<int>(y);
}

// The extents merge by std::min / std::max from +-inf: a NaN coordinate never enters one (it
// leaves that axis at inf .. -inf, extent -inf for the widest-axis rule), and the result is the
// same in any merge order (only the sign of a zero can differ, which no comparison here sees).
inline void mergeExtent(float mn[3], float mx[3], const float cmn[3], const float cmx[3]) {
  for (int a = 0; a < 3; ++a) {
    mn[a] = std::min(mn[a], cmn[a]);
    mx[a] = std::max(mx[a], cmx[a]);
  }
}

// The recursion's extents: x, y, z in lanes 0-2 (lane 3 is whatever the load brought and is
// never read). Four floats in one register, stored and reloaded whole, so the extent a child
// returns reaches its parent by store forwarding (three float stores read back as a vector
// stalled the check for most of its time). GCC and Clang vector extensions, so any target.
using V4 = float __attribute__((vector_size(16)));
struct Box {
  V4 mn, mx;
};
// std::min(a, c) and std::max(a, c), lane by lane, exactly: (c < a) ? c : a and (a < c) ? c : a.
inline V4 vmin(V4 a, V4 c) {
  return c < a ? c : a;
}
inline V4 vmax(V4 a, V4 c) {
  return a < c ? c : a;
}
constexpr V4 kInfs = {kInf, kInf, kInf, kInf};

inline int widestAxis(const Box& b) {
  const V4 e = b.mx - b.mn;
  const float mn[3] = {0, 0, 0}, mx[3] = {e[0], e[1], e[2]};
  return widestAxis(mn, mx);  // e - 0 == e exactly: the same comparisons
}

// One record as the recursion reads it.
struct Node {
  V4 loc;
  uint8_t info;
};

// A node's own rules: given its left half's extent (+-inf with none), its record and its right
// half's extent, adds its counts to r and returns its range's extent.
inline Box joinNode(const Box& left, bool hasLeft, const Node& n, const Box& right, bool hasRight,
                    KdTreeReport& r) {
  r.infoAbove2 += n.info > 2;
  // An info byte above 2 is no axis and has no sides to check: it reads axis 0 here only to
  // keep the code free of branches, and `axis` masks its counts.
  const bool axis = n.info <= 2;
  const int a = axis ? n.info : 0;
  const float pivot = n.loc[a];
  // Everything in the left half must lie at or below the node, everything in the right half
  // at or above it.
  r.inexactNodes += axis & hasLeft & (left.mx[a] > pivot);
  r.inexactNodes += axis & hasRight & (right.mn[a] < pivot);
  const Box b{vmin(vmin(left.mn, n.loc), right.mn), vmax(vmax(left.mx, n.loc), right.mx)};
  r.axisMismatches += axis & (n.info != widestAxis(b));
  return b;
}

constexpr Box kEmpty{kInfs, -kInfs};

// The rules over a range [lo, hi] that the records at hand cover whole, by recursion: returns
// its extent and adds its counts to r. at(i) gives record i. Depth: log2 of the range.
// A leaf (half of all records): POV-Ray writes info 0. Its extent is its own location as
// min/max from +-inf make it.
inline Box leaf(const Node& n, KdTreeReport& r) {
  const Box b{vmin(kInfs, n.loc), vmax(-kInfs, n.loc)};
  r.infoAbove2 += n.info > 2;
  r.leafNonZero += n.info != 0;
  r.axisMismatches += (n.info <= 2) & (n.info != widestAxis(b));
  return b;
}

template <class At>
Box checkRange(const At& at, uint64_t lo, uint64_t hi, KdTreeReport& r) {
  // The ranges of one to three records (three quarters of all records) without a call each:
  // [lo] a leaf; [lo, lo + 1] the node at lo and a right leaf; [lo, lo + 2] a leaf, the node,
  // a leaf.
  switch (hi - lo) {
    case 0:
      return leaf(at(lo), r);
    case 1:
      return joinNode(kEmpty, false, at(lo), leaf(at(hi), r), true, r);
    case 2: {
      const Box left = leaf(at(lo), r);
      return joinNode(left, true, at(lo + 1), leaf(at(hi), r), true, r);
    }
    default:
      break;
  }
  const uint64_t mid = lo + ((hi - lo) >> 1);  // (lo + hi) >> 1 as POV-Ray, without overflow
  const Box left = lo < mid ? checkRange(at, lo, mid - 1, r) : kEmpty;
  const Node n = at(mid);
  const Box right = mid < hi ? checkRange(at, mid + 1, hi, r) : kEmpty;
  return joinNode(left, lo < mid, n, right, mid < hi, r);
}

}  // namespace

KdTreeCheck::KdTreeCheck(uint64_t count) : count_(count) {
  if (count > 0) pending_ = true, pendingLo_ = 0, pendingHi_ = count - 1;
}

void KdTreeCheck::descend() {
  Frame& f = stack_[depth_++];
  f.hi = pendingHi_;
  f.mid = pendingLo_ + ((pendingHi_ - pendingLo_) >> 1);
  f.hasLeft = pendingLo_ < f.mid;
  f.nodeSeen = false;
  for (int a = 0; a < 3; ++a) f.mn[a] = kInf, f.mx[a] = -kInf;
  // Without a left half the next record is this frame's node.
  pending_ = f.hasLeft;
  pendingHi_ = f.mid - 1;
}

void KdTreeCheck::closeRange(uint64_t hi, const float mn[3], const float mx[3]) {
  // Close every range that ends with this record, innermost first, merging its extent into its
  // parent. A frame whose node is not seen yet ends after its node, so the loop stops there.
  const float* cmn = mn;
  const float* cmx = mx;
  if (depth_ == 0)
    std::memcpy(extentMn_, mn, sizeof extentMn_), std::memcpy(extentMx_, mx, sizeof extentMx_);
  while (depth_ > 0) {
    Frame& parent = stack_[depth_ - 1];
    // If the parent's node is already seen, this is its right half, which must lie at or
    // above the node.
    if (parent.nodeSeen && parent.axis <= 2)
      report_.inexactNodes += cmn[parent.axis] < parent.pivot;
    mergeExtent(parent.mn, parent.mx, cmn, cmx);
    if (!parent.nodeSeen || parent.hi != hi) return;
    report_.axisMismatches += parent.axis <= 2 && parent.axis != widestAxis(parent.mn, parent.mx);
    --depth_;
    cmn = parent.mn;
    cmx = parent.mx;
    if (depth_ == 0)
      std::memcpy(extentMn_, cmn, sizeof extentMn_), std::memcpy(extentMx_, cmx, sizeof extentMx_);
  }
}

template <class At>
void KdTreeCheck::run(const At& at, size_t n) {
  // The traversal ends with the last record: anything after it is not counted.
  n = static_cast<size_t>(std::min<uint64_t>(n, count_ - next_));
  const uint64_t base = next_;  // at(i) is record base + i
  const uint64_t end = base + n;
  auto local = [&](uint64_t index) { return at(index - base); };
  while (next_ < end) {
    if (pending_) {
      if (pendingHi_ < end) {
        // The whole range is at hand: recursion, then close it like any completed child.
        const Box b = checkRange(local, pendingLo_, pendingHi_, report_);
        const float mn[3] = {b.mn[0], b.mn[1], b.mn[2]}, mx[3] = {b.mx[0], b.mx[1], b.mx[2]};
        report_.records += pendingHi_ - pendingLo_ + 1;
        next_ = pendingHi_ + 1;
        pending_ = false;
        closeRange(pendingHi_, mn, mx);
      } else {
        descend();
      }
      continue;
    }
    // The next record is the top frame's node.
    const Node n = local(next_);
    const float loc[3] = {n.loc[0], n.loc[1], n.loc[2]};
    const uint8_t info = n.info;
    const uint64_t index = next_++;
    ++report_.records;
    report_.infoAbove2 += info > 2;
    Frame& node = stack_[depth_ - 1];
    node.axis = info;
    node.nodeSeen = true;
    if (info <= 2) {
      node.pivot = loc[info];
      // The left half's extent is complete: everything in it must lie at or below the node.
      report_.inexactNodes += node.hasLeft && node.mx[info] > node.pivot;
    }
    mergeExtent(node.mn, node.mx, loc, loc);
    if (node.mid < node.hi) {
      pending_ = true;
      pendingLo_ = node.mid + 1;
      pendingHi_ = node.hi;
      continue;
    }
    // No right half: the frame is complete.
    report_.axisMismatches += info <= 2 && info != widestAxis(node.mn, node.mx);
    --depth_;
    closeRange(index, node.mn, node.mx);
  }
}

void KdTreeCheck::add(const float loc[3], uint8_t info) {
  run([&](uint64_t) { return Node{V4{loc[0], loc[1], loc[2], 0}, info}; }, 1);
}

void KdTreeCheck::addMany(std::span<const PhotonRecord> records, Endian e) {
  const PhotonRecord* p = records.data();
  if (e == (std::endian::native == std::endian::little ? Endian::little : Endian::big)) {
    // 16 bytes from the record's start: the location, and the RGBE bytes in lane 3.
    run(
        [p](uint64_t i) {
          Node n;
          std::memcpy(&n.loc, &p[i], sizeof n.loc);
          n.info = p[i].info;
          return n;
        },
        records.size());
  } else {
    run(
        [p, e](uint64_t i) {
          float loc[3];
          photonLocation(p[i], e, loc);
          return Node{V4{loc[0], loc[1], loc[2], 0}, p[i].info};
        },
        records.size());
  }
}

const KdTreeReport& KdTreeCheck::finish() {
  return report_;
}

KdTreeReport KdTreeCheck::joinAtRoot(const KdTreeCheck& left, const float loc[3], uint8_t info,
                                     const KdTreeCheck& right) {
  KdTreeReport r = left.report_;
  r.records += 1 + right.report_.records;
  r.infoAbove2 += right.report_.infoAbove2;
  r.leafNonZero += right.report_.leafNonZero;
  r.inexactNodes += right.report_.inexactNodes;
  r.axisMismatches += right.report_.axisMismatches;
  auto box = [](const KdTreeCheck& c) {
    return Box{V4{c.extentMn_[0], c.extentMn_[1], c.extentMn_[2], 0},
               V4{c.extentMx_[0], c.extentMx_[1], c.extentMx_[2], 0}};
  };
  const Node n{V4{loc[0], loc[1], loc[2], 0}, info};
  if (left.count_ + right.count_ == 0) {  // a one-record range: a leaf
    (void)leaf(n, r);
    return r;
  }
  (void)joinNode(box(left), left.count_ > 0, n, box(right), right.count_ > 0, r);
  return r;
}

}  // namespace povcodec
