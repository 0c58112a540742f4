#include "povcodec/render/irradiance.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "povcodec/codecs/legacy.h"
#include "povcodec/format/kd_tree_check.h"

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

RenderMemory renderPeakBytes(uint64_t surface, size_t codecs, bool exact, uint64_t mediaExact,
                             uint64_t pixels) {
  // The phases of irradiance.h's count; sizes from the types held (PhotonRecord, float[3],
  // double, Vec3, PhotonTree's node).
  const uint64_t c = codecs, e = exact ? kExactRecordBytes : 0;
  const uint64_t reading = sizeof(PhotonRecord) + 12 + 8 + sizeof(Vec3) + 2 + e;
  const uint64_t decoding = 12 + 8 + sizeof(Vec3) * (1 + c) + e;
  const uint64_t rendering = 12 + 8 + sizeof(Vec3) * (1 + c) + PhotonTree::kNodeBytes;
  RenderMemory m;
  m.perPhoton = std::max({reading, decoding, rendering});
  const uint64_t sets = 1 + c;
  const uint64_t perPixel = 8 * sets + 4 + 8 + 4 * (2 * sets + 1) + 8;  // + toExr's difference
  m.bytes =
      surface * m.perPhoton + (exact ? mediaExact * kExactRecordBytes : 0) + pixels * perPixel;
  return m;
}

namespace {

// The truth from the scene model, or (exact set) from the map's exact-direction file.
Result<RenderPhotons> loadWithTruth(const std::string& path, const ReadOptions& read,
                                    const SceneModel* model, const ExactDirections* exact,
                                    const std::vector<const DirectionCodec*>& codecs,
                                    LoadReport* report, int threads, const LayoutCheck& check) {
  POVCODEC_ASSIGN_OR_RETURN(auto reader, MapReader::open(path, read));
  LoadReport r;
  r.layout = reader.layout();
  if (check) POVCODEC_RETURN_IF_ERROR(check(r.layout));

  // Read the surface records (media photons are not gathered here) ...
  std::optional<ExactMatch> match;
  if (exact) {
    match.emplace(*exact, reader.path());
    POVCODEC_RETURN_IF_ERROR(match->start(r.layout));
  }
  std::vector<PhotonRecord> records;
  records.reserve(r.layout.surfaceCount);
  std::vector<PhotonRecord> buffer(4096);
  for (;;) {
    POVCODEC_ASSIGN_OR_RETURN(auto chunk, reader.next(buffer));
    if (chunk.count == 0) break;
    if (match)  // media chunks too: the location CRC covers every record
      POVCODEC_RETURN_IF_ERROR(match->next(chunk, buffer));
    if (chunk.section == Section::surface)
      records.insert(records.end(), buffer.begin(), buffer.begin() + chunk.count);
  }
  if (match) POVCODEC_RETURN_IF_ERROR(match->finish());
  r.surface = records.size();
  {
    // Is the record order the tree POV-Ray built? Then the render searches it as POV-Ray does.
    KdTreeCheck tree(records.size());
    for (const PhotonRecord& rec : records) {
      float loc[3];
      photonLocation(rec, r.layout.endian, loc);
      tree.add(loc, rec.info);
    }
    r.mapTree = tree.finish().ok();
  }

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
      // The exact file's surface directions come first, in record order.
      auto d = exact ? Expected<Vec3, Unexplained>(exact->directions[i])
                     : trueDirection(*model, Vec3{loc[0], loc[1], loc[2]});
      if (!d) {
        why[i] = static_cast<int8_t>(d.error());
        continue;
      }
      directions[i] = *d;
      matches[i] = legacy && readDirectionCode(DirectionScheme::legacy, rec) ==
                                 legacyCode(legacyEncodeAngles(*d));
    }
  });

  // ... and the ones the model cannot explain left out, in order (the records freed first:
  // renderPeakBytes counts them in the reading phase only).
  records = {};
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
  why = {};
  matches = {};
  r.used = kept;
  for (int k = 0; k < 8; ++k)
    if (excluded[k]) r.excluded.emplace_back(static_cast<Unexplained>(k), excluded[k]);
  if (report) *report = r;
  auto photons = makeRenderPhotons(std::move(locations), std::move(flux), std::move(directions),
                                   codecs, threads);
  photons.mapOrder = r.mapTree && kept == n;  // a photon left out breaks the tree
  return photons;
}

}  // namespace

Result<RenderPhotons> loadRenderPhotons(const std::string& path, const ReadOptions& read,
                                        const SceneModel& truth,
                                        const std::vector<const DirectionCodec*>& codecs,
                                        LoadReport* report, int threads, const LayoutCheck& check) {
  return loadWithTruth(path, read, &truth, nullptr, codecs, report, threads, check);
}

Result<RenderPhotons> loadRenderPhotons(const std::string& path, const ReadOptions& read,
                                        const ExactDirections& exact,
                                        const std::vector<const DirectionCodec*>& codecs,
                                        LoadReport* report, int threads, const LayoutCheck& check) {
  return loadWithTruth(path, read, nullptr, &exact, codecs, report, threads, check);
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
  img.mapTree = photons.mapOrder && !options.exactTree;
  const PhotonTree tree = img.mapTree ? PhotonTree::mapOrder(photons.locations)
                                      : PhotonTree(photons.locations, threads);
  img.baseRadius = options.gather.radius > 0
                       ? options.gather.radius
                       : autoGatherRadius(tree, photons.locations, options.gather.maxCount);
  const ReceiverFrame frame = receiverFrame(receiver);

  // Rows are handed out one at a time; each pixel is computed by one thread from shared
  // read-only data into its own slots, so neither the order nor the thread count matters.
  std::atomic<int> nextRow{0};
  int finishedRows = 0;
  std::mutex progress;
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
      if (options.rowsDone) {
        std::lock_guard lock(progress);
        options.rowsDone(++finishedRows, img.height);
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

}  // namespace povcodec
