// The PNG encoder of image_codecs.h: 8-bit RGB through libpng, into memory.
#include "png_image.h"

#include <png.h>

#include <cstdio>

#include "image_codecs.h"

namespace povcodec {

namespace {

// libpng reports errors through a callback that must not return: it longjmps back to
// writeRows' setjmp, carrying the message here.
struct PngFault {
  char message[256] = "";
};

void onError(png_structp png, png_const_charp message) {
  auto* fault = static_cast<PngFault*>(png_get_error_ptr(png));
  std::snprintf(fault->message, sizeof fault->message, "%s", message);
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

void append(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void flush(png_structp) {}

// The libpng part alone: no C++ objects with destructors live across its setjmp (the string
// it appends to is the caller's).
bool writeRows(std::string& bytes, int width, int height, const uint8_t* rgb, PngFault& fault) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &fault, onError, onWarning);
  if (!png) {
    std::snprintf(fault.message, sizeof fault.message, "cannot start libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    if (!fault.message[0]) std::snprintf(fault.message, sizeof fault.message, "libpng failed");
    return false;
  }
  png_set_write_fn(png, &bytes, append, flush);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb + static_cast<size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool encodePng(int width, int height, const uint8_t* rgb, std::string& bytes, std::string& error) {
  PngFault fault;
  bytes.clear();
  if (writeRows(bytes, width, height, rgb, fault)) return true;
  error = fault.message;
  return false;
}

}  // namespace povcodec
