#include "povcodec/analysis/stats.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <span>

#include "povcodec/codec.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/io/work_behind.h"
#include "povcodec/io/working_memory.h"

namespace povcodec {

namespace {

// Records per read: 320 KiB of buffer, whatever the map's size, so that the loop finds in L2
// the records read(2) has just copied there.
constexpr size_t kChunkRecords = 1 << 14;

// Counts and code sets live in zeroed working memory (io/working_memory.h): huge pages, so the
// 16-bit code space's arrays cost a fault or two instead of 64 a histogram, while a 24-bit code
// space's (64 MiB of counts, 2 MiB a code set) cost only the 2 MiB pages a map's codes touch,
// where a std::vector would write them all.

// A set of codes of one scheme (16 or 24 bits).
struct CodeSet {
  WorkingArray<uint64_t> words;
  explicit CodeSet(DirectionScheme s) : words(codeSpaceSize(s) / 64) {}
  void insert(uint32_t c) { words[c >> 6] |= uint64_t{1} << (c & 63); }
  uint64_t size() const {
    uint64_t n = 0;
    for (size_t i = 0; i < words.size(); ++i) n += std::popcount(words[i]);
    return n;
  }
};

// Every code's decoded direction under one coder: a table for a 16-bit coder, shared by the
// comparisons that use it; a 24-bit coder (oct12-rtn: a 400 MB table) decodes when asked.
class Directions {
 public:
  Directions(const DirectionCodec& c, const Vec3* table) : codec_(&c), table_(table) {}
  Vec3 operator[](uint32_t code) const { return table_ ? table_[code] : codec_->decode(code); }

 private:
  const DirectionCodec* codec_;
  const Vec3* table_;
};

class DecodeCache {
 public:
  Directions of(const DirectionCodec& c) {
    if (c.bits() > 16) return {c, nullptr};
    auto [it, added] = tables_.try_emplace(c.name());
    if (added) {
      it->second = WorkingArray<Vec3>(kCodeSpace);
      for (uint32_t code = 0; code < kCodeSpace; ++code) it->second[code] = c.decode(code);
    }
    return {c, it->second.data()};
  }

 private:
  std::map<std::string, WorkingArray<Vec3>> tables_;
};

// One comparison being measured.
struct Plan {
  Comparison comparison;
  std::optional<Section> section;            // only this section's photons (exact files)
  const DirectionCodec* measured = nullptr;  // decodes (fresh: also encodes) the compared codes
  DirectionScheme measuredScheme = DirectionScheme::legacy;
  // conversion, transcoded: stored code -> compared code, by a table from a 16-bit scheme,
  // else by translateCodes with these arguments.
  std::vector<uint32_t> table;
  DirectionScheme from = DirectionScheme::legacy;
  LegacyDecode legacyDecode = LegacyDecode::centre;
  RingEncoder encoder = RingEncoder::nearest;
  std::optional<Directions> decoded;
  std::vector<ErrorFigures> bands;
  std::vector<CodeSet> usedInBand;
  std::optional<CodeSet> used;
  ErrorFigures overall;
  std::vector<double> imageSum;  // per pixel: sum of errors

