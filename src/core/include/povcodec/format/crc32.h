// The one CRC-32 of povcodec's files: zlib's (the ISO-HDLC CRC-32: polynomial 0x04C11DB7
// reflected, initial value and final XOR 0xffffffff; "123456789" gives 0xcbf43926). The map body,
// the trailer and its table checksums (docs/format.md), the exact-direction file and the C
// interface's povcodec_crc32 all use it. Every value it covers is hashed as bytes, each
// multi-byte integer little-endian, so a checksum does not depend on the host's byte
// order.
#pragma once

#include <cstdint>

namespace povcodec {

// CRC-32 of `size` bytes, continued from `crc` (start with 0): crc32Update(crc32Update(0, a), b)
// is the CRC of a then b. Intel ISA-L's crc32_gzip_refl (the same values as zlib's crc32,
// tests/unit/crc_test.cpp), which folds with carry-less multiplies where the CPU has them.
uint32_t crc32Update(uint32_t crc, const void* data, uint64_t size);

// The CRC-32 of A then B from crcA, crcB and B's length (zlib's crc32_combine): parts of a file
// checksummed apart chain in file order.
uint32_t crc32Combine(uint32_t crcA, uint32_t crcB, uint64_t bytesB);

}  // namespace povcodec
