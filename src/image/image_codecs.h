// The image layer's encoders behind one table of plain functions: OpenEXR (exr_image.cpp), libpng
// (png_image.cpp) and Cairo (preview.cpp) turn pixels into bytes and touch no file. The povcodec
// executable loads them from a module (povcodec-image.so, image_codecs_loaded.cpp) only when a
// command writes an image: linked in, their 20-odd shared libraries (Cairo's X11, xcb, freetype
// and pixman chain, OpenEXR's) were relocated at every start, about 5 ms of each `info` or
// `convert` on a 2-core VM. Tests and tools link them in (image_codecs_linked.cpp). Writing the
// bytes to a file is image_files.cpp's, by the output rules of the core library.
#pragma once

#include <cstdint>
#include <string>

#include "exr_image.h"
#include "povcodec/error.h"
#include "preview.h"

namespace povcodec {

// Bumped whenever the table or a type it passes changes: a module of another build is refused.
inline constexpr uint32_t kImageCodecsAbi = 2;

// Each entry returns false with the reason in `error` and throws nothing (image_codecs.cpp wraps
// the encoders, their libraries' exceptions and a bad_alloc included): the executable runs on
// its own copy of the C++ runtime (linked in, src/cli/CMakeLists.txt) and the module on the
// shared one that OpenEXR needs, so only data crosses the table, never an exception. The
// strings and vectors it fills allocate by malloc on both sides.
struct ImageCodecs {
  uint32_t abi = kImageCodecsAbi;
  // The whole file's bytes in `bytes`.
  bool (*encodeExr)(const ExrImage& image, std::string& bytes, std::string& error);
  bool (*encodePng)(int width, int height, const uint8_t* rgb, std::string& bytes,
                    std::string& error);
  bool (*drawPreview)(const IrradianceImage& image, PreviewImage& out, std::string& error);
};

// The module's one exported symbol (image_codecs.cpp).
extern "C" const ImageCodecs* povcodec_image_codecs();

// The table this program uses; an error when the module cannot be loaded.
Result<const ImageCodecs*> imageCodecs();

// The encoders themselves, for the table.
bool encodeExr(const ExrImage& image, std::string& bytes, std::string& error);
bool encodePng(int width, int height, const uint8_t* rgb, std::string& bytes, std::string& error);
PreviewImage drawPreview(const IrradianceImage& image);

}  // namespace povcodec
