// What `povcodec render` computes: the photon light POV-Ray's surface gather would put on a
// receiver (receiver.h), once with every photon's exact direction from the scene model and once
// per codec, so the difference is what the codec's direction precision changes in the picture.
//
// Per pixel (photon_gather.h has the details and POV-Ray's sources):
//   E = sum over the gathered photons of  flux_i x surfacePhotonWeight(n, N, d_i)  /  (pi r^2)
// flux the photon's RGBE colour decoded (docs/format.md) and reduced to luminance (Rec. 709
// weights: POV-Ray weighs R, G and B alike, so this is the luminance of its RGB estimate), for a
// receiver of diffuse 1, brilliance 1 and a white pigment. The gathered photons and r come from the
// locations alone and are shared by every direction set.
//
// Which directions per codec: each codec encoding the exact truth direction, decoded ("fresh" in
// stats.h): what a POV-Ray built with that codec would have stored and read back. For
// legacy-edge this is exactly what stock POV-Ray shows with the map: encoding the truth
// reproduces every stored legacy byte of the bundled scenes (docs/format.md; LoadReport counts it
// for the map at hand). Transcoding the stored legacy codes instead would stack FS264's error on
// top of legacy's and answer a different question ("what does converting my old map give").
//
// Memory: the surface photons are held in memory; renderPeakBytes counts what, per photon and
// per phase, and loadRenderPhotons's `check` is given that count (with the map's layout) before
// anything is read, so a map that would not fit is refused instead of failing part way. Media
// photons are not gathered (surface photons only).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "povcodec/codec.h"
#include "povcodec/error.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/render/photon_gather.h"
#include "povcodec/render/receiver.h"
#include "povcodec/render/scene_model.h"

