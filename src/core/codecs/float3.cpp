#include "povcodec/codecs/float3.h"

namespace povcodec {

std::string Float3Reference::summary() const {
  return "three floats x, y, z (96 bits): the reference, outside the 32-bit codec registry";
}

ErrorBound Float3Reference::maxError() const {
  const double e = std::ldexp(1.0, -24);
  return {std::asin(e / (1 - e)) * kDegPerRad, false,
          "float rounding of each component, at most 2^-24 of the length (an upper bound)"};
}

}  // namespace povcodec