  uint32_t translate(uint32_t code) const {
    if (!table.empty()) return table[code];
    uint32_t out = 0;
    translateCodes(from, measuredScheme, legacyDecode, encoder, std::span(&code, 1),
                   std::span(&out, 1));
    return out;
  }
  void setTranslation(DirectionScheme stored, LegacyDecode how, RingEncoder enc) {
    from = stored, legacyDecode = how, encoder = enc;
    table = buildTranslation(stored, measuredScheme, how, enc);
  }
};

LegacyDecode decodeOf(std::string_view legacyCoder) {
  return legacyCoder == schemeCoder(DirectionScheme::legacy, LegacyDecode::edge)
             ? LegacyDecode::edge
             : LegacyDecode::centre;
}

// The coders a scheme is read with when the truth is known: both legacy decoders (POV-Ray's own
// and the cell centre, which converters use), and the one FS264 coder.
std::vector<std::string> truthCoders(DirectionScheme s, RingEncoder encoder) {
  const SchemeInfo& row = schemeInfo(s);
  if (row.choice == CoderChoice::legacyDecode)
    return {std::string(row.coders[0]), std::string(row.coders[1])};
  return {coderName(s, LegacyDecode::centre, encoder)};
}

Result<const DirectionCodec*> codec(const std::string& name) {
  if (const DirectionCodec* c = findCodec(name)) return c;
  return fail("", "codec " + name + " is not in this build's registry");
}

// The comparisons, in the order of the table (stats.h).
Result<std::vector<Plan>> makePlans(DirectionScheme stored, const StatsOptions& o) {
  std::vector<DirectionScheme> against;
  for (DirectionScheme s : o.against)
    if (std::find(against.begin(), against.end(), s) == against.end()) against.push_back(s);

  std::vector<Plan> plans;
  std::optional<Section> section;  // of the plans being added
  auto add = [&](Measure m, const std::string& scheme, const std::string& source,
                 DirectionScheme measuredScheme) -> Result<Plan*> {
    POVCODEC_ASSIGN_OR_RETURN(auto c, codec(scheme));
    Plan& p = plans.emplace_back();
    p.comparison = {m, scheme, source, section ? std::string(sectionName(*section)) : ""};
    p.section = section;
    p.measured = c;
    p.measuredScheme = measuredScheme;
    return &p;
  };

  if (!o.truth && !o.exact) {
    const std::string source = coderName(stored, o.legacyDecode, o.encoder);
    for (DirectionScheme t : against) {
      POVCODEC_ASSIGN_OR_RETURN(
          auto p, add(Measure::conversion, coderName(t, o.legacyDecode, o.encoder), source, t));
      (p)->setTranslation(stored, o.legacyDecode, o.encoder);
    }
    return plans;
  }
  // Against a truth: one set of rows, or with an exact file one per section that has photons.
  auto addTruthPlans = [&]() -> Result<void> {
    for (const std::string& d : truthCoders(stored, o.encoder))
      POVCODEC_RETURN_IF_ERROR(add(Measure::stored, d, "", stored));
    for (DirectionScheme t : against) {
      if (t == stored) continue;
      for (const std::string& src : truthCoders(stored, o.encoder))
        for (const std::string& dst : truthCoders(t, o.encoder)) {
          POVCODEC_ASSIGN_OR_RETURN(auto p, add(Measure::transcoded, dst, src, t));
          const LegacyDecode how =
              stored == DirectionScheme::legacy ? decodeOf(src) : o.legacyDecode;
          (p)->setTranslation(stored, how, o.encoder);
        }
    }
    for (DirectionScheme t : against) {
      if (t == stored) continue;
      for (const std::string& dst : truthCoders(t, o.encoder))
        POVCODEC_RETURN_IF_ERROR(add(Measure::fresh, dst, "", t));
    }
    return {};
  };
  std::vector<std::optional<Section>> sections = {std::nullopt};
  if (o.exact) {
    sections.clear();
    if (o.surface && o.exact->surfaceCount) sections.push_back(Section::surface);
    if (o.media && o.exact->mediaCount) sections.push_back(Section::media);
  }
  for (const auto& s : sections) {
    section = s;
    POVCODEC_RETURN_IF_ERROR(addTruthPlans());
  }
  return plans;
}

}  // namespace

std::string_view measureName(Measure m) {
  switch (m) {
    case Measure::conversion:
      return "conversion";
    case Measure::stored:
      return "stored";
    case Measure::transcoded:
      return "transcoded";
    case Measure::fresh:
      return "fresh";
  }
  return "unknown";
}

std::string Comparison::label() const {
  const std::string head = section.empty() ? "" : section + " ";
  switch (measure) {
    case Measure::conversion:
      return head + scheme;
    case Measure::transcoded:
      return head + "transcoded " + scheme + " from " + source;
    default:
      return head + std::string(measureName(measure)) + " " + scheme;
  }
}

double ErrorFigures::rmsDeg() const {
  return photons ? std::sqrt(sumSqDeg / photons) : 0;
}

std::string coderName(DirectionScheme s, LegacyDecode legacyDecode, RingEncoder encoder) {
  return std::string(schemeCoder(s, legacyDecode, encoder));
}

namespace {
template <class Count>
double entropyOf(std::span<const Count> histogram) {
  uint64_t total = 0;
  for (uint64_t h : histogram) total += h;
  if (total == 0) return 0;
  double bits = 0;
  for (uint64_t h : histogram)
    if (h) {
      const double p = static_cast<double>(h) / total;
      bits -= p * std::log2(p);
    }
  return bits;
}
}  // namespace

double entropyBits(const std::vector<uint64_t>& histogram) {
  return entropyOf<uint64_t>(histogram);
}

size_t imagePixel(Vec3 u, int height) {
  const int width = 2 * height;
  const double lat = latitudeDeg(u);
  const double lng = std::atan2(u.z, u.x) * kDegPerRad;  // from +X toward +Z, docs/format.md
  const int row = std::clamp(static_cast<int>((90 - lat) / 180 * height), 0, height - 1);
  const int col = std::clamp(static_cast<int>((lng + 180) / 360 * width), 0, width - 1);
  return static_cast<size_t>(row) * width + col;
}

double pixelSolidAngle(int row, int height) {
  const double top = 90 - 180.0 * row / height, bottom = 90 - 180.0 * (row + 1) / height;
  return bandArea(bottom, top) / (2 * height);
}

std::string errorChannelName(const Comparison& c) {
  std::string name = c.label();
  std::replace(name.begin(), name.end(), ' ', '.');
  return name + ".error_deg";
}

ErrorImage intrinsicErrorImage(const std::vector<const DirectionCodec*>& codecs, int height) {
  ErrorImage img;
  img.height = height;
  img.width = 2 * height;
  const size_t pixels = size_t{2} * height * height;
  // Pixel centre directions, shared by every codec.
  std::vector<Vec3> centre(pixels);
  for (int row = 0; row < height; ++row) {
    const double lat = (90 - (row + 0.5) * 180.0 / height) / kDegPerRad;
    for (int col = 0; col < img.width; ++col) {
      const double lng = (-180 + (col + 0.5) * 360.0 / img.width) / kDegPerRad;
      centre[static_cast<size_t>(row) * img.width + col] = directionAt(lat, lng);
    }
  }
  std::vector<uint32_t> codes(pixels);
  std::vector<Vec3> decoded(pixels);
  for (const DirectionCodec* c : codecs) {
    c->encodeMany(centre, codes);
    c->decodeMany(codes, decoded);
    ImageChannel ch{c->name() + ".error_deg", std::vector<float>(pixels)};
    for (size_t i = 0; i < pixels; ++i)
      ch.pixels[i] = static_cast<float>(angleDeg(centre[i], decoded[i]));
    img.channels.push_back(std::move(ch));
  }
  return img;
}

namespace {

// One run of mapStats, in steps: the figures that need no map (prepare), the map's photons
// (countCodes without a truth, measureAgainstTruth with one), the figures of the code
// histogram, then the report.
class StatsRun {
 public:
  StatsRun(const std::string& path, const StatsOptions& o, const MapLayout& layout,
           const DirectionCodec& reference, std::vector<Plan> plans)
      : o_(o),
        stored_(layout.scheme),
        endian_(layout.endian),
        reference_(reference),
        plans_(std::move(plans)),
        pixels_(o.imageHeight > 0 ? size_t{2} * o.imageHeight * o.imageHeight : 0),
        codes_(codeSpaceSize(stored_)),
        // Photons per stored code, per section: counts fit 32 bits (a section's count is a C
        // int).
        histogram_{WorkingArray<uint32_t>(codes_), WorkingArray<uint32_t>(codes_)},
        imageCount_(pixels_, 0) {
    report_.path = path;
    report_.bands = o.bands;
    for (Plan& p : plans_) {
      p.bands.resize(o.bands.size());
      for (size_t b = 0; b < o.bands.size(); ++b) p.usedInBand.emplace_back(p.measuredScheme);
      p.used.emplace(p.measuredScheme);
      p.imageSum.assign(pixels_, 0);
    }
  }

