// povcodec render: what direction precision changes in the picture. Estimates POV-Ray's surface
// photon light on a receiver with exact and with each codec's directions (irradiance.h), writes
// the images to EXR (and a PNG preview) and prints RMSE and max difference per codec.
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "commands.h"
#include "exr_image.h"
#include "options.h"
#include "png_image.h"
#include "povcodec/render/irradiance.h"
#include "preview.h"
#include "progress.h"
#include "receiver_file.h"
#include "truth_file.h"

namespace povcodec::cli {

namespace {

using nlohmann::json;

// --gather-tree: the map's own kd-tree where it is one POV-Ray built, or an exact one.
enum class GatherTree { map, exact };
const Words<GatherTree> kGatherTrees = {{"map", GatherTree::map}, {"exact", GatherTree::exact}};

struct RenderFlags {
  std::string map;
  std::string truth;
  std::string exact;  // instead of truth: the map's exact-direction file
  std::string receiver;
  std::vector<std::string> codecs = {"legacy-edge", "fs264-nearest"};
  std::string size;  // WxH; empty: 200 along the receiver's longer edge, square pixels
  std::string exr;
  std::string png;
  Format format = Format::table;
  int threads = 0;
  double radius = 0;
  std::vector<int> gather = {20, 100};
  GatherTree gatherTree = GatherTree::map;
  OutputFlags output;
  ReadFlags read;
};

// ---- output
// --------------------------------------------------------------------------------------

std::string fixed(double v, int digits) {
  char s[48];
  std::snprintf(s, sizeof s, "%.*f", digits, v);
  return s;
}
std::string general(double v) {
  char s[48];
  std::snprintf(s, sizeof s, "%.6g", v);
  return s;
}

struct Context {
  const RenderFlags& flags;
  const LoadReport& load;
  const IrradianceImage& image;
  bool autoRadius;
};

std::string excludedText(const LoadReport& r) {
  if (r.excluded.empty()) return "none";
  std::string s;
  for (const auto& [why, n] : r.excluded)
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + std::string(unexplainedName(why));
  return s;
}

// Which kd-tree the gather searched, and why (irradiance.h, photon_gather.h).
std::string treeText(const Context& c) {
  if (c.image.mapTree) return "the map's own kd-tree, searched as POV-Ray searches it";
  if (c.flags.gatherTree == GatherTree::exact) return "an exact kd-tree (--gather-tree exact)";
  if (!c.load.mapTree) return "an exact kd-tree (the records are not a tree POV-Ray built)";
  return "an exact kd-tree (photons left out break the map's)";
}

void printTable(const Context& c, std::ostream& out) {
  const auto& l = c.load;
  const auto& img = c.image;
  out << c.flags.map << ": " << schemeName(l.layout.scheme) << " map, " << l.surface
      << " surface photons, " << l.used << " rendered (excluded: " << excludedText(l) << ")\n";
  if (l.layout.scheme == DirectionScheme::legacy)
    out << "stored codes equal to the legacy encode of the truth: " << l.storedMatchesFresh
        << " of " << l.used << "\n";
  out << "receiver: " << c.flags.receiver << ", " << img.width << " x " << img.height
      << " pixels; gather radius " << general(img.baseRadius)
      << (c.autoRadius ? " (automatic, as POV-Ray's)" : " (--radius)") << ", gather "
      << c.flags.gather[0] << ".." << c.flags.gather[1] << " photons from " << treeText(c) << "\n";
  out << "directions: truth = exact from "
      << (c.flags.exact.empty() ? c.flags.truth : "the exact-direction file " + c.flags.exact)
      << "; each codec = its encoding of the truth, decoded (what a POV-Ray built with it shows)\n";
  out << "lit pixels: " << img.litPixels << " of " << static_cast<uint64_t>(img.width) * img.height
      << "; truth mean " << general(img.truthMean) << "\n";
  out << "difference to the truth over the lit pixels, relative to the truth mean:\n";
  size_t width = 5;
  for (const auto& f : img.figures) width = std::max(width, f.name.size());
  char line[256];
  std::snprintf(line, sizeof line, "  %-*s %10s %10s %10s\n", static_cast<int>(width), "codec",
                "rmse", "max", "bias");
  out << line;
  for (const auto& f : img.figures) {
    std::snprintf(line, sizeof line, "  %-*s %9.4f%% %9.4f%% %+9.4f%%\n", static_cast<int>(width),
                  f.name.c_str(), 100 * f.rmseRelative, 100 * f.maxRelative, 100 * f.biasRelative);
    out << line;
  }
}

void printCsv(const Context& c, std::ostream& out) {
  out << "codec,rmse_rel,max_rel,bias_rel,lit_pixels,truth_mean\n";
  for (const auto& f : c.image.figures)
    out << f.name << "," << fixed(f.rmseRelative, 8) << "," << fixed(f.maxRelative, 8) << ","
        << fixed(f.biasRelative, 8) << "," << c.image.litPixels << "," << general(c.image.truthMean)
        << "\n";
}

void printJson(const Context& c, std::ostream& out) {
  const auto& img = c.image;
  nlohmann::ordered_json j;
  j["format_version"] = 1;
  j["map"] = {{"path", c.flags.map},
              {"scheme", schemeName(c.load.layout.scheme)},
              {"surface", c.load.surface},
              {"rendered", c.load.used}};
  if (c.load.layout.scheme == DirectionScheme::legacy)
    j["map"]["stored_equal_to_fresh_legacy"] = c.load.storedMatchesFresh;
  j["excluded"] = nlohmann::ordered_json::object();
  for (const auto& [why, n] : c.load.excluded) j["excluded"][std::string(unexplainedName(why))] = n;
  j["receiver"] = c.flags.receiver;
  j["width"] = img.width;
  j["height"] = img.height;
  j["gather_radius"] = img.baseRadius;
  j["gather_radius_automatic"] = c.autoRadius;
  j["gather_min"] = c.flags.gather[0];
  j["gather_max"] = c.flags.gather[1];
  j["gather_tree"] = img.mapTree ? "map" : "exact";
  j["lit_pixels"] = img.litPixels;
  j["truth_mean"] = img.truthMean;
  j["codecs"] = nlohmann::ordered_json::array();
  for (const auto& f : img.figures)
    j["codecs"].push_back({{"codec", f.name},
                           {"rmse_rel", f.rmseRelative},
                           {"max_rel", f.maxRelative},
                           {"bias_rel", f.biasRelative}});
  out << j.dump(2) << "\n";
}

ExrImage toExr(const IrradianceImage& img, const RenderFlags& f) {
  ExrImage exr{img.width, img.height, {}, {}};
  auto floats = [](const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); };
  for (size_t k = 0; k < img.sets.size(); ++k)
    exr.channels.push_back({estimateChannelName(img.sets[k].name), floats(img.estimates[k])});
  for (size_t k = 1; k < img.sets.size(); ++k) {
    std::vector<double> e(img.estimates[k].size());
    for (size_t p = 0; p < e.size(); ++p) e[p] = img.estimates[k][p] - img.estimates[0][p];
    exr.channels.push_back({codecErrorChannelName(img.sets[k].name), floats(e)});
  }
  exr.channels.push_back(
      {kGatheredChannel, std::vector<float>(img.gathered.begin(), img.gathered.end())});
  exr.channels.push_back({kRadiusChannel, floats(img.radius)});
  // Nothing here may depend on the thread count: the file is compared across thread counts.
  exr.attributes = {
      {"povcodec.command", "render"},
      {"povcodec.map", f.map},
      {"povcodec.truth", f.exact.empty() ? f.truth : f.exact},
      {"povcodec.receiver", f.receiver},
      {"povcodec.gather_radius", general(img.baseRadius)},
      {"povcodec.gather_tree", img.mapTree ? "map" : "exact"},
      {"povcodec.channels",
       "SET.Y: POV-Ray's surface photon estimate (luminance, per unit area) with the directions "
       "of SET (truth = exact; a codec = its encoding of the truth, decoded); CODEC.error.Y: "
       "CODEC.Y - truth.Y; gather.count: photons gathered; gather.radius: the r of pi r^2"},
  };
  return exr;
}

// ---- memory
// ---------------------------------------------------------------------------------------

// What the process may still allocate: the machine's physical memory (sysconf), and under an
// address-space or data-segment rlimit (ulimit -v, ulimit -d) that limit less what the process
// already maps (/proc/self/statm: total size, and data + stack, in pages; proc(5)).
struct MemoryLimit {
  uint64_t bytes = UINT64_MAX;
  std::string what;
  bool lessUsed = false;  // an rlimit's headroom: what the process holds already subtracted
};

MemoryLimit availableMemory() {
  MemoryLimit m;
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0)
    m = {static_cast<uint64_t>(pages) * static_cast<uint64_t>(pageSize), "the physical memory",
         false};
  uint64_t statm[6] = {};
  std::ifstream in("/proc/self/statm");
  for (auto& v : statm) in >> v;
  const uint64_t page = pageSize > 0 ? static_cast<uint64_t>(pageSize) : 4096;
  auto limit = [&](int resource, uint64_t used, const char* what) {
    rlimit r{};
    if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return;
    const uint64_t left = r.rlim_cur > used ? r.rlim_cur - used : 0;
    if (left < m.bytes) m = {left, what, true};
  };
  limit(RLIMIT_AS, statm[0] * page, "its address-space limit, ulimit -v");
  limit(RLIMIT_DATA, statm[5] * page, "its data-segment limit, ulimit -d");
  return m;
}

