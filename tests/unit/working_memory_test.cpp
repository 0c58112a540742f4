// Working memory (io/working_memory.h): zeroed, the size asked for, movable; big blocks on
// 2 MiB boundaries in huge pages wherever the kernel's THP mode gives them to memory that asks.
#include "povcodec/io/working_memory.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

namespace povcodec {
namespace {

TEST(WorkingMemory, ZeroedWritableAndMovable) {
  for (size_t bytes : {size_t{0}, size_t{100}, WorkingMemory::kHugePagesFrom - 1,
                       WorkingMemory::kHugePagesFrom, size_t{3} << 20}) {
    SCOPED_TRACE(bytes);
    WorkingArray<uint8_t> a(bytes);
    ASSERT_EQ(a.size(), bytes);
    for (uint8_t v : a) ASSERT_EQ(v, 0);
    for (auto& v : a) v = 0xab;
    WorkingArray<uint8_t> b = std::move(a);
    ASSERT_EQ(b.size(), bytes);
    for (uint8_t v : b) ASSERT_EQ(v, 0xab);
    if (bytes >= WorkingMemory::kHugePagesFrom) {
      EXPECT_EQ(reinterpret_cast<uintptr_t>(b.data()) % (2u << 20), 0u);
    }
  }
}

// The kB of AnonHugePages in /proc/self/smaps for the mapping that holds p.
long hugeKbAt(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  const auto at = reinterpret_cast<uintptr_t>(p);
  while (std::getline(smaps, line)) {
    uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= at && at < hi;
      continue;
    }
    if (inside && line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
  }
  return -1;
}

TEST(WorkingMemory, BigBlocksAreHugePagesWhereTheKernelGivesThem) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(mode, modes);
  if (modes.find("[never]") != std::string::npos || modes.empty())
    GTEST_SKIP() << "transparent huge pages are off here: " << modes;
  WorkingArray<uint32_t> a(size_t{1} << 20);  // 4 MiB: two huge pages
  for (size_t i = 0; i < a.size(); i += 1024) a[i] = 1;
  EXPECT_GT(hugeKbAt(a.data()), 0) << "THP mode " << modes;
}

// A last huge page the block would fill by a few bytes stays in small pages: 2 MiB and 8 bytes
// is one huge page and one small one, not two huge pages. Under THP mode "madvise" only, where only
// the advised range gets huge pages.
TEST(WorkingMemory, AFewBytesPastAHugePageStayInSmallPages) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(mode, modes);
  if (modes.find("[madvise]") == std::string::npos)
    GTEST_SKIP() << "transparent huge pages are not in madvise mode here: " << modes;
  WorkingArray<uint8_t> b((size_t{2} << 20) + 8);
  for (size_t i = 0; i < b.size(); i += 4096) b[i] = 1;
  b[b.size() - 1] = 1;
  EXPECT_EQ(hugeKbAt(b.data() + (size_t{2} << 20)), 0) << "the last 8 bytes got a huge page";
  EXPECT_GT(hugeKbAt(b.data()), 0) << "the first 2 MiB lost its huge page";
}

}  // namespace
}  // namespace povcodec