  bool withTruth() const { return o_.truth || o_.exact; }

  // What the figures need besides the map: every compared coder's decoded codes, the codes it
  // has in each band, its intrinsic error. Without a truth nothing of it is needed before the
  // map is read, so mapStats works it out on a second thread while this one reads the map (on
  // a 10M-photon map about as long as the read; tools/bench_stats.sh); with a truth the
  // per-photon loop needs the decoded codes, so it comes first.
  void prepare() {
    for (Plan& p : plans_) p.decoded = cache_.of(*p.measured);
    cache_.of(reference_);
    for (Plan& p : plans_) {
      auto [it, added] = available_.try_emplace(p.comparison.scheme);
      if (!added) continue;
      (void)coderGeometry(p.comparison.scheme);  // built once, kept (scheme_geometry.h)
      it->second.assign(o_.bands.size(), 0);
      const uint64_t space = codeSpaceSize(p.measuredScheme);
      for (uint64_t c = 0; c < space; ++c)
        if (isDefinedCode(p.measuredScheme, static_cast<uint32_t>(c)))
          ++it->second[o_.bands.bandOf(latitudeDeg((*p.decoded)[static_cast<uint32_t>(c)]))];
    }
  }

  // Without a truth every figure follows from the codes: just count them, from a regular file
  // on two threads (MapReader::readAll), each into its own histograms, added up after. One for
  // oct24, whose 2^24-entry histograms are 64 MiB each.
  Result<void> countCodes(MapReader& reader) {
    const int workers = schemeCodeBits(stored_) > 16 ? 1 : 2;
    std::vector<WorkingArray<uint32_t>> more;  // worker 1's, by section
    if (workers > 1) more.emplace_back(codes_), more.emplace_back(codes_);
    uint64_t counted[2][2] = {};  // photons per worker and section
    POVCODEC_RETURN_IF_ERROR(reader.readAll(
        workers, kChunkRecords, [&](int w, const Chunk& c, std::span<const PhotonRecord> records) {
          const int section = c.section == Section::surface ? 0 : 1;
          if (!(section == 0 ? o_.surface : o_.media)) return;
          WorkingArray<uint32_t>& h = w == 0 ? histogram_[section] : more[section];
          counted[w][section] += records.size();
          for (const PhotonRecord& r : records) ++h[readDirectionCode(stored_, r)];
        }));
    for (size_t section = 0; section < more.size(); ++section)
      for (size_t c = 0; c < codes_; ++c) histogram_[section][c] += more[section][c];
    report_.surface = counted[0][0] + counted[1][0];
    report_.media = counted[0][1] + counted[1][1];
    return {};
  }

