// Zeroed memory for a command's big, short-lived working arrays (chunk buffers, translation
// tables, code histograms, decode tables), backed by 2 MiB transparent huge pages where the
// kernel offers them (madvise(MADV_HUGEPAGE); Linux's default THP mode, "madvise", gives them only
// to memory that asks). Why: every first touch of a 4 KiB page is a page fault, dear on a virtual
// machine, and one huge page is one fault in place of 512. Blocks below kHugePagesFrom come from
// calloc, as does everything when the kernel has no huge pages (the memory is then the same, only
// slower to fault in). Resident memory grows by at most one huge page a block over what the
// block holds.
#pragma once

#include <cstddef>
#include <span>

namespace povcodec {

class WorkingMemory {
 public:
  static constexpr size_t kHugePagesFrom = 256u << 10;

  WorkingMemory() = default;
  explicit WorkingMemory(size_t bytes);  // zeroed; throws std::bad_alloc
  WorkingMemory(WorkingMemory&& other) noexcept;
  WorkingMemory& operator=(WorkingMemory&& other) noexcept;
  WorkingMemory(const WorkingMemory&) = delete;
  WorkingMemory& operator=(const WorkingMemory&) = delete;
  ~WorkingMemory();

  void* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  void release();
  void* data_ = nullptr;
  size_t size_ = 0;
  void* mapping_ = nullptr;  // the mmap'ed range, when not from calloc
  size_t mapped_ = 0;
};

// n zeroed values of a trivial type T in working memory.
template <class T>
class WorkingArray {
 public:
  WorkingArray() = default;
  explicit WorkingArray(size_t n) : memory_(n * sizeof(T)), size_(n) {}
  T* data() const { return static_cast<T*>(memory_.data()); }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](size_t i) const { return data()[i]; }
  std::span<T> span() const { return {data(), size_}; }
  T* begin() const { return data(); }
  T* end() const { return data() + size_; }

 private:
  WorkingMemory memory_;
  size_t size_ = 0;
};

}  // namespace povcodec
