// The preview picture of image_codecs.h: panels and labels drawn by Cairo (render --png).
#include "preview.h"

#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "image_codecs.h"

namespace povcodec {

namespace {

using Rgb = std::array<uint8_t, 3>;

constexpr int kLineHeight = 20;
constexpr double kFontSize = 14;
constexpr Rgb kText = {235, 235, 235};

// A Cairo image surface: panels are written pixel by pixel into its memory, labels drawn with
// Cairo's text API (the DejaVu Sans face fontconfig finds; Cairo falls back to another sans face).
class Canvas {
 public:
  Canvas(int width, int height)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                 cairo_surface_destroy),
        cr_(cairo_create(surface_.get()), cairo_destroy),
        width_(width),
        height_(height) {
    cairo_set_source_rgb(cr_.get(), 32 / 255.0, 32 / 255.0, 32 / 255.0);
    cairo_paint(cr_.get());
    cairo_select_font_face(cr_.get(), "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_.get(), kFontSize);
    cairo_font_extents(cr_.get(), &font_);
  }

  // Pixels: between beginPixels() and endPixels() only (Cairo's rule for direct access).
  void beginPixels() {
    cairo_surface_flush(surface_.get());
    data_ = cairo_image_surface_get_data(surface_.get());
    stride_ = cairo_image_surface_get_stride(surface_.get());
  }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    auto* p = reinterpret_cast<uint32_t*>(data_ + static_cast<size_t>(y) * stride_) + x;
    *p = uint32_t{c[0]} << 16 | uint32_t{c[1]} << 8 | c[2];  // CAIRO_FORMAT_RGB24: xRGB
  }
  void endPixels() { cairo_surface_mark_dirty(surface_.get()); }

  // One line of text whose box starts at (x, y), y its top.
  void text(double x, double y, const std::string& s, Rgb c = kText) {
    cairo_set_source_rgb(cr_.get(), c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    cairo_move_to(cr_.get(), x, y + font_.ascent);
    cairo_show_text(cr_.get(), s.c_str());
  }
  double textWidth(const std::string& s) {
    cairo_text_extents_t e;
    cairo_text_extents(cr_.get(), s.c_str(), &e);
    return e.x_advance;
  }

  PreviewImage finish() {
    cairo_surface_flush(surface_.get());
    PreviewImage out{width_, height_, std::vector<uint8_t>(size_t(width_) * height_ * 3)};
    const uint8_t* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    for (int y = 0; y < height_; ++y) {
      const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
      for (int x = 0; x < width_; ++x) {
        uint8_t* p = &out.rgb[(static_cast<size_t>(y) * width_ + x) * 3];
        p[0] = row[x] >> 16 & 255, p[1] = row[x] >> 8 & 255, p[2] = row[x] & 255;
      }
    }
    return out;
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr_;
  cairo_font_extents_t font_{};
  int width_, height_;
  uint8_t* data_ = nullptr;
  int stride_ = 0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

uint8_t display(double linear) {  // 0..1, display gamma 2.2
  return static_cast<uint8_t>(std::lround(255 * std::pow(std::clamp(linear, 0.0, 1.0), 1 / 2.2)));
}

Rgb errorColour(double e, double scale) {
  const double t = scale > 0 ? std::clamp(std::fabs(e) / scale, 0.0, 1.0) : 0;
  const double brighter[3] = {1.0, 0.45, 0.1}, darker[3] = {0.2, 0.6, 1.0};
  const double* c = e > 0 ? brighter : darker;
  return {display(t * c[0]), display(t * c[1]), display(t * c[2])};
}

std::string percent(double fraction) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f%%", 100 * fraction);
  return s;
}

}  // namespace

namespace {

PreviewImage drawPanels(const IrradianceImage& image) {
  const int w = image.width, h = image.height;
  const int columns = static_cast<int>(image.sets.size());
  if (w <= 0 || h <= 0 || columns == 0) return {};
  // Panels are the image blown up by a whole factor to at least 264 px wide: room for labels.
  const int zoom = std::max(1, (264 + w - 1) / w);
  const int pw = w * zoom, ph = h * zoom, pad = 12;
  const int labels = 2 * kLineHeight;
  Canvas canvas(pad + columns * (pw + pad),
                pad + labels + ph + pad + labels + ph + kLineHeight + pad);

  std::vector<double> lit, errors;
  for (size_t p = 0; p < image.gathered.size(); ++p) {
    if (!image.gathered[p]) continue;
    lit.push_back(image.estimates[0][p]);
    for (size_t k = 1; k < image.sets.size(); ++k)
      errors.push_back(std::fabs(image.estimates[k][p] - image.estimates[0][p]));
  }
  const double white = percentile(lit, 0.995);
  const double errorScale = percentile(errors, 0.995);
  const int top = pad + labels, bottom = top + ph + pad + labels;
  const int legendBar = bottom - labels + kLineHeight + 4;

  // The pixels: estimates, errors and the legend's colour bar.
  canvas.beginPixels();
  auto panel = [&](int x0, int y0, auto colourOf) {
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) canvas.set(x0 + x, y0 + y, colourOf((y / zoom) * w + x / zoom));
  };
  for (int k = 0; k < columns; ++k) {
    const int x0 = pad + k * (pw + pad);
    const auto& est = image.estimates[k];
    panel(x0, top, [&](size_t p) {
      const uint8_t g = display(white > 0 ? est[p] / white : 0);
      return Rgb{g, g, g};
    });
    if (k == 0) continue;
    panel(x0, bottom, [&](size_t p) {
      if (!image.gathered[p]) return Rgb{0, 0, 0};
      return errorColour(est[p] - image.estimates[0][p], errorScale);
    });
  }
  for (int x = 0; x < pw; ++x) {
    const double e = (2.0 * x / (pw - 1) - 1) * errorScale;
    for (int dy = 0; dy < 24; ++dy) canvas.set(pad + x, legendBar + dy, errorColour(e, errorScale));
  }
  canvas.endPixels();