  // With a truth (a scene, or an exact file `match`), each photon's error against it.
  Result<void> measureAgainstTruth(MapReader& reader, ExactMatch* match) {
    std::vector<PhotonRecord> buffer(kChunkRecords);
    for (;;) {
      POVCODEC_ASSIGN_OR_RETURN(const Chunk chunk, reader.next(buffer));
      if (chunk.count == 0) return {};
      std::span<const Vec3> exact;  // the chunk's exact directions, with an exact file
      if (match) {
        // Every section: the location CRC covers both.
        POVCODEC_ASSIGN_OR_RETURN(exact, match->next(chunk, buffer));
      }
      const bool surface = chunk.section == Section::surface;
      if (!(surface ? o_.surface : o_.media)) continue;
      (surface ? report_.surface : report_.media) += chunk.count;
      WorkingArray<uint32_t>& h = histogram_[surface ? 0 : 1];
      for (size_t i = 0; i < chunk.count; ++i) {
        const PhotonRecord& r = buffer[i];
        const uint32_t code = readDirectionCode(stored_, r);
        ++h[code];
        measurePhoton(chunk.section, code, match ? exact[i] : truthOf(r));
      }
    }
  }

  // The code histogram: entropy, distinct codes, undefined codes and, without a truth, every
  // figure (each code's photons share one reference direction and one converted code).
  void addHistogramFigures() {
    const Directions reference = cache_.of(reference_);
    // The entropy of both sections together, summed here rather than from a third histogram
    // (another 64 MiB for oct24).
    const double total = static_cast<double>(report_.surface + report_.media);
    double combinedBits = 0;
    for (uint32_t c = 0; c < codes_; ++c) {
      const uint64_t n = uint64_t{histogram_[0][c]} + histogram_[1][c];
      if (!n) continue;
      combinedBits -= n / total * std::log2(n / total);
      ++report_.distinctCodes;
      if (undefinedCode(c)) {
        report_.undefinedCodes += n;
        ++report_.distinctUndefinedCodes;
      }
      if (!withTruth()) addCodeFigures(c, n, reference[c]);
    }
    report_.entropyBits = combinedBits;
  }

