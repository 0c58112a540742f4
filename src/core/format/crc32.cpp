#include "povcodec/format/crc32.h"

#include <isa-l/crc.h>
#include <zlib.h>

namespace povcodec {

uint32_t crc32Update(uint32_t crc, const void* data, uint64_t size) {
  // ISA-L's reflected CRC-32 is zlib's (same polynomial, same pre- and post-inversion, so a
  // running value chains the same way); it picks its PCLMUL/AVX-512 code at run time. zlib's
  // table code was a quarter of convert's CPU time on a 200 MB map.
  return crc32_gzip_refl(crc, static_cast<const unsigned char*>(data), size);
}

uint32_t crc32Combine(uint32_t crcA, uint32_t crcB, uint64_t bytesB) {
  return static_cast<uint32_t>(::crc32_combine(crcA, crcB, static_cast<z_off_t>(bytesB)));
}

}  // namespace povcodec
