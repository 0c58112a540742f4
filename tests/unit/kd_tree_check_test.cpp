// The streaming kd-tree check against real POV-Ray maps, a tree built here with an exact median,
// and the same records shuffled; and rgbeChannel's table, which info's flux range relies on.
#include "povcodec/format/kd_tree_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

#include "povcodec/analysis/map_info.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/photon_map.h"
#include "test_util.h"

namespace povcodec {
namespace {

struct Point {
  float p[3];
  uint8_t info = 0;
};

// POV-Ray's layout (PhotonMap::sortAndSubdivide) with an exact median: every record on its side.
void buildExact(std::vector<Point>& v, int lo, int hi) {
  if (lo > hi) return;
  if (lo == hi) {
    v[lo].info = 0;
    return;
  }
  float mn[3], mx[3];
  for (int a = 0; a < 3; ++a) {
    mn[a] = mx[a] = v[lo].p[a];
    for (int i = lo; i <= hi; ++i)
      mn[a] = std::min(mn[a], v[i].p[a]), mx[a] = std::max(mx[a], v[i].p[a]);
  }
  int axis = 0;
  if (mx[1] - mn[1] > mx[axis] - mn[axis]) axis = 1;
  if (mx[2] - mn[2] > mx[axis] - mn[axis]) axis = 2;
  const int mid = (lo + hi) >> 1;
  std::nth_element(v.begin() + lo, v.begin() + mid, v.begin() + hi + 1,
                   [axis](const Point& a, const Point& b) { return a.p[axis] < b.p[axis]; });
  v[mid].info = static_cast<uint8_t>(axis);
  buildExact(v, lo, mid - 1);
  buildExact(v, mid + 1, hi);
}

KdTreeReport check(const std::vector<Point>& v) {
  KdTreeCheck c(v.size());
  for (const auto& x : v) c.add(x.p, x.info);
  return c.finish();
}

std::vector<Point> randomPoints(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10, 10);
  std::vector<Point> v(n);
  for (auto& x : v) x.p[0] = u(rng), x.p[1] = 0.3f * u(rng), x.p[2] = 2 * u(rng);
  return v;
}

TEST(KdTreeCheck, ExactTreePassesWithNoInexactNodes) {
  for (size_t n : {0, 1, 2, 3, 7, 100, 1023, 1024, 5000}) {
    auto v = randomPoints(n, static_cast<uint32_t>(n));
    buildExact(v, 0, static_cast<int>(n) - 1);
    const auto r = check(v);
    EXPECT_TRUE(r.ok()) << n;
    EXPECT_EQ(r.records, n);
    EXPECT_EQ(r.inexactNodes, 0u) << n;
  }
}

TEST(KdTreeCheck, ShuffledOrMarkedTreeFails) {
  auto v = randomPoints(2000, 7);
  buildExact(v, 0, 1999);
  auto shuffled = v;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(1));
  EXPECT_GT(check(shuffled).axisMismatches, 0u);
  auto badInfo = v;
  badInfo[999].info = 7;
  EXPECT_EQ(check(badInfo).infoAbove2, 1u);
  auto badLeaf = v;
  badLeaf[1].info = 2;  // ranges [0,999] .. [0,1] have nodes at 0; [1,1] is a leaf
  EXPECT_EQ(check(badLeaf).leafNonZero, 1u);
  // Moving one record across its node is an inexact node, not a failure: POV-Ray does it too.
  auto swapped = v;
  std::swap(swapped[998].p, swapped[1000].p);
  EXPECT_GT(check(swapped).inexactNodes + check(swapped).axisMismatches, 0u);
}

// The same rules by plain recursion over [lo, hi] (the streaming check's frames, leaves and
// merges in the same order), to hold the streaming check to every count on hostile input.
struct Extent {
  float mn[3], mx[3];
};

