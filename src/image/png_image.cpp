#include "png_image.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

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
                      const std::vector<uint8_t>& rgb, const OutputRules& rules) {
  if (width <= 0 || height <= 0) return fail(path, "empty image");
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    return fail(path, "pixel buffer has the wrong size");

  auto out = OutputFile::create(path, rules);
  if (!out) return povcodec::unexpected(out.error());
  // libpng writes through stdio: a stream on a copy of the output's descriptor, closed (and
  // its errors seen) before the output is committed.
  const int fd = ::dup(out->fd());
  std::FILE* file = fd >= 0 ? ::fdopen(fd, "wb") : nullptr;
  if (!file) {
    if (fd >= 0) ::close(fd);
    return fail(path, "cannot write PNG: " + std::string(std::strerror(errno)));
  }
  PngFault fault;
  const bool written = writeRows(file, width, height, rgb.data(), fault);
  const bool flushed = std::fflush(file) == 0;
  const std::string why = flushed ? "" : std::strerror(errno);
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed)
    return fail(path, std::string("cannot write PNG: ") + (!written   ? fault.message
                                                           : !flushed ? why.c_str()
                                                                      : "close failed"));
  return out->commit();
}

}  // namespace povcodec
