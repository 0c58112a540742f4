// What `povcodec stats` measures: the angular error of photon directions by latitude band, for
// the map as stored and for the schemes it could be converted to, with each scheme's code-space
// use and its intrinsic error (scheme_geometry.h) beside it.
//
// Two references:
//  - Without a truth model, the reference is the map's own decoded direction (its codes read
//    by the map scheme's coder), and each compared scheme's row says what converting the map to
//    it costs (measure "conversion"). Every figure is then a function of the photon's code
//    alone, so the map is streamed once into a histogram of its code space (65536 entries;
//    2^24 for oct24, 64 MiB of which only the pages a map's codes touch are used) and all
//    figures come from it: constant memory, one pass, no per-photon trigonometry.
//  - With a truth model (scene_model.h) every photon has an exact direction, and the rows are:
//      stored      the map's codes, decoded (legacy: by POV-Ray's edge decode and by the
//                  cell centre)
//      transcoded  the map converted to each other compared scheme (legacy sources read both
//                  ways), as `povcodec convert` would write it
//      fresh       each other compared scheme encoding the truth itself: what a POV-Ray built
//                  with that scheme would have stored. For FS264 this is the honest answer to
//                  "what does FS264 buy"; for the map's own scheme it is what "stored" shows.
//    Photons the model cannot explain are counted by reason and left out of every figure.
//    Bands are then by the true direction's latitude.
//  - With an exact-direction file (exact_file.h) the same rows, the truth being the file's
//    direction of each photon: any scene, surface and media photons alike. The rows are then
//    made per section (Comparison::section "surface" and "media", for the sections with
//    photons), and the file must belong to the map (counts, location CRC) or nothing is reported.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/analysis/scheme_geometry.h"
#include "povcodec/codec.h"
#include "povcodec/error.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/render/scene_model.h"

