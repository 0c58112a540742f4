// povcodec stats: per-latitude angular error and code-space use of a photon map, against its
// own decoded directions (what converting costs) or against a scene's exact truth.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "commands.h"
#include "exr_image.h"
#include "options.h"
#include "povcodec/analysis/stats.h"
#include "truth_file.h"

namespace povcodec::cli {

namespace {

// --section: the photons measured.
enum class SectionChoice { all, surface, media };
const Words<SectionChoice> kSections = {{"all", SectionChoice::all},
                                        {"surface", SectionChoice::surface},
                                        {"media", SectionChoice::media}};

struct StatsFlags {
  std::string map;
  std::vector<DirectionScheme> against = {DirectionScheme::fs264, DirectionScheme::legacy};
  BandChoice bands = BandChoice::ten;
  std::string truth;
  std::string exact;
  Format format = Format::table;
  std::string exr;
  int exrHeight = 180;
  SectionChoice section = SectionChoice::all;
  ReadFlags read;
  LegacyDecode legacyDecode = LegacyDecode::centre;
  RingEncoder encoder = RingEncoder::nearest;
  std::string failAbove;
  OutputFlags output;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// --fail-above mean=DEG,max=DEG[,scheme=NAME][,scope=bands|all]: limits a regression script
// gates on, checked in every band and overall (scope=all: overall only). NAME is a
// comparison's label ("fresh fs264-nearest") or a scheme's coder name (every comparison of it).
struct Limits {
  std::optional<double> mean, max;
  std::string scheme;
  bool overallOnly = false;  // scope=all: the overall figures only, not each band
};

std::optional<Limits> parseLimits(const std::string& text, std::string* why) {
  Limits l;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t end = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, end - at);
    const size_t eq = item.find('=');
    const std::string key = item.substr(0, eq),
                      value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (key == "scheme" && !value.empty()) {
      l.scheme = value;
    } else if (key == "scope" && (value == "all" || value == "bands")) {
      l.overallOnly = value == "all";
    } else if ((key == "mean" || key == "max") && !value.empty()) {
      char* stop = nullptr;
      const double v = std::strtod(value.c_str(), &stop);
      if (*stop != 0 || !(v >= 0) || !std::isfinite(v)) {
        *why = "--fail-above: " + key + " needs a number of degrees, not '" + value + "'";
        return std::nullopt;
      }
      (key == "mean" ? l.mean : l.max) = v;
    } else {
      *why =
          "--fail-above: '" + item + "' is not mean=DEG, max=DEG, scheme=NAME or scope=bands|all";
      return std::nullopt;
    }
    at = end + 1;
  }
  if (!l.mean && !l.max) {
    *why = "--fail-above needs mean=DEG or max=DEG";
    return std::nullopt;
  }
  return l;
}

// One line per broken limit, naming the comparison, the band and the figure.
std::vector<std::string> brokenLimits(const StatsReport& r, const Limits& l) {
  std::vector<std::string> out;
  auto check = [&](const std::string& where, const ErrorFigures& e) {
    if (e.photons == 0) return;
    if (l.mean && e.meanDeg() > *l.mean)
      out.push_back(where + ": mean " + fmt("%.4f", e.meanDeg()) + " > " + fmt("%g", *l.mean) +
                    " deg");
    if (l.max && e.maxDeg > *l.max)
      out.push_back(where + ": max " + fmt("%.4f", e.maxDeg) + " > " + fmt("%g", *l.max) + " deg");
  };
  for (const ComparisonStats& c : r.comparisons) {
    const std::string label = c.comparison.label();
    if (!l.scheme.empty() && l.scheme != label && l.scheme != c.comparison.scheme) continue;
    for (size_t b = 0; !l.overallOnly && b < c.bands.size(); ++b)
      check(label + ": band " + fmt("%g", r.bands[b].loDeg) + " .. " + fmt("%g", r.bands[b].hiDeg),
            c.bands[b].error);
    check(label + ": all bands", c.overall);
  }
  return out;
}

std::string excludedText(const StatsReport& r) {
  if (r.excluded.empty()) return "none";
  std::string s;
  for (const auto& [why, n] : r.excluded) {
    if (!s.empty()) s += ", ";
    s += std::to_string(n) + " " + std::string(unexplainedName(why));
  }
  return s;
}

// --- table ----------------------------------------------------------------------------------

// What was measured against what, and how to read the columns.
void printTableHead(const StatsReport& r, const StatsFlags& f, std::ostream& out) {
  const MapLayout& l = r.layout;
  out << r.path << ": " << schemeName(l.scheme) << " map (" << f.read.schemeSource(l) << "), "
      << r.surface << " surface + " << r.media << " media photons";
  if (f.section != SectionChoice::all) out << " (--section " << wordOf(kSections, f.section) << ")";
  out << "\n";
  if (r.reference == "truth")
    out << "reference: the exact direction of each photon from " << f.truth
        << "; bands by that direction's latitude\n";
  else if (r.reference == "exact")
    out << "reference: each photon's exact direction from the exact-direction file " << f.exact
        << " (checked to belong to this map); bands by that direction's latitude; surface and "
           "media photons measured apart\n";
  else
    out << "reference: the map's own directions, decoded by " << r.reference
        << "; each row is what converting to that scheme costs, beside the scheme's intrinsic "
           "error there (the floor no converter can beat)\n";
  out << "error: angle to the reference in degrees; intr: the scheme's own error for uniform "
         "directions in the band (mean) and its exact worst case (max); bands without photons "
         "are left out here (csv and json list every band)\n";
}

// One comparison's bands that hold photons (csv and json have every band).
void printBandRows(const StatsReport& r, const ComparisonStats& c, std::ostream& out) {
  out << "\n" << c.comparison.label() << "\n";
  out << "  lat_lo  lat_hi    photons   mean_deg    rms_deg    max_deg  intr_mean   intr_max"
         "  codes_avail  codes_used\n";
  for (size_t b = 0; b < c.bands.size(); ++b) {
    const BandStats& s = c.bands[b];
    if (!s.error.photons) continue;
    char line[200];
    std::snprintf(line, sizeof line, "  %6.1f  %6.1f %10llu %10.4f %10.4f %10.4f", r.bands[b].loDeg,
                  r.bands[b].hiDeg, static_cast<unsigned long long>(s.error.photons),
                  s.error.meanDeg(), s.error.rmsDeg(), s.error.maxDeg);
    out << line;
    if (c.intrinsicKnown)
      std::snprintf(line, sizeof line, " %10.4f %10.4f", s.intrinsic.meanDeg, s.intrinsic.maxDeg);
    else
      std::snprintf(line, sizeof line, " %10s %10s", "-", "-");
    out << line;
    std::snprintf(line, sizeof line, " %12llu %11llu\n",
                  static_cast<unsigned long long>(s.codesAvailable),
                  static_cast<unsigned long long>(s.codesUsed));
    out << line;
  }
}

// Each comparison's overall figures, one line each, labels aligned.
void printOverall(const StatsReport& r, std::ostream& out) {
  size_t width = 0;
  for (const ComparisonStats& c : r.comparisons)
    width = std::max(width, c.comparison.label().size());
  for (const ComparisonStats& c : r.comparisons) {
    std::string label = c.comparison.label();
    label.resize(width, ' ');
    // No photons: no figures (not zeros, which would read as perfect).
    auto figure = [&](double v) { return c.overall.photons ? fmt("%.4f", v) : std::string("-"); };
    out << "  " << label << "  mean " << figure(c.overall.meanDeg()) << "  rms "
        << figure(c.overall.rmsDeg()) << "  max " << figure(c.overall.maxDeg)
        << " deg   codes used " << c.codesUsed << " of " << c.codesAvailable << "   horizon lost "
        << c.horizon.failures() << " of " << c.horizon.directions;
    if (c.intrinsicKnown)
      out << "   intrinsic mean " << fmt("%.4f", c.intrinsic.meanDeg) << " max "
          << fmt("%.4f", c.intrinsic.maxDeg);
    out << "\n";
  }
  out << "  horizon lost: of the photons within " << fmt("%g", kHorizonBandDeg)
      << " deg of the horizon (by the reference), those put on it (y = 0) or across it\n";
  if (r.referenceOnHorizon)
    out << "  " << r.referenceOnHorizon
        << " photons' reference direction is exactly horizontal (no side of it to keep)\n";
}

// The stored codes: how many of the scheme's, their entropy, and those it never writes.
void printStoredCodes(const StatsReport& r, std::ostream& out) {
  const MapLayout& l = r.layout;
  const uint64_t defined = codesDefined(l.scheme);
  // Codes the scheme never writes are counted apart, so the share of defined codes stays a share.
  const uint64_t distinctDefined = r.distinctCodes - r.distinctUndefinedCodes;
  out << "  stored codes: " << distinctDefined << " distinct of " << defined << " the "
      << schemeName(l.scheme) << " scheme defines ("
      << fmt("%.1f", 100.0 * distinctDefined / defined) << "%; "
      << fmt(schemeCodeBits(l.scheme) > 16 ? "%.2f" : "%.1f",
             100.0 * defined / codeSpaceSize(l.scheme))
      << "% of the " << schemeCodeBits(l.scheme) << "-bit code space)";
  if (r.distinctUndefinedCodes)
    out << ", and " << r.distinctUndefinedCodes << " distinct codes it never writes";
  out << "\n";
  out << "  entropy of the stored codes: " << fmt("%.3f", r.entropyBits) << " bits per photon";
  if (r.surface && r.media)
    out << " (surface " << fmt("%.3f", r.entropySurfaceBits) << ", media "
        << fmt("%.3f", r.entropyMediaBits) << ")";
  out << "\n";
  if (r.undefinedCodes)
    out << "  " << r.undefinedCodes << " photons hold "
        << (l.scheme == DirectionScheme::oct24
                ? "oct24 codes above the last direction (decoded as +X, as octahedral.h "
                  "documents)\n"
                : "legacy codes POV-Ray never writes (decoded as legacy.h documents)\n");
}

void printTable(const StatsReport& r, const StatsFlags& f, std::ostream& out) {
  printTableHead(r, f, out);
  for (const ComparisonStats& c : r.comparisons) printBandRows(r, c, out);
  out << "\nsummary: " << r.measured << " photons measured; excluded: " << excludedText(r) << "\n";
  printOverall(r, out);
  printStoredCodes(r, out);
}

// --- csv and json -----------------------------------------------------------------------------

// The photons a comparison's rows cover: one section (exact files), else what --section chose.
std::string sectionOf(const Comparison& c, const StatsFlags& f) {
  return c.section.empty() ? wordOf(kSections, f.section) : c.section;
}

void printCsv(const StatsReport& r, const StatsFlags& f, std::ostream& out) {
  // The map's path first, as in info's and compare's CSVs: several maps' rows can be joined.
  out << "path,scheme,measure,source,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg,"
         "codes_available,codes_used,intrinsic_mean_deg,intrinsic_max_deg,section\n";
  const std::string path = csvField(r.path);
  for (const ComparisonStats& c : r.comparisons)
    for (size_t b = 0; b < c.bands.size(); ++b) {
      const BandStats& s = c.bands[b];
      out << path << "," << c.comparison.scheme << "," << measureName(c.comparison.measure) << ","
          << c.comparison.source << "," << fmt("%.6f", r.bands[b].loDeg) << ","
          << fmt("%.6f", r.bands[b].hiDeg) << "," << s.error.photons << ",";
      // No photons: no error figures (empty fields, not zeros that would read as perfect).
      if (s.error.photons)
        out << fmt("%.6f", s.error.meanDeg()) << "," << fmt("%.6f", s.error.rmsDeg()) << ","
            << fmt("%.6f", s.error.maxDeg);
      else
        out << ",,";
      out << "," << s.codesAvailable << "," << s.codesUsed << ",";
      if (c.intrinsicKnown)
        out << fmt("%.6f", s.intrinsic.meanDeg) << "," << fmt("%.6f", s.intrinsic.maxDeg);
      else
        out << ",";
      out << "," << sectionOf(c.comparison, f) << "\n";
    }
}

nlohmann::ordered_json figures(const ErrorFigures& e) {
  nlohmann::ordered_json j;
  j["photons"] = e.photons;
  if (e.photons) {
    j["mean_deg"] = e.meanDeg();
    j["rms_deg"] = e.rmsDeg();
    j["max_deg"] = e.maxDeg;
  } else {
    j["mean_deg"] = nullptr;
    j["rms_deg"] = nullptr;
    j["max_deg"] = nullptr;
  }
  return j;
}

// What was compared: the same three keys head every band row and every summary comparison.
nlohmann::ordered_json comparisonJson(const Comparison& c) {
  nlohmann::ordered_json j;
  j["scheme"] = c.scheme;
  j["measure"] = measureName(c.measure);
  j["source"] = c.source;
  return j;
}

// The scheme's own floor, null when the truth does not give it.
nlohmann::ordered_json intrinsicJson(bool known, const IntrinsicError& e) {
  nlohmann::ordered_json j;
  j["intrinsic_mean_deg"] = known ? nlohmann::ordered_json(e.meanDeg) : nullptr;
  j["intrinsic_max_deg"] = known ? nlohmann::ordered_json(e.maxDeg) : nullptr;
  return j;
}

void printJson(const StatsReport& r, const StatsFlags& f, std::ostream& out) {
  using json = nlohmann::ordered_json;
  json j;
  j["format_version"] = 1;
  j["map"] = r.path;
  j["scheme"] = schemeName(r.layout.scheme);
  j["scheme_source"] = f.read.schemeSource(r.layout);
  j["reference"] = r.reference;
  j["truth"] = f.truth.empty() ? json(nullptr) : json(f.truth);
  j["exact"] = f.exact.empty() ? json(nullptr) : json(f.exact);
  j["bands"] = wordOf(kBandChoices, f.bands);
  j["section"] = wordOf(kSections, f.section);
  json rows = json::array();
  for (const ComparisonStats& c : r.comparisons)
    for (size_t b = 0; b < c.bands.size(); ++b) {
      const BandStats& s = c.bands[b];
      json row = comparisonJson(c.comparison);
      row["lat_lo_deg"] = r.bands[b].loDeg;
      row["lat_hi_deg"] = r.bands[b].hiDeg;
      row.update(figures(s.error));
      row["codes_available"] = s.codesAvailable;
      row["codes_used"] = s.codesUsed;
      row.update(intrinsicJson(c.intrinsicKnown, s.intrinsic));
      row["section"] = sectionOf(c.comparison, f);
      rows.push_back(row);
    }
  j["rows"] = rows;

  json summary;
  summary["format_version"] = 1;
  summary["photons_surface"] = r.surface;
  summary["photons_media"] = r.media;
  summary["photons_measured"] = r.measured;
  summary["photons_reference_on_horizon"] = r.referenceOnHorizon;
  json excluded = json::object();
  for (const auto& [why, n] : r.excluded) excluded[std::string(unexplainedName(why))] = n;
  summary["photons_excluded"] = excluded;
  json comparisons = json::array();
  for (const ComparisonStats& c : r.comparisons) {
    json x;
    x["label"] = c.comparison.label();
    x.update(comparisonJson(c.comparison));
    x.update(figures(c.overall));
    x["codes_defined"] = c.codesAvailable;
    x["codes_used"] = c.codesUsed;
    x["horizon_photons"] = c.horizon.directions;
    x["horizon_lost"] = c.horizon.failures();
    x.update(intrinsicJson(c.intrinsicKnown, c.intrinsic));
    x["section"] = sectionOf(c.comparison, f);
    comparisons.push_back(x);
  }
  summary["comparisons"] = comparisons;
  summary["distinct_codes"] = r.distinctCodes;
  summary["codes_defined"] = codesDefined(r.layout.scheme);
  summary["entropy_bits_per_photon"] = r.entropyBits;
  summary["entropy_surface_bits"] = r.entropySurfaceBits;
  summary["entropy_media_bits"] = r.entropyMediaBits;
  summary["undefined_legacy_codes"] = r.undefinedCodes;
  summary["distinct_undefined_codes"] = r.distinctUndefinedCodes;
  j["summary"] = summary;
  out << j.dump(2) << "\n";
}

// The analysis the flags ask for; false (with the line on err) when a file given cannot be read.
bool statsOptions(const StatsFlags& f, StatsOptions* o, std::optional<ExactDirections>* exact,
                  std::ostream& err) {
  o->read = f.read.options();
  o->legacyDecode = f.legacyDecode;
  o->encoder = f.encoder;
  o->against = f.against;
  o->bands = latitudeBands(f.bands);
  o->surface = f.section != SectionChoice::media;
  o->media = f.section != SectionChoice::surface;
  if (!f.exr.empty()) o->imageHeight = f.exrHeight;
  if (!f.truth.empty()) {
    auto model = readTruthFile(f.truth);
    if (!model) {
      err << "povcodec: " << model.error().describe() << "\n";
      return false;
    }
    o->truth = *model;
  }
  if (!f.exact.empty()) {
    if (!readExactOption(f.exact, exact, err)) return false;
    o->exact = &**exact;
  }
  return true;
}

Result<void> writeErrorImage(const StatsReport& report, const StatsFlags& f) {
  const ErrorImage& img = *report.image;
  ExrImage exr{img.width, img.height, {}, {}};
  for (const ImageChannel& c : img.channels) exr.channels.push_back({c.name, c.pixels});
  exr.attributes = {{"povcodec.map", f.map},
                    {"povcodec.reference", report.reference},
                    {"povcodec.content",
                     "per pixel: each comparison's mean angular error in degrees (0 where no "
                     "photon), and photon_density in photons per steradian; pixels by the "
                     "reference direction"},
                    {"povcodec.projection", kEquirectangularNote}};
  return writeExr(f.exr, exr, f.output.rules({f.map, f.truth, f.exact}));
}

// --fail-above: exit 1 with a line per broken limit, 2 when no comparison has the name given.
int checkLimits(const StatsReport& report, const Limits& limits, const StatsFlags& f,
                std::ostream& err) {
  const auto broken = brokenLimits(report, limits);
  bool matched = limits.scheme.empty();
  for (const ComparisonStats& c : report.comparisons)
    matched |= c.comparison.label() == limits.scheme || c.comparison.scheme == limits.scheme;
  if (!matched) {
    err << "povcodec: --fail-above: no comparison is named '" << limits.scheme << "'\n";
    return kUsage;
  }
  for (const auto& line : broken) err << "povcodec: " << f.map << ": " << line << "\n";
  return broken.empty() ? kOk : kCheckFailed;
}

int run(const StatsFlags& f, std::ostream& out, std::ostream& err) {
  std::optional<Limits> limits;
  if (!f.failAbove.empty()) {
    std::string why;
    limits = parseLimits(f.failAbove, &why);
    if (!limits) {
      err << "povcodec: " << why << "\n";
      return kUsage;
    }
  }
  StatsOptions o;
  std::optional<ExactDirections> exact;
  if (!statsOptions(f, &o, &exact, err)) return kBadInput;
  auto report = mapStats(f.map, o);
  if (!report) {
    err << "povcodec: " << report.error().describe() << "\n";
    if (f.format == Format::json)
      out << failedInputJson({{"map", f.map}}, report.error(), kBadInput).dump(2) << "\n";
    return kBadInput;
  }
  switch (f.format) {
    case Format::csv:
      printCsv(*report, f, out);
      break;
    case Format::json:
      printJson(*report, f, out);
      break;
    case Format::table:
      printTable(*report, f, out);
      break;
  }
  if (report->image) {
    if (auto ok = writeErrorImage(*report, f); !ok) {
      err << "povcodec: " << ok.error().describe() << "\n";
      return kBadInput;
    }
  }
  return limits ? checkLimits(*report, *limits, f, err) : kOk;
}

}  // namespace