std::string gigabytes(uint64_t bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f GB", bytes / 1e9);
  return s;
}

// Beside renderPeakBytes: each thread's stack (8 MiB, glibc's default under Debian's
// `ulimit -s`) and the reader's buffers and the program's own heap.
uint64_t allowanceBytes(int threads) {
  const unsigned n = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  return (16u + 8u * n) << 20;
}

// ---- the command
// -----------------------------------------------------------------------------------

bool parseSize(const std::string& s, int* w, int* h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X'))
    return false;
  if (a < 1 || b < 1 || a > 8192 || b > 8192) return false;
  *w = a;
  *h = b;
  return true;
}

// The codecs --codecs names, each once; kOk or kUsage (with the line on err).
int pickCodecs(const RenderFlags& f, std::vector<const DirectionCodec*>* codecs,
               std::ostream& err) {
  for (const auto& name : f.codecs) {
    const DirectionCodec* c = findCodec(codecNameOf(name));  // oct24 for oct12-rtn (options.h)
    if (!c) {
      err << "povcodec: --codecs: unknown codec \"" << name << "\" (povcodec bench lists them)\n";
      return kUsage;
    }
    for (const auto* seen : *codecs)
      if (seen == c) {
        err << "povcodec: --codecs: \"" << name << "\" is listed twice\n";
        return kUsage;
      }
    codecs->push_back(c);
  }
  return kOk;
}

