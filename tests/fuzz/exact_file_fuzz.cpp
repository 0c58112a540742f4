// libFuzzer target for the exact-direction file reader (readExactFile, format/exact_file.h): any
// byte string must give the file's directions or a one-line error, never a crash, undefined
// behaviour or an allocation the file's size does not back. The bytes are handed over as a file
// in memory (memfd_create: a regular file, as the reader requires), read through its path.
// Run longer than CTest does with: build-asan/tests/exact_file_fuzz -max_total_time=600 DIR
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "povcodec/format/exact_file.h"

namespace {

int memoryFile() {
  static const int fd = [] {
    const int f = ::memfd_create("exact-fuzz", MFD_CLOEXEC);
    if (f < 0) std::abort();
    return f;
  }();
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int fd = memoryFile();
  if (::ftruncate(fd, 0) != 0) std::abort();
  for (size_t done = 0; done < size;) {
    const ssize_t k = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    if (k <= 0) std::abort();
    done += static_cast<size_t>(k);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  auto exact = povcodec::readExactFile(path);
  if (exact) {
    // What the reader promises: counts that the directions fill, every one a finite unit vector.
    if (exact->directions.size() != uint64_t{exact->surfaceCount} + exact->mediaCount) std::abort();
    for (const povcodec::Vec3& d : exact->directions)
      if (!(std::abs(dot(d, d) - 1) <= povcodec::kExactUnitTolerance)) std::abort();
  } else {
    (void)exact.error().describe();
  }
  return 0;
}
