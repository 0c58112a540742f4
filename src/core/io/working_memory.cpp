#include "povcodec/io/working_memory.h"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>
#include <utility>

namespace povcodec {

namespace {

constexpr size_t kHugePage = 2u << 20;

size_t roundUp(size_t n, size_t to) {
  return (n + to - 1) / to * to;
}

}  // namespace

WorkingMemory::WorkingMemory(size_t bytes) : size_(bytes) {
  if (bytes == 0) return;
  if (bytes >= kHugePagesFrom) {
    // A mapping one huge page longer than needed, so that a 2 MiB-aligned range of whole huge
    // pages fits in it; the unaligned ends are given back at once. Accounted as calloc's memory
    // is (no MAP_NORESERVE): a request the system cannot back fails here, as bad_alloc.
    const size_t span = roundUp(bytes, kHugePage);
    void* raw = ::mmap(nullptr, span + kHugePage, PROT_READ | PROT_WRITE,
                       MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw != MAP_FAILED) {
      auto* start = static_cast<char*>(raw);
      auto* aligned =
          reinterpret_cast<char*>(roundUp(reinterpret_cast<uintptr_t>(start), kHugePage));
      if (aligned > start) ::munmap(start, static_cast<size_t>(aligned - start));
      const size_t tail = static_cast<size_t>(start + span + kHugePage - (aligned + span));
      if (tail) ::munmap(aligned + span, tail);
      // Advice only: without huge pages the range is ordinary zeroed memory. A last huge page
      // the block fills by less than kHugePagesFrom stays in small pages: a block of 2 MiB and
      // 8 bytes would otherwise zero (and hold) a second 2 MiB for its last 8.
      const size_t last = bytes % kHugePage;
      const size_t advised = last != 0 && last < kHugePagesFrom ? span - kHugePage : span;
      if (advised > 0) (void)::madvise(aligned, advised, MADV_HUGEPAGE);
      mapping_ = data_ = aligned;
      mapped_ = span;
      return;
    }
  }
  data_ = std::calloc(bytes, 1);
  if (!data_) throw std::bad_alloc();
}

WorkingMemory::WorkingMemory(WorkingMemory&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      mapping_(std::exchange(other.mapping_, nullptr)),
      mapped_(std::exchange(other.mapped_, 0)) {}

WorkingMemory& WorkingMemory::operator=(WorkingMemory&& other) noexcept {
  if (this != &other) {
    release();
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    mapping_ = std::exchange(other.mapping_, nullptr);
    mapped_ = std::exchange(other.mapped_, 0);
  }
  return *this;
}

WorkingMemory::~WorkingMemory() {
  release();
}

void WorkingMemory::release() {
  if (mapping_)
    ::munmap(mapping_, mapped_);
  else
    std::free(data_);
  data_ = mapping_ = nullptr;
  size_ = mapped_ = 0;
}

}  // namespace povcodec