Extent referenceRange(const std::vector<Point>& v, uint64_t lo, uint64_t hi, KdTreeReport& r) {
  Extent e;
  for (int a = 0; a < 3; ++a)
    e.mn[a] = std::numeric_limits<float>::infinity(),
    e.mx[a] = -std::numeric_limits<float>::infinity();
  const uint64_t mid = (lo + hi) >> 1;
  auto merge = [&e](const Extent& c) {
    for (int a = 0; a < 3; ++a)
      e.mn[a] = std::min(e.mn[a], c.mn[a]), e.mx[a] = std::max(e.mx[a], c.mx[a]);
  };
  if (lo < mid) merge(referenceRange(v, lo, mid - 1, r));
  const Point& node = v[mid];
  ++r.records;
  if (node.info > 2) ++r.infoAbove2;
  if (lo == hi && node.info != 0) ++r.leafNonZero;
  const float pivot = node.info <= 2 ? node.p[node.info] : 0;
  if (node.info <= 2 && lo < mid && e.mx[node.info] > pivot) ++r.inexactNodes;
  for (int a = 0; a < 3; ++a)
    e.mn[a] = std::min(e.mn[a], node.p[a]), e.mx[a] = std::max(e.mx[a], node.p[a]);
  if (mid < hi) {
    const Extent right = referenceRange(v, mid + 1, hi, r);
    if (node.info <= 2 && right.mn[node.info] < pivot) ++r.inexactNodes;
    merge(right);
  }
  int axis = 0;
  if ((e.mx[1] - e.mn[1]) > (e.mx[axis] - e.mn[axis])) axis = 1;
  if ((e.mx[2] - e.mn[2]) > (e.mx[axis] - e.mn[axis])) axis = 2;
  if (node.info <= 2 && node.info != axis) ++r.axisMismatches;
  return e;
}

void expectSameCounts(const KdTreeReport& got, const KdTreeReport& want, size_t n, int variant,
                      size_t chunk) {
  EXPECT_EQ(got.records, want.records) << n << " " << variant << " chunk " << chunk;
  EXPECT_EQ(got.infoAbove2, want.infoAbove2) << n << " " << variant << " chunk " << chunk;
  EXPECT_EQ(got.leafNonZero, want.leafNonZero) << n << " " << variant << " chunk " << chunk;
  EXPECT_EQ(got.inexactNodes, want.inexactNodes) << n << " " << variant << " chunk " << chunk;
  EXPECT_EQ(got.axisMismatches, want.axisMismatches) << n << " " << variant << " chunk " << chunk;
}

// The points as stored records in byte order e (what addMany reads).
std::vector<PhotonRecord> asRecords(const std::vector<Point>& v, Endian e) {
  std::vector<PhotonRecord> out(v.size());
  const bool swap =
      e != (std::endian::native == std::endian::little ? Endian::little : Endian::big);
  for (size_t i = 0; i < v.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      uint32_t bits = std::bit_cast<uint32_t>(v[i].p[a]);
      if (swap) bits = std::byteswap(bits);
      out[i].loc[a] = std::bit_cast<float>(bits);
    }
    out[i].info = v[i].info;
  }
  return out;
}

TEST(KdTreeCheck, HostileInputCountsMatchTheRecursiveRules) {
  std::mt19937 rng(20260101);
  const float inf = std::numeric_limits<float>::infinity();
  const float special[] = {std::numeric_limits<float>::quiet_NaN(), inf, -inf, 0.0f, -0.0f, 1, -1};
  const uint8_t infos[] = {0, 1, 2, 3, 255};
  std::vector<size_t> sizes;
  for (size_t n = 0; n <= 70; ++n) sizes.push_back(n);
  for (size_t n : {127, 128, 129, 1000, 4097, 65537}) sizes.push_back(n);
  for (size_t n : sizes)
    for (int variant = 0; variant < 4; ++variant) {
      std::vector<Point> v(n);
      for (auto& x : v) {
        for (float& c : x.p) {
          const uint32_t k = rng() % 8;
          c = variant == 0 || k == 7 ? std::uniform_real_distribution<float>(-4, 4)(rng)
                                     : special[k];
        }
        x.info = variant == 3 ? 0 : infos[rng() % 5];
      }
      if (variant == 3) buildExact(v, 0, static_cast<int>(n) - 1);
      KdTreeReport want;
      if (n) referenceRange(v, 0, n - 1, want);
      KdTreeCheck c(n);
      for (const auto& x : v) c.add(x.p, x.info);
      for (int extra = 0; extra < 3; ++extra) c.add(v.empty() ? special : v[0].p, 7);  // ignored
      expectSameCounts(c.finish(), want, n, variant, 1);
      // The two halves checked apart and joined at the root, as info does on two threads.
      if (n > 0) {
        const size_t mid = (n - 1) >> 1;
        const auto records = asRecords(v, Endian::little);
        KdTreeCheck left(mid), right(n - 1 - mid);
        left.addMany(std::span(records).first(mid), Endian::little);
        right.addMany(std::span(records).subspan(mid + 1), Endian::little);
        expectSameCounts(KdTreeCheck::joinAtRoot(left, v[mid].p, v[mid].info, right), want, n,
                         variant, 0);
      }
      // addMany, in chunks of every size class (one record, a few, across the ranges' edges,
      // the whole section at once, more than the section), from records in either byte order.
      for (size_t chunk : {size_t{1}, size_t{3}, size_t{64}, size_t{1000}, n + 5}) {
        for (Endian e : {Endian::little, Endian::big}) {
          const auto records = asRecords(v, e);
          KdTreeCheck m(n);
          for (size_t first = 0; first < records.size(); first += chunk)
            m.addMany(std::span(records).subspan(first, std::min(chunk, records.size() - first)),
                      e);
          m.addMany(asRecords(v.empty() ? std::vector<Point>(2) : v, e), e);  // ignored
          expectSameCounts(m.finish(), want, n, variant, chunk);
        }
      }
    }
}

