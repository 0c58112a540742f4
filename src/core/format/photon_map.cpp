#include "povcodec/format/photon_map.h"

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
    case DirectionScheme::oct24:
      return "oct24";
  }
  return "unknown";
}

bool parseScheme(std::string_view name, DirectionScheme* out) {
  for (DirectionScheme s : {DirectionScheme::legacy, DirectionScheme::fs264,
                            DirectionScheme::tuned16, DirectionScheme::oct24})
    if (schemeName(s) == name) {
      *out = s;
      return true;
    }
  return false;
}

std::string_view endianName(Endian e) {
  return e == Endian::little ? "little" : "big";
}

}  // namespace povcodec
