#include "povcodec/photon_map.h"

#include <cmath>

namespace povcodec {

std::string_view sectionName(Section s) {
  return s == Section::surface ? "surface" : "media";
}

std::string_view schemeName(DirectionScheme s) {
  switch (s) {
    case DirectionScheme::legacy:
      return "legacy";
    case DirectionScheme::fs264:
      return "fs264";
    case DirectionScheme::tuned16:
      return "tuned16";
  }
  return "unknown";
}

bool parseScheme(std::string_view name, DirectionScheme* out) {
  for (DirectionScheme s :
       {DirectionScheme::legacy, DirectionScheme::fs264, DirectionScheme::tuned16})
    if (schemeName(s) == name) {
      *out = s;
      return true;
    }
  return false;
}

std::string_view endianName(Endian e) {
  return e == Endian::little ? "little" : "big";
}

uint16_t readDirectionCode(DirectionScheme s, const PhotonRecord& r) {
  if (s == DirectionScheme::legacy)
    return static_cast<uint16_t>((r.direction[0] << 8) | r.direction[1]);
  return static_cast<uint16_t>(r.direction[1] | (r.direction[2] << 8));
}

void writeDirectionCode(DirectionScheme s, uint16_t code, PhotonRecord& r) {
  if (s == DirectionScheme::legacy) {
    r.direction[0] = static_cast<uint8_t>(code >> 8);  // theta
    r.direction[1] = static_cast<uint8_t>(code);       // phi
    r.direction[2] = 0;  // POV-Ray's uninitialised padding; zero so output is reproducible
  } else {
    r.direction[0] = 0;
    r.direction[1] = static_cast<uint8_t>(code);
    r.direction[2] = static_cast<uint8_t>(code >> 8);
  }
}

double rgbeChannel(uint8_t mantissa, uint8_t exponent) {
  if (exponent == 0) return 0;
  return std::ldexp(static_cast<double>(mantissa), static_cast<int>(exponent) - 258);
}

}  // namespace povcodec