// The checks of the arguments among themselves, before any file is read; kOk or kUsage.
int checkArguments(const RenderFlags& f, RenderOptions* o, std::ostream& err) {
  if (f.gather[0] < 0 || f.gather[1] < 1 || f.gather[0] > f.gather[1]) {
    err << "povcodec: --gather: MIN,MAX with 0 <= MIN <= MAX and MAX >= 1\n";
    return kUsage;
  }
  if (!f.png.empty() && (f.png == f.exr || sameFile(f.png, f.exr))) {
    err << "povcodec: --exr and --png name the same file " << f.png
        << "; the preview would replace the image\n";
    return kUsage;
  }
  if (!f.size.empty() && !parseSize(f.size, &o->width, &o->height)) {
    err << "povcodec: --size: expected WxH, each 1..8192, e.g. 200x200\n";
    return kUsage;
  }
  if (f.truth.empty() == f.exact.empty()) {
    err << "povcodec: render needs --truth FILE or --exact FILE (one of them)\n";
    return kUsage;
  }
  return kOk;
}

// The exact directions: the truth file's scene model, or the exact-direction file, held whole
// (24 bytes a photon, about its size), so one that cannot fit is refused before it is read.
// False (with the line on err) when the file cannot be read or would not fit.
bool readTruth(const RenderFlags& f, std::optional<SceneModel>* truth,
               std::optional<ExactDirections>* exact, std::ostream& err) {
  if (!f.truth.empty()) {
    auto read = readTruthFile(f.truth);
    if (!read) {
      err << "povcodec: " << read.error().describe() << "\n";
      return false;
    }
    *truth = *read;
    return true;
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(f.exact, ec);
  const MemoryLimit available = availableMemory();
  if (!ec && size + allowanceBytes(f.threads) > available.bytes) {
    err << "povcodec: " << f.exact << ": render holds the exact-direction file in memory ("
        << gigabytes(size) << "), more than the " << gigabytes(available.bytes)
        << " the process may use (" << available.what << ")\n";
    return false;
  }
  return readExactOption(f.exact, exact, err);
}

// Without --size: 200 pixels along the receiver's longer edge, square pixels.
void defaultSize(const Receiver& receiver, RenderOptions* o) {
  const double u = length(receiver.u), v = length(receiver.v);
  o->width = u >= v ? 200 : std::max(1, static_cast<int>(std::lround(200 * u / v)));
  o->height = v >= u ? 200 : std::max(1, static_cast<int>(std::lround(200 * v / u)));
}

// Whether a map of this layout fits in what the process may allocate, checked before it is
// read (renderPeakBytes says what is counted); exact: the exact directions already held.
Result<void> fitsInMemory(const RenderFlags& f, const MapLayout& layout, size_t codecCount,
                          const ExactDirections* exact, uint64_t pixels) {
  const RenderMemory need = renderPeakBytes(layout.surfaceCount, codecCount, exact != nullptr,
                                            exact ? exact->mediaCount : 0, pixels);
  const uint64_t exactHeld =
      exact ? static_cast<uint64_t>(exact->directions.capacity()) * sizeof(Vec3) : 0;
  const MemoryLimit available = availableMemory();
  // The exact directions are already held: RLIMIT_AS/DATA's headroom has them subtracted.
  const uint64_t total =
      need.bytes + allowanceBytes(f.threads) - (available.lessUsed ? exactHeld : 0);
  if (total <= available.bytes) return {};
  return fail(f.map, std::to_string(layout.surfaceCount) + " surface photons need about " +
                         gigabytes(total) + " to render (" + std::to_string(need.perPhoton) +
                         " bytes a photon with " + std::to_string(codecCount) +
                         " codecs; render --help), more than the " + gigabytes(available.bytes) +
                         " the process may use (" + available.what + ")");
}

// The EXR, and the PNG preview when asked for; false (with the line on err) when one fails.
bool writeImages(const RenderFlags& f, const IrradianceImage& image, std::ostream& err) {
  const OutputRules rules = f.output.rules({f.map, f.truth, f.exact, f.receiver});
  // The preview is drawn before either file is written, so a preview that cannot be made leaves
  // no EXR behind; what is left is a PNG that cannot be written after the EXR was (each file is
  // still whole or not there).
  std::optional<PreviewImage> preview;
  if (!f.png.empty()) {
    auto made = makePreview(image, f.png);
    if (!made) {
      err << "povcodec: " << made.error().describe() << "\n";
      return false;
    }
    preview = std::move(*made);
  }
  if (auto ok = writeExr(f.exr, toExr(image, f), rules); !ok) {
    err << "povcodec: " << ok.error().describe() << "\n";
    return false;
  }
  if (!preview) return true;
  if (auto ok = writePng(f.png, preview->width, preview->height, preview->rgb, rules); !ok) {
    err << "povcodec: " << ok.error().describe() << "\n";
    return false;
  }
  return true;
}

int run(const RenderFlags& f, std::ostream& out, std::ostream& err) {
  std::vector<const DirectionCodec*> codecs;
  RenderOptions o;
  if (const int bad = pickCodecs(f, &codecs, err); bad != kOk) return bad;
  if (const int bad = checkArguments(f, &o, err); bad != kOk) return bad;
  std::optional<SceneModel> truth;
  std::optional<ExactDirections> exact;
  if (!readTruth(f, &truth, &exact, err)) return kBadInput;
  auto receiver = readReceiverFile(f.receiver);
  if (!receiver) {
    err << "povcodec: " << receiver.error().describe() << "\n";
    return kBadInput;
  }
  if (f.size.empty()) defaultSize(*receiver, &o);
  const uint64_t pixels = static_cast<uint64_t>(o.width) * o.height;
  auto fits = [&](const MapLayout& layout) {
    return fitsInMemory(f, layout, codecs.size(), exact ? &*exact : nullptr, pixels);
  };
  // On a terminal: what it is doing while it reads, then a bar over the image's rows.
  ProgressBar bar(err, true);
  bar.status("povcodec: reading " + f.map);
  LoadReport load;
  auto photons =
      truth ? loadRenderPhotons(f.map, f.read.options(), *truth, codecs, &load, f.threads, fits)
            : loadRenderPhotons(f.map, f.read.options(), *exact, codecs, &load, f.threads, fits);
  exact.reset();  // copied into the photons' truth: not held through the render
  bar.clear();
  if (!photons) {
    err << "povcodec: " << photons.error().describe() << "\n";
    return kBadInput;
  }
  o.threads = f.threads;
  o.gather.radius = f.radius;
  o.gather.minCount = f.gather[0];
  o.gather.maxCount = f.gather[1];
  o.exactTree = f.gatherTree == GatherTree::exact;
  if (bar.on()) o.rowsDone = [&bar](int done, int rows) { bar.show(done, rows, "rows"); };
  bar.status("povcodec: building the photon tree");
  const IrradianceImage image = renderIrradiance(*photons, *receiver, o);
  bar.clear();
  if (!writeImages(f, image, err)) return kBadInput;
  const Context c{f, load, image, !(f.radius > 0)};
  switch (f.format) {
    case Format::json:
      printJson(c, out);
      break;
    case Format::csv:
      printCsv(c, out);
      break;
    case Format::table:
      printTable(c, out);
      break;
  }
  return kOk;
}

// render --help's footer: the model, the outputs, the receiver file, memory and exit codes.
constexpr const char* kRenderFooter =
    "Estimate per pixel, as POV-Ray's Trace::ComputePhotonDiffuseLight (docs/format.md): sum "
    "of flux x (N.d) / clamp(n.d, 0.1, 1) over the gathered photons, skipping N.d < 1e-10, "
    "divided by pi r^2; n the receiver's plane normal, N its bumped normal, d the photon's "
    "direction. Gather: POV-Ray's adaptive search for the --gather MIN..MAX nearest photons "
    "from a base radius (automatic as POV-Ray computes it, or --radius), in the map's own "
    "kd-tree searched as POV-Ray searches it, which can miss a photon where the tree's "
    "inexact balance leaves one on the wrong side (--gather-tree exact: the exact nearest).\n"
    "Modelled as: a white floor, diffuse 1, brilliance 1, no ambient, no highlights, no other "
    "light, the flux as luminance; the bump normal analytic (POV-Ray's normal patterns take "
    "finite differences); the automatic radius from evenly spaced samples (POV-Ray's from "
    "std::rand(): give POV-Ray the radius printed to gather the same photons). Checked against "
    "the patched POV-Ray's render of such a receiver: the same pixels to the half floats of its "
    "OpenEXR file (about 0.03% RMSE; docs/commands.md, render).\n"
    "EXR channels: truth.Y and CODEC.Y (the estimates, luminance), CODEC.error.Y (CODEC.Y - "
    "truth.Y), gather.count, gather.radius.\n"
    "PNG: top row the truth's and each codec's estimate (grey, one scale); bottom row a legend "
    "and each codec's error (black none, orange brighter than the truth, blue darker, one "
    "scale), labelled with RMSE and max.\n"
    "Receiver file: {\"corner\": [x,y,z], \"u\": [x,y,z], \"v\": [x,y,z], \"normal\": [x,y,z], "
    "\"bump\": {\"amplitude\": A, \"frequency\": F}}: the rectangle corner + s u + t v (image "
    "rows along u, rows stepping along v), the normal toward the lit side, bump height A "
    "sin(2 pi F s) sin(2 pi F t) (optional). Components of corner, u and v and A at most 2e10 "
    "(POV-Ray's BOUND_HUGE), u, v and the period 1/F at least 1e-10 long (its EPSILON); a "
    "receiver or truth file is at most 1 MiB.\n"
    "Memory: the surface photons are held in memory, at the peak (the render, with the "
    "kd-tree) 64 + 24 x C bytes a surface photon, C the number of --codecs (112 for the "
    "default two: location 12, flux 8, the truth's and each codec's direction 24 each, "
    "kd-tree node 20); while reading, each photon's 20-byte record and 2 bytes of flags beside "
    "the first three (66); with --exact, 24 more a photon (surface and media) while reading "
    "and decoding. Per pixel about 40 + 16 x C bytes. Before the map is read this is checked "
    "against the physical memory and the process's address-space and data limits (ulimit -v, "
    "-d); a map that would not fit is refused (exit 3). 10^8 surface photons with two codecs: "
    "about 11.2 GB counted, 11.4 GB peak resident measured (docs/performance.md).\n"
    "Exit 0 done, 2 bad arguments, 3 unreadable or malformed map, truth, exact-direction or "
    "receiver file, an exact-direction file of another map, a map that would not fit in memory, "
    "or an unwritable output.";

}  // namespace

