// image_diff: compares linear OpenEXR renders (POV-Ray's +FE output) for tools/render_impact.sh.
//
//   image_diff EXACT OFF IMAGE...   one line per IMAGE (tab-separated, after a header line):
//                                   lit pixels, RMSE and max |IMAGE - EXACT| relative to EXACT's
//                                   mean over the lit pixels, and visible pixels
//   image_diff --bias EXACT OFF IMAGE...
//                                   one line per IMAGE (after a header line): the photons'
//                                   light it gains (> 0) or loses (< 0) on the lit pixels, as
//                                   a share of theirs in EXACT: sum(IMAGE - EXACT) / sum(EXACT -
//                                   OFF) over R, G, B (-1: every photon's light gone)
//   image_diff --same A B           exit 0 when A and B have identical pixels, else print the
//                                   largest difference and exit 1
//   image_diff --png OUT.png EXACT IMAGE...
//                                   a side-by-side PNG: top row EXACT then each IMAGE (clamped
//                                   to [0, 1], display gamma 2.2); bottom row black under EXACT,
//                                   then each IMAGE's error (mean over R, G, B of IMAGE - EXACT):
//                                   orange brighter, blue darker, one scale for every panel
//                                   (white = the largest |error| of them all, gamma 2.2 so that
//                                   small errors show); prints that scale (0: no pixel differs),
//                                   which tools/impact_picture.py labels
//
// Lit: a pixel where the photons add light, max over R, G, B of (EXACT - OFF) > kLitThreshold,
// OFF being the same scene rendered with photons off (the renders are deterministic with +WT1,
// so outside the photons' reach EXACT and OFF are the same numbers). RMSE is over the lit
// pixels' R, G and B; the max is over the same values. Visible: a pixel (of the whole image)
// where any channel differs by 2 or more of 255 levels after clamping to [0, 1] and the display
// gamma 2.2 (level = round(255 v^(1/2.2))).
//
// Exit codes: 0 ok, 1 --same found a difference, 2 usage, 3 an unreadable image or sizes that
// differ.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "png_image.h"

namespace {

constexpr double kLitThreshold = 1e-6;  // above float dust, below anything a display shows
constexpr int kVisibleLevels = 2;
constexpr double kDisplayGamma = 2.2;

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // 3 per pixel, row by row
};

// R, G and B as 32-bit floats whatever the file stores (half or float); a missing channel is 0.
Image readExr(const std::string& path) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i window = file.header().dataWindow();
  Image image;
  image.width = window.max.x - window.min.x + 1;
  image.height = window.max.y - window.min.y + 1;
  image.rgb.assign(3 * static_cast<size_t>(image.width) * image.height, 0.0f);
  Imf::FrameBuffer frame;
  const char* names[3] = {"R", "G", "B"};
  const size_t xStride = 3 * sizeof(float), yStride = xStride * image.width;
  char* base = reinterpret_cast<char*>(image.rgb.data()) -
               (window.min.x * xStride + static_cast<ptrdiff_t>(window.min.y) * yStride);
  for (int c = 0; c < 3; ++c)
    frame.insert(names[c],
                 Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride, 1, 1, 0.0));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  return image;
}

int level(float v) {
  const double clamped = std::clamp(static_cast<double>(v), 0.0, 1.0);
  return static_cast<int>(std::lround(255.0 * std::pow(clamped, 1.0 / kDisplayGamma)));
}

bool sameSize(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height;
}

// The --png picture; returns the exit code.
int writeStrip(const std::string& out, const std::vector<std::string>& paths) {
  std::vector<Image> images;
  for (const std::string& path : paths) images.push_back(readExr(path));
  const Image& exact = images[0];
  for (size_t i = 1; i < images.size(); ++i)
    if (!sameSize(images[i], exact)) {
      std::fprintf(stderr, "image_diff: %s and %s differ in size\n", paths[i].c_str(),
                   paths[0].c_str());
      return 3;
    }
  const int w = exact.width, h = exact.height, n = static_cast<int>(images.size());
  const size_t pixels = static_cast<size_t>(w) * h;
  auto error = [&](const Image& image, size_t p) {
    double d = 0;
    for (int c = 0; c < 3; ++c) d += double(image.rgb[3 * p + c]) - exact.rgb[3 * p + c];
    return d / 3;
  };
  double scale = 0;
  for (int i = 1; i < n; ++i)
    for (size_t p = 0; p < pixels; ++p) scale = std::max(scale, std::fabs(error(images[i], p)));
  const double largest = scale;  // 0: every error panel is black (no pixel differs)
  if (scale == 0) scale = 1;
  const int width = w * n, height = 2 * h;
  std::vector<uint8_t> rgb(3 * static_cast<size_t>(width) * height, 0);
  for (int i = 0; i < n; ++i)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t p = static_cast<size_t>(y) * w + x;
        uint8_t* top = &rgb[3 * (static_cast<size_t>(y) * width + i * w + x)];
        for (int c = 0; c < 3; ++c) top[c] = static_cast<uint8_t>(level(images[i].rgb[3 * p + c]));
        if (i == 0) continue;
        const double e = error(images[i], p);
        const double t = std::pow(std::min(1.0, std::fabs(e) / scale), 1.0 / kDisplayGamma);
        // orange (255, 150, 0) brighter, blue (60, 140, 255) darker, scaled by t
        const double bright[3] = {255, 150, 0}, dark[3] = {60, 140, 255};
        uint8_t* bottom = &rgb[3 * (static_cast<size_t>(y + h) * width + i * w + x)];
        for (int c = 0; c < 3; ++c)
          bottom[c] = static_cast<uint8_t>(std::lround(t * (e > 0 ? bright[c] : dark[c])));
      }
  auto written = povcodec::writePng(out, width, height, rgb);
  if (!written) {
    std::fprintf(stderr, "image_diff: %s\n", written.error().describe().c_str());
    return 3;
  }
  std::printf("%s: error scale (white) %.6g\n", out.c_str(), largest);
  return 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: image_diff EXACT.exr OFF.exr IMAGE.exr...\n"
               "       image_diff --bias EXACT.exr OFF.exr IMAGE.exr...\n"
               "       image_diff --same A.exr B.exr\n"
               "       image_diff --png OUT.png EXACT.exr IMAGE.exr...\n");
  return 2;
}