  // The labels.
  for (int k = 0; k < columns; ++k) {
    const int x0 = pad + k * (pw + pad);
    canvas.text(x0, pad, image.sets[k].name);
    canvas.text(x0, pad + kLineHeight, k == 0 ? "exact directions" : "estimate");
    if (k == 0) continue;
    canvas.text(x0, bottom - labels, image.sets[k].name);
    canvas.text(x0, bottom - labels + kLineHeight, "error vs truth");
    const ChannelFigures& f = image.figures[k - 1];
    canvas.text(x0, bottom + ph + 4,
                "RMSE " + percent(f.rmseRelative) + ", max " + percent(f.maxRelative));
  }
  // Legend, under the truth.
  const int x0 = pad;
  const double scaleRel = image.truthMean > 0 ? errorScale / image.truthMean : 0;
  canvas.text(x0, bottom - labels, "error = codec - truth");
  int y = legendBar + 28;
  const std::string lo = "-" + percent(scaleRel), hi = "+" + percent(scaleRel);
  canvas.text(x0, y, lo);
  canvas.text(x0 + pw / 2.0 - canvas.textWidth("0") / 2, y, "0");
  canvas.text(x0 + pw - canvas.textWidth(hi), y, hi);
  y += kLineHeight;
  // The legend's text: paragraphs of (line, colour), a small gap after each.
  using Line = std::pair<const char*, Rgb>;
  for (const auto& paragraph :
       {std::vector<Line>{{"of the truth mean", kText}},
        std::vector<Line>{{"orange: brighter", {255, 150, 80}}, {"blue: darker", {110, 180, 255}}},
        std::vector<Line>{{"one scale for all error panels,", kText},
                          {"one for all estimates", kText}},
        std::vector<Line>{{"RMSE, max: over lit pixels,", kText}, {"of the truth mean", kText}}}) {
    for (const auto& [text, colour] : paragraph) {
      canvas.text(x0, y, text, colour);
      y += kLineHeight;
    }
    y += 8;
  }
  std::vector<double> radii;
  for (double r : image.radius)
    if (r > 0) radii.push_back(r);
  char line[96];
  std::snprintf(line, sizeof line, "gather r: median %.3g (base %.3g)", percentile(radii, 0.5),
                image.baseRadius);
  canvas.text(x0, y, line);
  return canvas.finish();
}

}  // namespace

PreviewImage drawPreview(const IrradianceImage& image) {
  PreviewImage out = drawPanels(image);
  // Cairo and fontconfig keep their font caches for the process's lifetime; release them once
  // the canvas is gone, so a leak checker (the AddressSanitizer build) sees no memory left.
  cairo_debug_reset_static_data();
  FcFini();
  return out;
}

}  // namespace povcodec
