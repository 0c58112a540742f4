// libFuzzer target for the exact-direction file reader (readExactFile, format/exact_file.h): any
// byte string must give the file's directions or a one-line error, never a crash, undefined
// behaviour or an allocation the file's size does not back. The bytes are handed over as a file
// in memory (memfd_create: a regular file, as the reader requires), read through its path.
// Run longer than CTest does with: build-asan/tests/exact_file_fuzz -max_total_time=600 DIR
#include <cstdint>
#include <cstdlib>
#include <string>

#include "memory_file.h"
#include "povcodec/format/exact_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = povcodec::fuzz::asFile(data, size);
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
