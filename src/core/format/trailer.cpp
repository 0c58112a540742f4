#include "povcodec/format/trailer.h"

#include <cstring>

namespace povcodec {

namespace {

constexpr char kMagic[8] = {'P', 'V', 'C', 'O', 'D', 'E', 'C', '\0'};

void putLe32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t getLe32(const uint8_t* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

}  // namespace

uint32_t schemeTableChecksum(DirectionScheme s) {
  return schemeInfo(s).tableChecksum;
}

std::array<uint8_t, kTrailerBytes> serializeTrailer(const Trailer& t) {
  std::array<uint8_t, kTrailerBytes> b{};
  std::memcpy(b.data(), kMagic, 8);
  putLe32(&b[8], t.version);
  putLe32(&b[12], static_cast<uint32_t>(t.scheme));
  putLe32(&b[16], t.tableChecksum);
  putLe32(&b[20], t.bodyCrc);
  putLe32(&b[24], t.endian == Endian::big ? 1 : 0);
  putLe32(&b[28], crc32Update(0, b.data(), 28));
  return b;
}

bool looksLikeTrailer(const uint8_t* bytes, uint64_t size) {
  return size >= 8 && std::memcmp(bytes, kMagic, 8) == 0;
}

Result<Trailer> parseTrailer(const uint8_t* b, uint64_t size, const std::string& path,
                             uint64_t offset) {
  if (size != kTrailerBytes || !looksLikeTrailer(b, size))
    return failAt(
        path, offset,
        std::to_string(size) + " bytes after the media section are not a povcodec trailer");
  if (getLe32(&b[28]) != crc32Update(0, b, 28))
    return failAt(path, offset + 28, "trailer CRC mismatch (trailer damaged)");
  Trailer t;
  t.version = getLe32(&b[8]);
  if (t.version != kTrailerVersion)
    return failAt(path, offset + 8,
                  "unknown trailer version " + std::to_string(t.version) + " (this build reads " +
                      std::to_string(kTrailerVersion) + ")");
  const uint32_t scheme = getLe32(&b[12]);
  if (!findScheme(scheme))
    return failAt(path, offset + 12, "unknown direction scheme id " + std::to_string(scheme));
  t.scheme = static_cast<DirectionScheme>(scheme);
  t.tableChecksum = getLe32(&b[16]);
  if (t.tableChecksum != schemeTableChecksum(t.scheme))
    return failAt(path, offset + 16,
                  "table checksum does not match this build's " +
                      std::string(schemeName(t.scheme)) + " table");
  t.bodyCrc = getLe32(&b[20]);
  const uint32_t endian = getLe32(&b[24]);
  if (endian > 1)
    return failAt(path, offset + 24, "bad byte-order field " + std::to_string(endian));
  t.endian = endian ? Endian::big : Endian::little;
  return t;
}

}  // namespace povcodec