int run(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--same") {
    const Image a = readExr(argv[2]), b = readExr(argv[3]);
    if (!sameSize(a, b)) {
      std::fprintf(stderr, "image_diff: %s and %s differ in size\n", argv[2], argv[3]);
      return 3;
    }
    double largest = 0;
    size_t differing = 0;
    for (size_t i = 0; i < a.rgb.size(); i += 3) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::fabs(double(a.rgb[i + c]) - b.rgb[i + c]));
      if (d > 0) ++differing;
      largest = std::max(largest, d);
    }
    if (differing == 0) return 0;
    std::printf("%zu pixels differ, largest difference %.6g\n", differing, largest);
    return 1;
  }
  if (argc >= 5 && std::string(argv[1]) == "--png")
    return writeStrip(argv[2], std::vector<std::string>(argv + 3, argv + argc));
  const bool bias = argc >= 5 && std::string(argv[1]) == "--bias";
  if (bias) ++argv, --argc;
  if (argc < 4 || std::string(argv[1]).starts_with("-")) return usage();
  const Image exact = readExr(argv[1]), off = readExr(argv[2]);
  if (!sameSize(exact, off)) {
    std::fprintf(stderr, "image_diff: %s and %s differ in size\n", argv[1], argv[2]);
    return 3;
  }
  const size_t pixels = exact.rgb.size() / 3;
  std::vector<bool> lit(pixels);
  size_t litCount = 0;
  double litSum = 0;
  for (size_t p = 0; p < pixels; ++p) {
    double photons = 0;
    for (int c = 0; c < 3; ++c)
      photons = std::max(photons, double(exact.rgb[3 * p + c]) - off.rgb[3 * p + c]);
    if (photons > kLitThreshold) {
      lit[p] = true;
      ++litCount;
      for (int c = 0; c < 3; ++c) litSum += exact.rgb[3 * p + c];
    }
  }
  const double litMean = litCount ? litSum / (3.0 * litCount) : 0.0;
  if (bias) {
    double photonLight = 0;
    for (size_t p = 0; p < pixels; ++p)
      if (lit[p])
        for (int c = 0; c < 3; ++c)
          photonLight += double(exact.rgb[3 * p + c]) - off.rgb[3 * p + c];
    std::printf("image\tlit\tphoton_light_change\n");
    for (int i = 3; i < argc; ++i) {
      const Image image = readExr(argv[i]);
      if (!sameSize(image, exact)) {
        std::fprintf(stderr, "image_diff: %s and %s differ in size\n", argv[i], argv[1]);
        return 3;
      }
      double change = 0;
      for (size_t p = 0; p < pixels; ++p)
        if (lit[p])
          for (int c = 0; c < 3; ++c) change += double(image.rgb[3 * p + c]) - exact.rgb[3 * p + c];
      std::printf("%s\t%zu\t%.6g\n", argv[i], litCount,
                  photonLight > 0 ? change / photonLight : 0.0);
    }
    return 0;
  }
  std::printf("image\tpixels\tlit\tlit_mean\trmse_rel\tmax_rel\tvisible\n");
  for (int i = 3; i < argc; ++i) {
    const Image image = readExr(argv[i]);
    if (!sameSize(image, exact)) {
      std::fprintf(stderr, "image_diff: %s and %s differ in size\n", argv[i], argv[1]);
      return 3;
    }
    double squares = 0, largest = 0;
    size_t visible = 0;
    for (size_t p = 0; p < pixels; ++p) {
      bool seen = false;
      for (int c = 0; c < 3; ++c) {
        const float a = image.rgb[3 * p + c], e = exact.rgb[3 * p + c];
        if (std::abs(level(a) - level(e)) >= kVisibleLevels) seen = true;
        if (lit[p]) {
          const double d = double(a) - e;
          squares += d * d;
          largest = std::max(largest, std::fabs(d));
        }
      }
      if (seen) ++visible;
    }
    const double rmse = litCount ? std::sqrt(squares / (3.0 * litCount)) : 0.0;
    const double scale = litMean > 0 ? litMean : 1.0;
    std::printf("%s\t%zu\t%zu\t%.6g\t%.6g\t%.6g\t%zu\n", argv[i], pixels, litCount, litMean,
                rmse / scale, largest / scale, visible);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "image_diff: %s\n", e.what());
    return 3;
  }
}
