#include "povcodec/irradiance.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <thread>

#include "povcodec/codecs/legacy.h"

namespace povcodec {

// ---- photons -----------------------------------------------------------------------------------

namespace {

int threadCount(int requested) {
  const int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, n);
}

// fn(begin, end) over [0, n) in `threads` contiguous pieces, side by side. Each piece writes
// only its own elements, so the result is the same for any count.
template <class Fn>
void parallelFor(size_t n, int threads, Fn fn) {
  const size_t pieces = std::min<size_t>(threads, std::max<size_t>(1, n / 4096));
  std::vector<std::thread> pool;
  for (size_t k = 1; k < pieces; ++k)
    pool.emplace_back([&, k] { fn(n * k / pieces, n * (k + 1) / pieces); });
  fn(0, n / pieces);
  for (auto& t : pool) t.join();
}

}  // namespace

RenderPhotons makeRenderPhotons(std::vector<std::array<float, 3>> locations,
                                std::vector<double> flux, std::vector<Vec3> truth,
                                const std::vector<const DirectionCodec*>& codecs, int threads) {
  RenderPhotons p;
  p.locations = std::move(locations);
  p.flux = std::move(flux);
  p.truth = {"truth", std::move(truth)};
  const auto& t = p.truth.directions;
  for (const DirectionCodec* c : codecs) {
    PhotonDirections set{c->name(), std::vector<Vec3>(t.size())};
    parallelFor(t.size(), threadCount(threads), [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) set.directions[i] = c->decode(c->encode(t[i]));
    });
    p.codecs.push_back(std::move(set));
  }
  return p;
}

Result<RenderPhotons> loadRenderPhotons(const std::string& path, const ReadOptions& read,
                                        const SceneModel& truth,
                                        const std::vector<const DirectionCodec*>& codecs,
                                        LoadReport* report, int threads) {
  auto reader = MapReader::open(path, read);
  if (!reader) return povcodec::unexpected(reader.error());
  LoadReport r;
  r.layout = reader->layout();
  if (r.layout.surfaceCount > kMaxRenderPhotons)
    return fail(path, "map has " + std::to_string(r.layout.surfaceCount) +
                          " surface photons; render holds the map in memory and takes at most " +
                          std::to_string(kMaxRenderPhotons));

  // Read the surface records (media photons are not gathered here) ...
  std::vector<PhotonRecord> records;
  records.reserve(r.layout.surfaceCount);
  std::vector<PhotonRecord> buffer(4096);
  for (;;) {
    auto chunk = reader->next(buffer);
    if (!chunk) return povcodec::unexpected(chunk.error());
    if (chunk->count == 0) break;
    if (chunk->section == Section::surface)
      records.insert(records.end(), buffer.begin(), buffer.begin() + chunk->count);
  }
  r.surface = records.size();

  // ... then each photon's location, flux and true direction, side by side ...
  const size_t n = records.size();
  std::vector<std::array<float, 3>> locations(n);
  std::vector<double> flux(n);
  std::vector<Vec3> directions(n);
  std::vector<int8_t> why(n, -1);  // -1: explained, else the Unexplained reason
  std::vector<uint8_t> matches(n, 0);
  const bool legacy = r.layout.scheme == DirectionScheme::legacy;
  parallelFor(n, threadCount(threads), [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const PhotonRecord& rec = records[i];
      float loc[3];
      photonLocation(rec, r.layout.endian, loc);
      locations[i] = {loc[0], loc[1], loc[2]};
      flux[i] =
          luminance(rgbeChannel(rec.rgbe[0], rec.rgbe[3]), rgbeChannel(rec.rgbe[1], rec.rgbe[3]),
                    rgbeChannel(rec.rgbe[2], rec.rgbe[3]));
      auto d = trueDirection(truth, Vec3{loc[0], loc[1], loc[2]});
      if (!d) {
        why[i] = static_cast<int8_t>(d.error());
        continue;
      }
      directions[i] = *d;
      matches[i] = legacy && readDirectionCode(DirectionScheme::legacy, rec) ==
                                 legacyCode(legacyEncodeAngles(*d));
    }
  });

  // ... and the ones the model cannot explain left out, in order.
  uint64_t excluded[8] = {};
  size_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    if (why[i] >= 0) {
      ++excluded[why[i]];
      continue;
    }
    r.storedMatchesFresh += matches[i];
    locations[kept] = locations[i];
    flux[kept] = flux[i];
    directions[kept] = directions[i];
    ++kept;
  }
  locations.resize(kept);
  flux.resize(kept);
  directions.resize(kept);
  r.used = kept;
  for (int k = 0; k < 8; ++k)
    if (excluded[k]) r.excluded.emplace_back(static_cast<Unexplained>(k), excluded[k]);
  if (report) *report = r;
  return makeRenderPhotons(std::move(locations), std::move(flux), std::move(directions), codecs,
                           threads);
}

