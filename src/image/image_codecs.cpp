// The table of image_codecs.h: the symbol the executable looks up in povcodec-image.so.
#include "image_codecs.h"

#include <exception>
#include <new>

namespace povcodec {
namespace {

// The encoders behind a wall no exception passes (image_codecs.h says why).
template <class F>
bool guarded(std::string& error, F f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    error = "out of memory";  // short enough to allocate nothing
  } catch (const std::exception& e) {
    try {
      error = e.what();
    } catch (...) {
      error = "out of memory";
    }
  } catch (...) {
    error = "unknown error";
  }
  return false;
}

bool exr(const ExrImage& image, std::string& bytes, std::string& error) {
  return guarded(error, [&] { return encodeExr(image, bytes, error); });
}

bool png(int width, int height, const uint8_t* rgb, std::string& bytes, std::string& error) {
  return guarded(error, [&] { return encodePng(width, height, rgb, bytes, error); });
}

bool preview(const IrradianceImage& image, PreviewImage& out, std::string& error) {
  return guarded(error, [&] {
    out = drawPreview(image);
    return true;
  });
}

}  // namespace
}  // namespace povcodec

extern "C" __attribute__((visibility("default"))) const povcodec::ImageCodecs*
povcodec_image_codecs() {
  static const povcodec::ImageCodecs table{povcodec::kImageCodecsAbi, povcodec::exr, povcodec::png,
                                           povcodec::preview};
  return &table;
}