Command setupStats(CLI::App& root) {
  auto f = std::make_shared<StatsFlags>();
  CLI::App* app = root.add_subcommand(
      "stats",
      "Angular error and code use of a map's photon directions by latitude band: against the "
      "map's own decoded directions (what converting to each scheme costs, beside the scheme's "
      "intrinsic error), or with --truth or --exact against each photon's exact direction "
      "(stored, transcoded, and a fresh encode of the truth)");
  app->add_option("map", f->map, "Photon map ('-' for standard input)")->required();
  addChoice(app, "--against", f->against, kSchemeWords,
            "Schemes to compare (default: fs264 legacy)")
      ->expected(1, 2);
  addChoice(app, "--bands", f->bands, kBandChoices,
            "Latitude bands: 10 or 5 degrees, or rows (one per FS264 row)")
      ->default_str(wordOf(kBandChoices, f->bands));
  app->add_option("--truth", f->truth,
                  "Scene truth file (scenes/NAME.truth.json): compare with each photon's exact "
                  "direction; photons the scene model cannot explain are counted and left out")
      ->type_name("FILE");
  app->add_option("--exact", f->exact,
                  "Exact-direction file of this map (POV-Ray's save_exact; format in "
                  "docs/format.md): compare with each photon's exact direction, any scene, surface "
                  "and media photons apart (labels 'surface ...', 'media ...'); a file of another "
                  "map is refused (exit 3)")
      ->excludes(app->get_option("--truth"))
      ->type_name("FILE");
  addChoice(app, "--format", f->format, kFormats,
            "text (for reading), csv (one line per scheme and band) or json; csv and "
            "json put nothing but data on stdout; table, the old name of text, is still accepted",
            kFormatAliases)
      ->default_str(wordOf(kFormats, f->format));
  app->add_option("--exr", f->exr,
                  std::string("Also write an OpenEXR image: per comparison the mean error in "
                              "degrees (LABEL.error_deg), and photon_density (photons per "
                              "steradian), pixels by the reference direction. ") +
                      kEquirectangularNote)
      ->type_name("FILE");
  app->add_option("--exr-height", f->exrHeight, "Image height in pixels (width is twice it)")
      ->check(CLI::Range(2, 8192))
      ->capture_default_str();
  addChoice(app, "--section", f->section, kSections, "Photons to include: all, surface or media")
      ->default_str(wordOf(kSections, f->section));
  app->add_option("--fail-above", f->failAbove,
                  "mean=DEG,max=DEG[,scheme=NAME][,scope=bands|all]: exit 1, naming the band and "
                  "figure, when any band's or the overall mean or max error exceeds the limit "
                  "(scope=all: the overall figures only); NAME is a comparison label as printed "
                  "(e.g. 'fresh fs264-nearest') or a coder name")
      ->type_name("LIMITS");
  f->read.add(app);
  addLegacyDecode(app, f->legacyDecode);
  addEncoder(app, f->encoder);
  f->output.add(app);
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
