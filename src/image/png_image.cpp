#include "png_image.h"

#include <png.h>
#include <unistd.h>

#include <csetjmp>
#include <cstdio>
#include <filesystem>

namespace povcodec {

namespace {

// libpng reports errors through a callback that must not return: it longjmps back to
// writePng's setjmp, carrying the message here.
struct PngFault {
  char message[256] = "";
};

void onError(png_structp png, png_const_charp message) {
  auto* fault = static_cast<PngFault*>(png_get_error_ptr(png));
  std::snprintf(fault->message, sizeof fault->message, "%s", message);
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

// The libpng part alone: no C++ objects with destructors live across its setjmp.
bool writeRows(std::FILE* file, int width, int height, const uint8_t* rgb, PngFault& fault) {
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
  png_init_io(png, file);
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

Result<void> writePng(const std::string& path, int width, int height,
                      const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0) return fail(path, "empty image");
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    return fail(path, "pixel buffer has the wrong size");

  const std::filesystem::path target(path);
  const std::string tmp =
      (target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path()) /
      ("." + target.filename().string() + ".tmp-" + std::to_string(getpid()));
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file) return fail(path, "cannot create PNG");
  PngFault fault;
  const bool written = writeRows(file, width, height, rgb.data(), fault);
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    return fail(path,
                std::string("cannot write PNG: ") + (written ? "close failed" : fault.message));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return fail(path, "cannot rename temporary PNG into place: " + ec.message());
  }
  return {};
}

}  // namespace povcodec
