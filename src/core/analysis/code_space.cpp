#include "povcodec/analysis/code_space.h"

#include "povcodec/codecs/legacy.h"

namespace povcodec {

uint64_t codesDefined(DirectionScheme s) {
  return s == DirectionScheme::legacy ? kLegacyCodesDefined : kCodeSpace;
}

bool isDefinedCode(DirectionScheme s, uint16_t code) {
  if (s != DirectionScheme::legacy) return true;
  const LegacyAngles a = legacyAngles(code);
  return a.theta >= -63 && a.theta <= 63 && a.phi >= -126 && a.phi <= 126;
}

}  // namespace povcodec
