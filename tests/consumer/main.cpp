// What a renderer's photon code needs: encode a direction to 16 bits, decode it back.
#include <cmath>
#include <cstdio>

#include "povcodec/c_api.h"
#include "povcodec/codecs/fs264.h"

int main() {
  const povcodec::Vec3 d = povcodec::normalized({0.3, -0.8, 0.52});
  const uint16_t code = povcodec::fs264Encode(d);
  const povcodec::Vec3 back = povcodec::fs264Decode(code);
  const double deg = povcodec::angleDeg(d, back);
  std::printf("code %u error %.4f deg\n", static_cast<unsigned>(code), deg);
  if (povcodec_abi_version() != POVCODEC_ABI_VERSION) return 1;  // header and library agree
  if (povcodec_encode(-1, d.x, d.y, d.z) != POVCODEC_NO_CODE) return 1;
  return deg < 0.57 ? 0 : 1;  // FS264's worst case is below 0.57 degrees
}
