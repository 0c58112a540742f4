// Code-space utilisation of the map schemes: which of a scheme's codes (16 bits, 24 for oct24)
// its encoder can produce at all.
//  - legacy (legacy.h): 127 theta rows (-63..63) x 253 phi codes (-126..126) = 32131 codes
//    POV-Ray writes, 49.0% of the space (+-127 only exactly on the -X seam, -128 never).
//  - FS264 (fs264.h) and tuned16 (tuned16.h): every one of the 65536 codes is a direction.
//  - oct24 (octahedral.h): 4095^2 = 16769025 of the 2^24 codes, 99.95%; the 8191 above decode
//    as +X, like invalid input.
#pragma once

#include <cstdint>

#include "povcodec/format/photon_map.h"

namespace povcodec {

// The 16-bit code space of legacy, fs264 and tuned16.
inline constexpr uint64_t kCodeSpace = 65536;

// 2^schemeCodeBits(s): 65536, or 16777216 for oct24.
inline uint64_t codeSpaceSize(DirectionScheme s) {
  return uint64_t{1} << schemeCodeBits(s);
}

// Codes a scheme defines (that its encoder can produce) and which codes those are.
uint64_t codesDefined(DirectionScheme s);
bool isDefinedCode(DirectionScheme s, uint32_t code);

}  // namespace povcodec
