// Code-space utilisation of the map schemes: which of the 16-bit codes a scheme's encoder can
// produce at all.
//  - legacy (legacy.h): 127 theta rows (-63..63) x 253 phi codes (-126..126) = 32131 codes
//    POV-Ray writes, 49.0% of the space (+-127 only exactly on the -X seam, -128 never).
//  - FS264 (fs264.h) and tuned16 (tuned16.h): every one of the 65536 codes is a direction.
#pragma once

#include <cstdint>

#include "povcodec/format/photon_map.h"

namespace povcodec {

inline constexpr uint64_t kCodeSpace = 65536;

// Codes a scheme defines (that its encoder can produce) and which codes those are.
uint64_t codesDefined(DirectionScheme s);
bool isDefinedCode(DirectionScheme s, uint16_t code);

}  // namespace povcodec