  StatsReport finish(const MapLayout& layout) {
    report_.layout = layout;
    if (!withTruth()) report_.measured = report_.surface + report_.media;
    report_.reference = o_.exact   ? "exact"
                        : o_.truth ? "truth"
                                   : coderName(stored_, o_.legacyDecode, o_.encoder);
    auto entropy = [&](const WorkingArray<uint32_t>& h) { return entropyOf<uint32_t>(h.span()); };
    report_.entropySurfaceBits = entropy(histogram_[0]);
    report_.entropyMediaBits = entropy(histogram_[1]);
    for (const auto& [why, n] : excluded_) report_.excluded.emplace_back(why, n);
    for (Plan& p : plans_) report_.comparisons.push_back(comparisonStats(p));
    if (pixels_) report_.image = errorImage();
    return std::move(report_);
  }

 private:
  // Codes the stored scheme's encoder never writes: legacy's outside POV-Ray's range, oct24's
  // from 4095^2 up.
  bool undefinedCode(uint32_t c) const {
    if (stored_ == DirectionScheme::legacy) return isUndefinedLegacyCode(static_cast<uint16_t>(c));
    return stored_ == DirectionScheme::oct24 && c >= kOct24CodeCount;
  }

  Expected<Vec3, Unexplained> truthOf(const PhotonRecord& r) const {
    float loc[3];
    photonLocation(r, endian_, loc);
    return trueDirection(*o_.truth, {loc[0], loc[1], loc[2]});
  }

  void measurePhoton(Section section, uint32_t code, const Expected<Vec3, Unexplained>& truth) {
    if (!truth) {
      ++excluded_[truth.error()];
      return;
    }
    ++report_.measured;
    const size_t band = o_.bands.bandOf(latitudeDeg(*truth));
    const size_t pixel = pixels_ ? imagePixel(*truth, o_.imageHeight) : 0;
    if (pixels_) imageCount_[pixel] += 1;
    for (Plan& p : plans_) {
      if (p.section && *p.section != section) continue;
      uint32_t c = code;
      if (p.comparison.measure == Measure::transcoded) c = p.translate(code);
      if (p.comparison.measure == Measure::fresh) c = p.measured->encode(*truth);
      const double err = angleDeg(*truth, (*p.decoded)[c]);
      p.bands[band].add(err);
      p.usedInBand[band].insert(c);
      p.used->insert(c);
      if (pixels_) p.imageSum[pixel] += err;
    }
  }

  // The n photons of stored code c, against its reference direction.
  void addCodeFigures(uint32_t c, uint64_t n, Vec3 ref) {
    const size_t band = o_.bands.bandOf(latitudeDeg(ref));
    const size_t pixel = pixels_ ? imagePixel(ref, o_.imageHeight) : 0;
    if (pixels_) imageCount_[pixel] += n;
    for (Plan& p : plans_) {
      const uint32_t t = p.translate(c);
      const double err = angleDeg(ref, (*p.decoded)[t]);
      p.bands[band].add(err, n);
      p.usedInBand[band].insert(t);
      p.used->insert(t);
      if (pixels_) p.imageSum[pixel] += err * n;
    }
  }

