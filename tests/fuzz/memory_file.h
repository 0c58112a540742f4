#pragma once
// The fuzz targets' input as a file: the readers under test take paths, so each input is written
// into one memfd (made once, rewritten per input) and read back through /proc/self/fd/N.

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace povcodec::fuzz {

// The path of a file holding exactly data[0, size); aborts when the memfd cannot be written.
inline std::string asFile(const uint8_t* data, size_t size) {
  static const int fd = [] {
    const int f = ::memfd_create("povcodec-fuzz", MFD_CLOEXEC);
    if (f < 0) std::abort();
    return f;
  }();
  if (::ftruncate(fd, 0) != 0) std::abort();
  for (size_t done = 0; done < size;) {
    const ssize_t k = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    if (k <= 0) std::abort();
    done += static_cast<size_t>(k);
  }
  return "/proc/self/fd/" + std::to_string(fd);
}

}  // namespace povcodec::fuzz
