// render_compare: povcodec render's estimate against the patched POV-Ray's own render of the same
// receiver and map (tests/povray/patched_render.sh; README, "render").
//
//   render_compare POVRAY.exr POVCODEC.exr SET
//       One line: lit pixels (either image above 1e-6), and over them POVCODEC's SET.Y against
//       POV-Ray's luminance (Rec. 709 weights of R, G, B, as render reduces the flux): the
//       ratio of the means, the RMSE and the largest difference, both relative to POV-Ray's mean.
//   render_compare --diff POVRAY_REF.exr POVRAY_X.exr POVCODEC.exr REF X [--half]
//       What an encoding changes, in both tools: POV-Ray's X - REF render against povcodec's
//       X.Y - REF.Y, each as RMSE, max and bias relative to its REF mean over the lit pixels,
//       their correlation and the RMS of their difference (relative to POV-Ray's REF mean).
//       --half first rounds povcodec's channels to OpenEXR's half, as POV-Ray's file stores
//       its pixels (Imf::Rgba).
// Output: key=value pairs on one line. Exit 0, 2 usage, 3 an unreadable image or sizes differ.
#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double kLit = 1e-6;

struct Channel {
  int width = 0, height = 0;
  std::vector<float> v;
};

Channel readChannel(const std::string& path, const std::string& name) {
  Imf::InputFile file(path.c_str());
  if (!file.header().channels().findChannel(name))
    throw std::runtime_error(path + ": no channel " + name);
  const Imath::Box2i w = file.header().dataWindow();
  Channel c{w.max.x - w.min.x + 1, w.max.y - w.min.y + 1, {}};
  c.v.assign(static_cast<size_t>(c.width) * c.height, 0.0f);
  Imf::FrameBuffer frame;
  char* base = reinterpret_cast<char*>(c.v.data()) -
               (w.min.x + static_cast<ptrdiff_t>(w.min.y) * c.width) * sizeof(float);
  frame.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * c.width));
  file.setFrameBuffer(frame);
  file.readPixels(w.min.y, w.max.y);
  return c;
}

// POV-Ray's render as luminance.
Channel readLuminance(const std::string& path) {
  const Channel r = readChannel(path, "R"), g = readChannel(path, "G"), b = readChannel(path, "B");
  Channel y = r;
  for (size_t i = 0; i < y.v.size(); ++i)
    y.v[i] = static_cast<float>(0.2126 * r.v[i] + 0.7152 * g.v[i] + 0.0722 * b.v[i]);
  return y;
}

void sameSize(const Channel& a, const Channel& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::runtime_error("the images differ in size: " + std::to_string(a.width) + "x" +
                             std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                             std::to_string(b.height));
}

void toHalf(Channel& c) {
  for (float& x : c.v) x = static_cast<float>(half(x));
}

struct Lit {
  long count = 0;
  double sumA = 0, sumB = 0;  // of the two images over the lit pixels
};

// fn(i) for each pixel lit in a (POV-Ray's) or b (povcodec's), the count and sums; an error
// when there is none or a is black there.
template <class Fn>
Lit forLit(const Channel& a, const Channel& b, Fn fn) {
  sameSize(a, b);
  Lit lit;
  for (size_t i = 0; i < a.v.size(); ++i) {
    if (!(a.v[i] > kLit || b.v[i] > kLit)) continue;
    ++lit.count;
    lit.sumA += a.v[i];
    lit.sumB += b.v[i];
    fn(i);
  }
  if (lit.count == 0 || !(lit.sumA > 0)) throw std::runtime_error("no lit pixels");
  return lit;
}

int estimate(const std::string& povray, const std::string& povcodec, const std::string& set) {
  const Channel a = readLuminance(povray), b = readChannel(povcodec, set + ".Y");
  double sq = 0, worst = 0;
  const Lit lit = forLit(a, b, [&](size_t i) {
    const double e = static_cast<double>(b.v[i]) - a.v[i];
    sq += e * e;
    worst = std::fmax(worst, std::fabs(e));
  });
  const double mean = lit.sumA / lit.count;
  std::printf("lit=%ld mean_ratio=%.6f rmse_rel=%.6f max_rel=%.6f\n", lit.count,
              lit.sumB / lit.sumA, std::sqrt(sq / lit.count) / mean, worst / mean);
  return 0;
}

int difference(char** argv, bool halfRound) {
  const Channel ra = readLuminance(argv[0]), xa = readLuminance(argv[1]);
  Channel rb = readChannel(argv[2], std::string(argv[3]) + ".Y");
  Channel xb = readChannel(argv[2], std::string(argv[4]) + ".Y");
  sameSize(ra, xa);
  sameSize(rb, xb);
  if (halfRound) toHalf(rb), toHalf(xb);
  double sqA = 0, sqB = 0, maxA = 0, maxB = 0, biasA = 0, biasB = 0, cross = 0, sqD = 0;
  const Lit l = forLit(ra, rb, [&](size_t i) {
    const double a = static_cast<double>(xa.v[i]) - ra.v[i];
    const double b = static_cast<double>(xb.v[i]) - rb.v[i];
    sqA += a * a, sqB += b * b, cross += a * b, sqD += (a - b) * (a - b);
    biasA += a, biasB += b;
    maxA = std::fmax(maxA, std::fabs(a)), maxB = std::fmax(maxB, std::fabs(b));
  });
  if (!(l.sumB > 0)) throw std::runtime_error("povcodec's reference is black");
  const long lit = l.count;
  const double refA = l.sumA, refB = l.sumB;
  const double mA = refA / lit, mB = refB / lit;
  std::printf(
      "lit=%ld povray_rmse_rel=%.6f povcodec_rmse_rel=%.6f povray_max_rel=%.6f "
      "povcodec_max_rel=%.6f povray_bias_rel=%+.6f povcodec_bias_rel=%+.6f correlation=%.6f "
      "residual_rms_rel=%.6f\n",
      lit, std::sqrt(sqA / lit) / mA, std::sqrt(sqB / lit) / mB, maxA / mA, maxB / mB,
      biasA / lit / mA, biasB / lit / mB, sqA > 0 && sqB > 0 ? cross / std::sqrt(sqA * sqB) : 0.0,
      std::sqrt(sqD / lit) / mA);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string first = argc > 1 ? argv[1] : "";
  const bool diff = first == "--diff";
  const bool halfRound = diff && argc == 8 && std::string(argv[7]) == "--half";
  if (!(argc == 4 && !diff) && !(diff && (argc == 7 || halfRound))) {
    std::fprintf(stderr,
                 "usage: render_compare POVRAY.exr POVCODEC.exr SET\n"
                 "       render_compare --diff POVRAY_REF.exr POVRAY_X.exr POVCODEC.exr REF X "
                 "[--half]\n");
    return 2;
  }
  try {
    return diff ? difference(argv + 2, halfRound) : estimate(argv[1], argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_compare: %s\n", e.what());
    return 3;
  }
}