// ---- the render
// ----------------------------------------------------------------------------------

std::string estimateChannelName(const std::string& set) {
  return set + ".Y";
}
std::string codecErrorChannelName(const std::string& codec) {
  return codec + ".error.Y";
}

IrradianceImage renderIrradiance(const RenderPhotons& photons, const Receiver& receiver,
                                 const RenderOptions& options) {
  IrradianceImage img;
  img.width = options.width;
  img.height = options.height;
  const size_t pixels = static_cast<size_t>(img.width) * img.height;
  std::vector<const PhotonDirections*> sets = {&photons.truth};
  for (const auto& c : photons.codecs) sets.push_back(&c);
  for (const auto* s : sets) img.sets.push_back({s->name, {}});
  img.estimates.assign(sets.size(), std::vector<double>(pixels, 0.0));
  img.gathered.assign(pixels, 0);
  img.radius.assign(pixels, 0.0);

  int threads = threadCount(options.threads);
  threads = std::min(threads, std::max(1, img.height));
  img.threads = threads;
  const PhotonTree tree(photons.locations, threads);
  img.baseRadius = options.gather.radius > 0
                       ? options.gather.radius
                       : autoGatherRadius(tree, photons.locations, options.gather.maxCount);
  const ReceiverFrame frame = receiverFrame(receiver);

  // Rows are handed out one at a time; each pixel is computed by one thread from shared
  // read-only data into its own slots, so neither the order nor the thread count matters.
  std::atomic<int> nextRow{0};
  auto work = [&] {
    Gathered g, scratch;
    for (int row; (row = nextRow.fetch_add(1)) < img.height;) {
      const double t = pixelT(frame, row, img.height);
      for (int column = 0; column < img.width; ++column) {
        const double s = pixelS(frame, column, img.width);
        const Vec3 point = receiverPoint(frame, s, t);
        const Vec3 layer = layerNormal(frame, s, t);
        gatherAdaptive(tree, point, layer, img.baseRadius, options.gather, g, scratch);
        const size_t pixel = static_cast<size_t>(row) * img.width + column;
        img.gathered[pixel] = static_cast<uint32_t>(g.photons.size());
        if (g.photons.empty() || !(g.radius > 0)) continue;
        img.radius[pixel] = g.radius;
        const double area = kPi * g.radius * g.radius;  // "tmpCol /= M_PI*r*r"
        for (size_t k = 0; k < sets.size(); ++k) {
          const auto& d = sets[k]->directions;
          double sum = 0;
          for (uint32_t i : g.photons)
            sum += photons.flux[i] * surfacePhotonWeight(frame.normal, layer, d[i]);
          img.estimates[k][pixel] = sum / area;
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();

  // Figures over the lit pixels, in pixel order (no dependence on the threads either).
  double truthSum = 0;
  for (size_t p = 0; p < pixels; ++p)
    if (img.gathered[p]) {
      ++img.litPixels;
      truthSum += img.estimates[0][p];
    }
  img.truthMean = img.litPixels ? truthSum / img.litPixels : 0;
  for (size_t k = 1; k < sets.size(); ++k) {
    ChannelFigures f{sets[k]->name};
    double sum = 0, sumSq = 0, maxAbs = 0;
    for (size_t p = 0; p < pixels; ++p) {
      if (!img.gathered[p]) continue;
      const double e = img.estimates[k][p] - img.estimates[0][p];
      sum += e;
      sumSq += e * e;
      maxAbs = std::max(maxAbs, std::fabs(e));
    }
    if (img.litPixels && img.truthMean > 0) {
      f.rmseRelative = std::sqrt(sumSq / img.litPixels) / img.truthMean;
      f.maxRelative = maxAbs / img.truthMean;
      f.biasRelative = sum / img.litPixels / img.truthMean;
    }
    img.figures.push_back(f);
  }
  return img;
}

// ---- the preview
// ---------------------------------------------------------------------------------

namespace {

// A 5 x 7 pixel font for the labels: each glyph is 7 rows of 5 bits, most significant bit left.
struct Glyph {
  char c;
  uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'A', {14, 17, 17, 31, 17, 17, 17}}, {'B', {30, 17, 17, 30, 17, 17, 30}},
    {'C', {14, 17, 16, 16, 16, 17, 14}}, {'D', {28, 18, 17, 17, 17, 18, 28}},
    {'E', {31, 16, 16, 30, 16, 16, 31}}, {'F', {31, 16, 16, 30, 16, 16, 16}},
    {'G', {14, 17, 16, 23, 17, 17, 15}}, {'H', {17, 17, 17, 31, 17, 17, 17}},
    {'I', {14, 4, 4, 4, 4, 4, 14}},      {'J', {7, 2, 2, 2, 2, 18, 12}},
    {'K', {17, 18, 20, 24, 20, 18, 17}}, {'L', {16, 16, 16, 16, 16, 16, 31}},
    {'M', {17, 27, 21, 21, 17, 17, 17}}, {'N', {17, 17, 25, 21, 19, 17, 17}},
    {'O', {14, 17, 17, 17, 17, 17, 14}}, {'P', {30, 17, 17, 30, 16, 16, 16}},
    {'Q', {14, 17, 17, 17, 21, 18, 13}}, {'R', {30, 17, 17, 30, 20, 18, 17}},
    {'S', {15, 16, 16, 14, 1, 1, 30}},   {'T', {31, 4, 4, 4, 4, 4, 4}},
    {'U', {17, 17, 17, 17, 17, 17, 14}}, {'V', {17, 17, 17, 17, 17, 10, 4}},
    {'W', {17, 17, 17, 21, 21, 21, 10}}, {'X', {17, 17, 10, 4, 10, 17, 17}},
    {'Y', {17, 17, 17, 10, 4, 4, 4}},    {'Z', {31, 1, 2, 4, 8, 16, 31}},
    {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},
    {'2', {14, 17, 1, 2, 4, 8, 31}},     {'3', {31, 2, 4, 2, 1, 17, 14}},
    {'4', {2, 6, 10, 18, 31, 2, 2}},     {'5', {31, 16, 30, 1, 1, 17, 14}},
    {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},
    {'8', {14, 17, 17, 14, 17, 17, 14}}, {'9', {14, 17, 17, 15, 1, 2, 12}},
    {'-', {0, 0, 0, 31, 0, 0, 0}},       {'.', {0, 0, 0, 0, 0, 12, 12}},
    {'%', {24, 25, 2, 4, 8, 19, 3}},     {'+', {0, 4, 4, 31, 4, 4, 0}},
    {':', {0, 12, 12, 0, 12, 12, 0}},    {'=', {0, 0, 31, 0, 31, 0, 0}},
    {'/', {0, 1, 2, 4, 8, 16, 0}},       {'(', {2, 4, 8, 8, 8, 4, 2}},
    {')', {8, 4, 2, 2, 2, 4, 8}},        {',', {0, 0, 0, 0, 12, 4, 8}},
};
constexpr int kTextScale = 2;
constexpr int kCharAdvance = 6 * kTextScale;
constexpr int kLineHeight = 10 * kTextScale;

struct Canvas {
  PreviewImage& img;
  void set(int x, int y, std::array<uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    uint8_t* p = &img.rgb[(static_cast<size_t>(y) * img.width + x) * 3];
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  }
  void text(int x, int y, const std::string& s, std::array<uint8_t, 3> c = {235, 235, 235}) {
    for (char raw : s) {
      const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(raw)));
      for (const Glyph& g : kFont) {
        if (g.c != ch) continue;
        for (int row = 0; row < 7; ++row)
          for (int col = 0; col < 5; ++col)
            if (g.rows[row] & (16 >> col))
              for (int dy = 0; dy < kTextScale; ++dy)
                for (int dx = 0; dx < kTextScale; ++dx)
                  set(x + col * kTextScale + dx, y + row * kTextScale + dy, c);
      }
      x += kCharAdvance;
    }
  }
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

std::array<uint8_t, 3> errorColour(double e, double scale) {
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

PreviewImage makePreview(const IrradianceImage& image) {
  PreviewImage out;
  const int w = image.width, h = image.height;
  const int columns = static_cast<int>(image.sets.size());
  if (w <= 0 || h <= 0 || columns == 0) return out;
  // Panels are the image blown up by a whole factor to at least 264 px wide: room for labels.
  const int zoom = std::max(1, (264 + w - 1) / w);
  const int pw = w * zoom, ph = h * zoom, pad = 12;
  const int labels = 2 * kLineHeight;
  out.width = pad + columns * (pw + pad);
  out.height = pad + labels + ph + pad + labels + ph + kLineHeight + pad;
  out.rgb.assign(static_cast<size_t>(out.width) * out.height * 3, 32);
  Canvas canvas{out};

  std::vector<double> lit, errors;
  for (size_t p = 0; p < image.gathered.size(); ++p) {
    if (!image.gathered[p]) continue;
    lit.push_back(image.estimates[0][p]);
    for (size_t k = 1; k < image.sets.size(); ++k)
      errors.push_back(std::fabs(image.estimates[k][p] - image.estimates[0][p]));
  }
  const double white = percentile(lit, 0.995);
  const double errorScale = percentile(errors, 0.995);

  auto panel = [&](int x0, int y0, auto colourOf) {
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) canvas.set(x0 + x, y0 + y, colourOf((y / zoom) * w + x / zoom));
  };
  const int top = pad + labels, bottom = top + ph + pad + labels;
  for (int k = 0; k < columns; ++k) {
    const int x0 = pad + k * (pw + pad);
    const auto& est = image.estimates[k];
    canvas.text(x0, pad, image.sets[k].name);
    canvas.text(x0, pad + kLineHeight, k == 0 ? "exact directions" : "estimate");
    panel(x0, top, [&](size_t p) {
      const uint8_t g = display(white > 0 ? est[p] / white : 0);
      return std::array<uint8_t, 3>{g, g, g};
    });
    if (k == 0) continue;
    canvas.text(x0, bottom - labels, image.sets[k].name);
    canvas.text(x0, bottom - labels + kLineHeight, "error vs truth");
    panel(x0, bottom, [&](size_t p) {
      if (!image.gathered[p]) return std::array<uint8_t, 3>{0, 0, 0};
      return errorColour(est[p] - image.estimates[0][p], errorScale);
    });
    const ChannelFigures& f = image.figures[k - 1];
    canvas.text(x0, bottom + ph + kTextScale * 2,
                "rmse " + percent(f.rmseRelative) + " max " + percent(f.maxRelative));
  }

  // Legend, under the truth.
  int y = bottom - labels;
  const int x0 = pad;
  const double scaleRel = image.truthMean > 0 ? errorScale / image.truthMean : 0;
  canvas.text(x0, y, "error = codec - truth");
  y += kLineHeight + 4;
  for (int x = 0; x < pw; ++x) {
    const double e = (2.0 * x / (pw - 1) - 1) * errorScale;
    for (int dy = 0; dy < 24; ++dy) canvas.set(x0 + x, y + dy, errorColour(e, errorScale));
  }
  y += 28;
  const std::string lo = "-" + percent(scaleRel), hi = "+" + percent(scaleRel);
  canvas.text(x0, y, lo);
  canvas.text(x0 + pw / 2 - kCharAdvance / 2, y, "0");
  canvas.text(x0 + pw - static_cast<int>(hi.size()) * kCharAdvance, y, hi);
  y += kLineHeight;
  // The legend's text: paragraphs of (line, colour), a small gap after each.
  using Line = std::pair<const char*, std::array<uint8_t, 3>>;
  constexpr std::array<uint8_t, 3> kText = {235, 235, 235};
  for (const auto& paragraph :
       {std::vector<Line>{{"of the truth mean", kText}},
        std::vector<Line>{{"orange: brighter", {255, 150, 80}}, {"blue: darker", {110, 180, 255}}},
        std::vector<Line>{{"one scale for all", kText},
                          {"error panels, one", kText},
                          {"for all estimates", kText}},
        std::vector<Line>{
            {"rmse, max: over", kText}, {"lit pixels, of", kText}, {"the truth mean", kText}}}) {
    for (const auto& [text, colour] : paragraph) {
      canvas.text(x0, y, text, colour);
      y += kLineHeight;
    }
    y += 8;
  }
  std::vector<double> radii;
  for (double r : image.radius)
    if (r > 0) radii.push_back(r);
  char line[64];
  std::snprintf(line, sizeof line, "gather r: median %.3g", percentile(radii, 0.5));
  canvas.text(x0, y, line);
  y += kLineHeight;
  std::snprintf(line, sizeof line, "(base %.3g)", image.baseRadius);
  canvas.text(x0, y, line);
  return out;
}

}  // namespace povcodec
