// libFuzzer target for the map reader and the trailer parser: any byte string, read both as a
// seekable file and as a pipe, must give records or a one-line error, never a crash, a hang,
// undefined behaviour or an allocation in proportion to a count.
// Run longer than CTest does with: build-asan/tests/map_reader_fuzz -max_total_time=600 DIR
#include <cstdint>
#include <cstdio>
#include <vector>

#include "povcodec/format/kd_tree_check.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/trailer.h"

namespace {

void readAll(const uint8_t* data, size_t size, bool seekable) {
  std::FILE* f = fmemopen(const_cast<uint8_t*>(data), size, "rb");
  if (!f) return;  // fmemopen refuses size 0 on some libcs
  using namespace povcodec;
  auto reader = MapReader::open(f, "fuzz", seekable ? std::optional<uint64_t>(size) : std::nullopt);
  if (reader) {
    std::vector<PhotonRecord> buf(5);
    std::optional<KdTreeCheck> kd;
    for (;;) {
      auto chunk = reader->next(buf);
      if (!chunk || chunk->count == 0) break;
      if (chunk->first == 0)
        kd.emplace(chunk->section == Section::surface ? reader->layout().surfaceCount
                                                      : *reader->layout().mediaCount);
      for (size_t i = 0; i < chunk->count; ++i) {
        float loc[3];
        photonLocation(buf[i], reader->layout().endian, loc);
        kd->add(loc, buf[i].info);
        (void)readDirectionCode(reader->layout().scheme, buf[i]);
      }
    }
    if (kd) (void)kd->finish();
  } else {
    (void)reader.error().describe();
  }
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  readAll(data, size, true);
  readAll(data, size, false);
  (void)povcodec::parseTrailer(data, size, "fuzz", 0);
  return 0;
}