// info on a map large enough to be read on two threads (split at the surface root, the
// halves' checks joined there) gives the counts of the reference recursion: on a tree built
// here and on the same records with hostile info bytes and locations.
TEST(KdTreeCheck, InfoOnTwoThreadsGivesTheReferenceCounts) {
  test::TempDir dir;
  const size_t n = (size_t{1} << 20) + 12345;
  auto v = randomPoints(n, 11);
  buildExact(v, 0, static_cast<int>(n) - 1);
  for (int variant = 0; variant < 2; ++variant) {
    if (variant == 1) {
      std::mt19937 rng(5);
      for (size_t i = 0; i < n; i += 1 + rng() % 1000) {
        v[i].info = static_cast<uint8_t>(rng() % 5);
        v[i].p[rng() % 3] = (rng() & 1) ? std::numeric_limits<float>::quiet_NaN() : -0.0f;
      }
    }
    KdTreeReport want;
    referenceRange(v, 0, n - 1, want);
    test::writeBytes(dir.file("t.ph"), test::syntheticMapBytes(asRecords(v, Endian::little),
                                                               asRecords(v, Endian::little)));
    const auto info = mapInfo(dir.file("t.ph"));
    ASSERT_TRUE(info) << info.error().describe();
    expectSameCounts(info->surface.kdTree, want, n, variant, 0);
    expectSameCounts(info->media.kdTree, want, n, variant, 0);
    if (variant == 0) {
      EXPECT_TRUE(info->surface.kdTree.ok());
    }
  }
}

TEST(KdTreeCheck, RealPovRayMapsAreTreesAsPovRayBuildsThem) {
  int maps = 0;
  for (const auto& e : std::filesystem::directory_iterator(POVCODEC_SCENE_MAPS)) {
    if (e.path().extension() != ".ph") continue;
    auto r = MapReader::open(e.path().string());
    ASSERT_TRUE(r) << r.error().describe();
    std::vector<PhotonRecord> buf(4096);
    std::optional<KdTreeCheck> kd;
    std::vector<KdTreeReport> reports;
    for (;;) {
      auto c = r->next(buf);
      ASSERT_TRUE(c) << c.error().describe();
      if (c->count == 0) break;
      if (c->first == 0) {
        if (kd) reports.push_back(kd->finish());
        kd.emplace(c->section == Section::surface ? r->layout().surfaceCount
                                                  : *r->layout().mediaCount);
      }
      // The first map one record at a time, the others by chunks: both ways in.
      if (maps == 0) {
        for (size_t i = 0; i < c->count; ++i) {
          float loc[3];
          photonLocation(buf[i], r->layout().endian, loc);
          kd->add(loc, buf[i].info);
        }
      } else {
        kd->addMany(std::span(buf).first(c->count), r->layout().endian);
      }
    }
    if (kd) reports.push_back(kd->finish());
    for (const auto& k : reports) {
      EXPECT_TRUE(k.ok()) << e.path() << ": " << k.axisMismatches << " axis mismatches";
      EXPECT_GT(k.records, 0u);
    }
    ++maps;
  }
  EXPECT_GE(maps, 5);
}

// The table must give the very doubles of the std::ldexp it replaced, for all 65536 inputs.
TEST(RgbeChannel, TableEqualsLdexpBitForBit) {
  for (int e = 0; e < 256; ++e)
    for (int m = 0; m < 256; ++m) {
      const double want = e == 0 ? 0.0 : std::ldexp(static_cast<double>(m), e - 258);
      const double got = rgbeChannel(static_cast<uint8_t>(m), static_cast<uint8_t>(e));
      ASSERT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(want)) << m << " " << e;
    }
}

}  // namespace
}  // namespace povcodec
