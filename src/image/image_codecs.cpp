// The table of image_codecs.h: the symbol the executable looks up in povcodec-image.so.
#include "image_codecs.h"

extern "C" __attribute__((visibility("default"))) const povcodec::ImageCodecs*
povcodec_image_codecs() {
  static const povcodec::ImageCodecs table{povcodec::kImageCodecsAbi, povcodec::encodeExr,
                                           povcodec::encodePng, povcodec::drawPreview};
  return &table;
}