namespace povcodec {

// The peak memory of a render, in bytes: `surface` photons, `codecs` codecs, `mediaExact` media
// photons' exact directions (0 without an exact-direction file) and `pixels` pixels. Per surface
// photon, by phase (irradiance.cpp keeps them in this order, freeing each phase's scratch):
//   reading:    the 20-byte record, location 12, flux 8, truth direction 24, 2 bytes of flags
//               = 66
//   decoding:   location, flux, truth + one 24-byte direction per codec (the records freed)
//               = 44 + 24 x codecs
//   rendering:  the same + the kd-tree node (location 12, index 4, axis 4) = 64 + 24 x codecs
// and with an exact-direction file (exact = true) its 24 bytes a photon (surface and media) held
// through reading and decoding. Per pixel: one double per set (truth + codecs), the gather
// count (4) and radius (8), and the EXR's float copy of its 2 x sets + 1 channels.
struct RenderMemory {
  uint64_t bytes = 0;      // the peak
  uint64_t perPhoton = 0;  // of it, per surface photon
};
RenderMemory renderPeakBytes(uint64_t surface, size_t codecs, bool exact, uint64_t mediaExact,
                             uint64_t pixels);

// Rec. 709 luminance of an RGB flux.
inline double luminance(double r, double g, double b) {
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

// Not "DirectionSet": that is direction_sets.h's enum, and one name for two types in two files
// (an ODR violation) let the linker give std::vector of these the enum vector's destructor,
// which leaked every element's directions (LeakSanitizer found it in the clang build).
struct PhotonDirections {
  std::string name;              // "truth" or a codec's registry name
  std::vector<Vec3> directions;  // one unit direction per photon
};

using LayoutCheck = std::function<Result<void>(const MapLayout&)>;

struct RenderPhotons {
  std::vector<std::array<float, 3>> locations;
  std::vector<double> flux;  // luminance
  PhotonDirections truth;    // name "truth"
  std::vector<PhotonDirections> codecs;
  // The locations are a map's surface records in file order, a kd-tree POV-Ray built (its
  // check passed) with none left out: the render searches that tree as POV-Ray does
  // (PhotonTree::mapOrder). False: an exact tree is built over them.
  bool mapOrder = false;
};

struct LoadReport {
  MapLayout layout;
  uint64_t surface = 0;  // surface photons read
  uint64_t used = 0;     // those the truth model explains: the ones rendered
  std::vector<std::pair<Unexplained, uint64_t>> excluded;  // by reason, non-zero only
  // Legacy maps: photons whose stored code equals the legacy encoding of their truth direction
  // (all of them for a map POV-Ray wrote of a scene the model describes).
  uint64_t storedMatchesFresh = 0;
  // The surface section's kd-tree check (format/kd_tree_check.h): whether the records are the
  // tree POV-Ray built, which the render then searches (RenderPhotons::mapOrder).
  bool mapTree = false;
};

// Reads the map's surface photons and gives each its exact direction under `truth` and each
// codec's fresh encode of it, decoded. Photons the model cannot explain are left out (counted in
// the report). Errors: the reader's; `check`'s, called with the layout at open before anything
// is read (the caller's memory check: renderPeakBytes against what the process may use).
// `threads` (0: every core) share out the per-photon work; the result does not depend on it.
Result<RenderPhotons> loadRenderPhotons(const std::string& path, const ReadOptions& read,
                                        const SceneModel& truth,
                                        const std::vector<const DirectionCodec*>& codecs,
                                        LoadReport* report = nullptr, int threads = 0,
                                        const LayoutCheck& check = {});
// The same with the exact directions of the map's exact-direction file as the truth (any
// scene; none excluded). The file must belong to the map (exact_file.h's ExactMatch), else the
// error says so and nothing is rendered.
Result<RenderPhotons> loadRenderPhotons(const std::string& path, const ReadOptions& read,
                                        const ExactDirections& exact,
                                        const std::vector<const DirectionCodec*>& codecs,
                                        LoadReport* report = nullptr, int threads = 0,
                                        const LayoutCheck& check = {});

// Synthetic photons (tests): the codecs' directions are each codec's fresh encode of `truth`.
RenderPhotons makeRenderPhotons(std::vector<std::array<float, 3>> locations,
                                std::vector<double> flux, std::vector<Vec3> truth,
                                const std::vector<const DirectionCodec*>& codecs, int threads = 0);

struct RenderOptions {
  int width = 200;
  int height = 200;
  GatherSettings gather;
  int threads = 0;  // 0: every core (std::thread::hardware_concurrency)
  // Gather from an exact tree even where the photons are the map's own tree (render
  // --gather-tree exact): the gather POV-Ray means to do, not the one it does.
  bool exactTree = false;
  // Called as rows finish (rows done, rows in all), one call at a time, from whichever thread
  // finished the row: render's progress bar.
  std::function<void(int, int)> rowsDone;
};

// A codec's estimate against the truth's, over the lit pixels (at least one photon gathered),
// each relative to the truth's mean over them.
struct ChannelFigures {
  std::string name;
  double rmseRelative = 0;  // sqrt(mean((codec - truth)^2)) / mean(truth)
  double maxRelative = 0;   // max |codec - truth| / mean(truth)
  double biasRelative = 0;  // mean(codec - truth) / mean(truth)
};

struct IrradianceImage {
  int width = 0, height = 0;
  double baseRadius = 0;               // minGatherRad used (given or automatic)
  bool mapTree = false;                // searched the map's own kd-tree (PhotonTree::mapOrder)
  int threads = 1;                     // threads used (the pixels do not depend on it)
  std::vector<PhotonDirections> sets;  // names only (directions empty): truth, then codecs
  // estimates[k][row * width + column], k as in `sets`.
  std::vector<std::vector<double>> estimates;
  std::vector<uint32_t> gathered;  // photons gathered per pixel
  std::vector<double> radius;      // r per pixel (0 where nothing was gathered)
  uint64_t litPixels = 0;
  double truthMean = 0;                 // over the lit pixels
  std::vector<ChannelFigures> figures;  // one per codec, in order
};

// Renders the receiver; every pixel independent (rows shared out over threads), so the result is
// bit-identical for any thread count. `receiver` must pass checkReceiver.
IrradianceImage renderIrradiance(const RenderPhotons& photons, const Receiver& receiver,
                                 const RenderOptions& options);

// Channel names: "<set>.Y" for the estimate, "<codec>.error.Y" for codec - truth (OpenEXR's
// layer.channel convention, so viewers show each as a grey layer), plus these two.
inline constexpr const char* kGatheredChannel = "gather.count";
inline constexpr const char* kRadiusChannel = "gather.radius";
std::string estimateChannelName(const std::string& set);
std::string codecErrorChannelName(const std::string& codec);

}  // namespace povcodec
