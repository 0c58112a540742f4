#include "povcodec/format/photon_map.h"

namespace povcodec {

std::string_view sectionName(Section s) {
  return s == Section::surface ? "surface" : "media";
}

std::string_view endianName(Endian e) {
  return e == Endian::little ? "little" : "big";
}

}  // namespace povcodec