namespace povcodec {

enum class Measure { conversion, stored, transcoded, fresh };
std::string_view measureName(Measure m);

// One set of rows of the table: the directions a coder (registry name) gives, against the
// reference. `source` is the coder that read the map's stored codes (conversion, transcoded);
// empty for stored and fresh.
struct Comparison {
  Measure measure = Measure::conversion;
  std::string scheme;
  std::string source;
  // "surface" or "media" when the rows cover one section only (with an exact file); empty for
  // the photons of every included section. A non-empty section heads the label.
  std::string section;
  // Unique, stable, printable: "fs264-nearest", "stored legacy-edge",
  // "transcoded fs264-nearest from legacy-centre", "fresh fs264-nearest",
  // "media fresh fs264-nearest".
  std::string label() const;
};

// Angular error accumulated over photons, degrees.
struct ErrorFigures {
  uint64_t photons = 0;
  double sumDeg = 0;
  double sumSqDeg = 0;
  double maxDeg = 0;
  void add(double deg, uint64_t count = 1) {
    photons += count;
    sumDeg += deg * count;
    sumSqDeg += deg * deg * count;
    if (deg > maxDeg) maxDeg = deg;
  }
  double meanDeg() const { return photons ? sumDeg / photons : 0; }
  double rmsDeg() const;
};

struct BandStats {
  ErrorFigures error;
  uint64_t codesAvailable = 0;  // defined codes of `scheme` whose decoded direction is in the band
  uint64_t codesUsed = 0;       // distinct codes of `scheme` among the band's photons
  IntrinsicError intrinsic;     // the scheme's floor in the band (zero when unknown)
};

struct ComparisonStats {
  Comparison comparison;
  std::vector<BandStats> bands;  // one per latitude band, south to north
  ErrorFigures overall;
  uint64_t codesAvailable = 0;  // codes `scheme` defines
  uint64_t codesUsed = 0;
  IntrinsicError intrinsic;     // over the sphere
  bool intrinsicKnown = false;  // scheme_geometry.h knows the scheme's cells
};

// An equirectangular picture over the sphere: width = 2 x height, row 0 at the +Y pole
// (latitude 90) down to -90 at the bottom, column 0 at longitude -180 (the -X seam) increasing
// to the right through 0 (+X) and 90 (+Z). Pixels are equal steps of latitude and longitude.
inline constexpr const char* kEquirectangularNote =
    "Equirectangular, width = 2 x height: the +Y pole (latitude 90) along the top edge, -90 along "
    "the bottom; longitude -180 (-X) at the left edge increasing to the right (0 = +X, 90 = +Z).";
struct ImageChannel {
  std::string name;           // e.g. "fs264-nearest.error_deg", "photon_density"
  std::vector<float> pixels;  // width * height, row-major, top row first
};
struct ErrorImage {
  int width = 0;
  int height = 0;
  std::vector<ImageChannel> channels;
};
// The channel name of a comparison's mean error: its label with '.' for spaces, then
// ".error_deg" ("stored.legacy-edge.error_deg"). Pixels where no photon landed hold 0.
std::string errorChannelName(const Comparison& c);
// Photons per steradian.
inline constexpr const char* kDensityChannel = "photon_density";

// The pixel (row * width + column) of a unit direction, for an image of that height.
size_t imagePixel(Vec3 unit, int height);
// Solid angle of one pixel of image row `row`, steradians.
double pixelSolidAngle(int row, int height);

struct StatsOptions {
  ReadOptions read;
  LatitudeBands bands = LatitudeBands::uniform(10);
  std::vector<DirectionScheme> against = {DirectionScheme::legacy, DirectionScheme::fs264};
  LegacyDecode legacyDecode = LegacyDecode::centre;  // how legacy codes are read (no truth)
  RingEncoder encoder = RingEncoder::nearest;        // how FS264 codes are made
  std::optional<SceneModel> truth;
  const ExactDirections* exact = nullptr;  // instead of `truth`: the map's exact-direction file
  bool surface = true;                     // sections to include
  bool media = true;
  int imageHeight = 0;  // > 0: also fill StatsReport::image (each comparison, then density)
};

struct StatsReport {
  std::string path;
  MapLayout layout;
  LatitudeBands bands;
  std::string reference;  // "truth", "exact", or the coder that decoded the map's codes
  uint64_t surface = 0;   // photons read per included section
  uint64_t media = 0;
  uint64_t measured = 0;       // photons in every figure (all read, less those excluded)
  uint64_t distinctCodes = 0;  // distinct stored codes
  // Codes the scheme never writes (legacy's outside POV-Ray's range, oct24's from 4095^2 up),
  // decoded as legacy.h and octahedral.h say.
  uint64_t undefinedCodes = 0;
  uint64_t distinctUndefinedCodes = 0;  // of distinctCodes, how many are such codes
  // Shannon entropy of the stored codes, bits per photon: -sum p log2 p over the code histogram.
  double entropyBits = 0;
  double entropySurfaceBits = 0;
  double entropyMediaBits = 0;
  // Photons the truth model could not explain, by reason, in enum order; only non-zero ones.
  std::vector<std::pair<Unexplained, uint64_t>> excluded;
  std::vector<ComparisonStats> comparisons;
  std::optional<ErrorImage> image;
};

// Each codec's intrinsic error (degrees) at every pixel's centre direction: the angle to
// decode(encode(direction)). Channels "<codec name>.error_deg".
ErrorImage intrinsicErrorImage(const std::vector<const DirectionCodec*>& codecs, int height);

// Reads the map once. Errors: the reader's, a compared codec missing from the registry, or an
// exact file that does not belong to the map (ExactMatch's).
Result<StatsReport> mapStats(const std::string& path, const StatsOptions& options);

// The registry name of the coder of scheme s under those options: legacy-centre/legacy-edge,
// fs264-nearest/fs264-seed.
std::string coderName(DirectionScheme s, LegacyDecode legacyDecode, RingEncoder encoder);

// Shannon entropy in bits per item of a histogram.
double entropyBits(const std::vector<uint64_t>& histogram);

}  // namespace povcodec
