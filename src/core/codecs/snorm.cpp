#include "povcodec/codecs/snorm.h"

namespace povcodec {

std::string SnormCodec::summary() const {
  return "three signed bytes x, y, z, renormalised on decode (FS264 discussion; Cigolle et al., "
         "JCGT 2014)";
}

ErrorBound SnormCodec::maxError() const {
  return {std::asin(std::sqrt(3.0) / 254) * kDegPerRad, false,
          "half the rounding cube's diagonal at radius 127 (an upper bound)"};
}

}  // namespace povcodec
