// imageCodecs() for programs that link the encoders in (the tests, tools/image_diff).
#include "image_codecs.h"

namespace povcodec {

Result<const ImageCodecs*> imageCodecs() {
  return povcodec_image_codecs();
}

}  // namespace povcodec