Command setupRender(CLI::App& root) {
  auto f = std::make_shared<RenderFlags>();
  CLI::App* app = root.add_subcommand(
      "render",
      "What direction precision changes in the picture: estimates POV-Ray's surface photon light "
      "on a receiver (a plane, optionally bumped) with each photon's exact direction from the "
      "scene's truth and with each codec's encoding of it; writes the estimates and their "
      "differences to EXR, a side-by-side PNG, and RMSE and max difference per codec. The map's "
      "surface photons are held in memory; media photons are not gathered.");
  app->footer(kRenderFooter);
  app->add_option("map", f->map, "Photon map (POV-Ray's, or converted by povcodec)")->required();
  auto* truthOption =
      app->add_option("--truth", f->truth, "The scene's truth file (scenes/NAME.truth.json)")
          ->type_name("FILE");
  app->add_option("--exact", f->exact,
                  "Instead of --truth: the map's exact-direction file (POV-Ray's save_exact; "
                  "format in docs/format.md), any scene; a file of another map is refused (exit 3)")
      ->excludes(truthOption)
      ->type_name("FILE");
  app->add_option("--receiver", f->receiver, "Receiver file (JSON; see below)")
      ->required()
      ->type_name("FILE");
  app->add_option("--codecs", f->codecs,
                  "Codecs to compare, comma-separated registry names, or a map scheme's name for "
                  "its coder (oct24: oct12-rtn)")
      ->delimiter(',')
      ->type_name("NAME,...")
      ->capture_default_str();
  app->add_option("--size", f->size,
                  "Image size WxH in pixels (default: 200 along the receiver's longer edge, "
                  "square pixels)")
      ->type_name("WxH");
  app->add_option("--exr", f->exr, "Output EXR")->required()->type_name("FILE");
  app->add_option("--png", f->png, "Also write the side-by-side preview here (PNG)")
      ->type_name("FILE");
  addChoice(app, "--format", f->format, kFormats,
            "Output of the table: text (for people), csv or json (data only); table, the "
            "old name of text, is still accepted",
            kFormatAliases)
      ->default_str(wordOf(kFormats, f->format));
  app->add_option("--threads", f->threads,
                  "Threads (0: every core); the images do not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--radius", f->radius,
                  "Base gather radius, scene units (POV-Ray's photons { radius }); 0: automatic")
      ->check(kFiniteNonNegative)
      ->type_name("R")
      ->capture_default_str();
  app->add_option("--gather", f->gather, "MIN,MAX photons per gather (POV-Ray's gather)")
      ->delimiter(',')
      ->type_name("MIN,MAX")
      ->expected(2)
      ->capture_default_str();
  addChoice(app, "--gather-tree", f->gatherTree, kGatherTrees,
            "map: search the map's own kd-tree as POV-Ray does (where the records are one "
            "POV-Ray built, none left out; else exact); exact: an exact tree, the nearest "
            "photons POV-Ray means to gather")
      ->default_str(wordOf(kGatherTrees, f->gatherTree));
  f->read.add(app);
  f->output.add(app);
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
