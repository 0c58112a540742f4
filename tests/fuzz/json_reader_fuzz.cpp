// libFuzzer target for the CLI's JSON input readers (src/cli: readTruthFile, readReceiverFile):
// any byte string, read as a truth file and as a receiver file, must give a model or a one-line
// error, never a crash, an escaping exception, undefined behaviour or a receiver whose pixels
// are not finite. The bytes are handed over as a file in memory (memfd_create), read through its
// path as the commands read theirs.
// Run longer than CTest does with: build-asan/tests/json_reader_fuzz -max_total_time=600 DIR
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "memory_file.h"
#include "receiver_file.h"
#include "truth_file.h"

namespace {

bool finite(povcodec::Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace povcodec;
  const std::string path = povcodec::fuzz::asFile(data, size);

  if (auto truth = cli::readTruthFile(path); truth) {
    // A model of finite numbers gives each photon a unit direction or a reason.
    for (const Vec3 p : {Vec3{0, 0, 0}, Vec3{1e30, -1e30, 3}, Vec3{-2.5, 0.5, 1}})
      if (auto d = trueDirection(*truth, p); d && !finite(*d)) std::abort();
  } else {
    (void)truth.error().describe();
  }

  if (auto receiver = cli::readReceiverFile(path); receiver) {
    // What the receiver bounds promise (receiver.h): every pixel's point and normal finite.
    const ReceiverFrame f = receiverFrame(*receiver);
    for (int i : {0, 7, 199})
      for (int j : {0, 5, 199}) {
        const double s = pixelS(f, i, 200), t = pixelT(f, j, 200);
        if (!finite(receiverPoint(f, s, t)) || !finite(layerNormal(f, s, t))) std::abort();
      }
  } else {
    (void)receiver.error().describe();
  }
  return 0;
}
