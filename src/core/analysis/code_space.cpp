#include "povcodec/analysis/code_space.h"

#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/octahedral.h"

namespace povcodec {

uint64_t codesDefined(DirectionScheme s) {
  if (s == DirectionScheme::oct24) return kOct24CodeCount;
  return s == DirectionScheme::legacy ? kLegacyCodesDefined : kCodeSpace;
}

bool isDefinedCode(DirectionScheme s, uint32_t code) {
  if (s == DirectionScheme::oct24) return code < kOct24CodeCount;
  if (s != DirectionScheme::legacy) return code < kCodeSpace;
  if (code >= kCodeSpace) return false;
  const LegacyAngles a = legacyAngles(static_cast<uint16_t>(code));
  return a.theta >= -63 && a.theta <= 63 && a.phi >= -126 && a.phi <= 126;
}

}  // namespace povcodec