  ComparisonStats comparisonStats(const Plan& p) {
    ComparisonStats s;
    s.comparison = p.comparison;
    const CoderGeometry* g = coderGeometry(p.comparison.scheme);
    s.intrinsicKnown = g != nullptr;
    if (g) s.intrinsic = {g->meanErrorDeg, g->maxErrorDeg};
    s.codesAvailable = codesDefined(p.measuredScheme);
    s.codesUsed = p.used->size();
    for (size_t b = 0; b < o_.bands.size(); ++b) {
      BandStats bs;
      bs.error = p.bands[b];
      bs.codesAvailable = available_[p.comparison.scheme][b];
      bs.codesUsed = p.usedInBand[b].size();
      if (g) bs.intrinsic = g->inRange(o_.bands[b].loDeg, o_.bands[b].hiDeg);
      s.overall.photons += bs.error.photons;
      s.overall.sumDeg += bs.error.sumDeg;
      s.overall.sumSqDeg += bs.error.sumSqDeg;
      s.overall.maxDeg = std::max(s.overall.maxDeg, bs.error.maxDeg);
      s.bands.push_back(bs);
    }
    return s;
  }

  ErrorImage errorImage() const {
    ErrorImage img;
    img.height = o_.imageHeight;
    img.width = 2 * o_.imageHeight;
    for (const Plan& p : plans_) {
      ImageChannel c{errorChannelName(p.comparison), std::vector<float>(pixels_, 0.0f)};
      for (size_t i = 0; i < pixels_; ++i)
        if (imageCount_[i] > 0) c.pixels[i] = static_cast<float>(p.imageSum[i] / imageCount_[i]);
      img.channels.push_back(std::move(c));
    }
    ImageChannel density{kDensityChannel, std::vector<float>(pixels_)};
    for (size_t i = 0; i < pixels_; ++i)
      density.pixels[i] = static_cast<float>(
          imageCount_[i] / pixelSolidAngle(static_cast<int>(i / img.width), img.height));
    img.channels.push_back(std::move(density));
    return img;
  }

  const StatsOptions& o_;
  const DirectionScheme stored_;
  const Endian endian_;
  const DirectionCodec& reference_;
  std::vector<Plan> plans_;
  const size_t pixels_;
  const size_t codes_;
  WorkingArray<uint32_t> histogram_[2];
  std::vector<double> imageCount_;
  std::map<Unexplained, uint64_t> excluded_;
  DecodeCache cache_;
  std::map<std::string, std::vector<uint64_t>> available_;  // codes per band, per coder
  StatsReport report_;
};

}  // namespace

Result<StatsReport> mapStats(const std::string& path, const StatsOptions& o) {
  POVCODEC_ASSIGN_OR_RETURN(MapReader reader, MapReader::open(path, o.read));
  const DirectionScheme stored = reader.layout().scheme;
  auto referenceCodec = codec(coderName(stored, o.legacyDecode, o.encoder));
  if (!referenceCodec) return fail(path, referenceCodec.error().message);
  auto plans = makePlans(stored, o);
  if (!plans) return fail(path, plans.error().message);
  StatsRun run(path, o, reader.layout(), **referenceCodec, std::move(*plans));
  // Declared after all that its task uses: destroyed (joined) first on every way out.
  WorkBehind behind;
  if (run.withTruth())
    run.prepare();
  else
    behind.post([&run]() -> Result<void> {
      run.prepare();
      return {};
    });
  std::optional<ExactMatch> match;
  if (o.exact) {
    match.emplace(*o.exact, reader.path());
    POVCODEC_RETURN_IF_ERROR(match->start(reader.layout()));
  }
  if (run.withTruth())
    POVCODEC_RETURN_IF_ERROR(run.measureAgainstTruth(reader, match ? &*match : nullptr));
  else
    POVCODEC_RETURN_IF_ERROR(run.countCodes(reader));
  POVCODEC_RETURN_IF_ERROR(behind.drain());
  run.addHistogramFigures();
  if (match) POVCODEC_RETURN_IF_ERROR(match->finish());
  return run.finish(reader.layout());
}

}  // namespace povcodec
