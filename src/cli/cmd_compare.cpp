// povcodec compare A B: the same photons? Exit 0 when identical but for directions within the
// tolerance (--max-angle, by default the two schemes' worst cases together), 1 when not, 3 on
// bad input (see compare.h).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "commands.h"
#include "options.h"
#include "povcodec/analysis/compare.h"

namespace povcodec::cli {

namespace {

struct CompareFlags {
  std::string a, b;
  std::optional<double> maxAngle;  // unset: reencodeTolerance of the two maps' schemes
  Format format = Format::table;
  BandChoice bands = BandChoice::ten;
  ReadFlags read;                // --from, --endian: both maps
  std::string fromA, fromB;      // --from-a, --from-b: one map, over --from
  std::string endianA, endianB;  // --endian-a, --endian-b
  LegacyDecode legacyDecode = LegacyDecode::centre;
};

std::string fixed(double v, int digits = 4) {
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", digits, v);
  return s;
}

ReadFlags side(const CompareFlags& f, const std::string& from, const std::string& endian) {
  ReadFlags r = f.read;
  if (!from.empty()) r.from = from;
  if (!endian.empty()) r.endian = endian;
  return r;
}

// The angle compare allows, and where it came from (said in every output format).
struct Tolerance {
  double deg = 0;
  std::string how;  // "--max-angle", or "legacy 2.0043 + fs264 0.5689 deg, the schemes' ..."
};

Tolerance toleranceOf(const CompareReport& r, const CompareFlags& f) {
  if (f.maxAngle) return {*f.maxAngle, "--max-angle"};
  const ReencodeTolerance t = reencodeTolerance(r.schemeA, r.schemeB, f.legacyDecode);
  return {t.deg, std::string(schemeName(r.schemeA)) + " " + fixed(t.aDeg) + " + " +
                     std::string(schemeName(r.schemeB)) + " " + fixed(t.bDeg) +
                     " deg, the two schemes' exact worst cases (a re-encode moves no direction "
                     "further)"};
}

// The outcome: same (exit 0) or not, and the verdict line that says why. Same photons (counts,
// locations, colours, info bytes) and same directions (every decoded direction equal) are told
// apart: a conversion is the same photons with directions moved within the tolerance.
struct Verdict {
  bool samePhotons = false;
  bool sameDirections = false;
  bool withinTolerance = false;
  bool same = false;
  std::string text;
};

Verdict verdictOf(const CompareReport& r, const Tolerance& tolerance) {
  const double maxAngle = tolerance.deg;
  const bool bytesSame = r.samePhotons() && r.coloursDiffer == 0 && r.infoDiffer == 0;
  const bool anglesOk = r.samePhotons() && r.overall.maxDeg <= maxAngle;
  Verdict v;
  v.samePhotons = bytesSame;
  v.sameDirections = r.samePhotons() && r.overall.maxDeg == 0;
  v.withinTolerance = anglesOk;
  v.same = bytesSame && anglesOk;
  if (!r.sameCounts)
    v.text = "different photon counts";
  else if (r.locationsDiffer)
    v.text = "not the same photons in the same order";
  else if (!bytesSame)
    v.text = "colours or info bytes differ";
  else if (!anglesOk)
    v.text = "directions differ by more than " + fixed(maxAngle) + " degrees";
  else if (v.sameDirections)
    v.text = "same photons, same directions";
  else
    v.text = "same photons; directions within " + fixed(maxAngle) + " degrees";
  return v;
}

void printJson(const CompareReport& r, const CompareFlags& f, const LatitudeBands& bands,
               const Tolerance& tolerance, const Verdict& v, std::ostream& out) {
  nlohmann::ordered_json j;
  j["format_version"] = 1;
  j["a"] = {{"path", f.a},
            {"scheme", schemeName(r.schemeA)},
            {"surface", r.surfaceA},
            {"media", r.mediaA}};
  j["b"] = {{"path", f.b},
            {"scheme", schemeName(r.schemeB)},
            {"surface", r.surfaceB},
            {"media", r.mediaB}};
  j["same_counts"] = r.sameCounts;
  j["locations_differ"] = r.locationsDiffer;
  j["colours_differ"] = r.coloursDiffer;
  j["info_differ"] = r.infoDiffer;
  j["codes_differ"] = r.codesDiffer;
  j["tolerance_deg"] = tolerance.deg;
  j["tolerance_from"] = f.maxAngle ? "--max-angle" : "schemes";
  if (r.samePhotons()) {
    // A band without photons has no angles: null, as stats has it, never 0.
    auto band = [](const ErrorFigures& e, double lo, double hi) {
      auto figure = [&e](double v) {
        return e.photons ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
      };
      return nlohmann::ordered_json{{"lat_lo_deg", lo},
                                    {"lat_hi_deg", hi},
                                    {"photons", e.photons},
                                    {"mean_deg", figure(e.meanDeg())},
                                    {"rms_deg", figure(e.rmsDeg())},
                                    {"max_deg", figure(e.maxDeg)}};
    };
    j["overall"] = band(r.overall, -90, 90);
    j["bands"] = nlohmann::ordered_json::array();
    for (size_t i = 0; i < r.bands.size(); ++i)
      j["bands"].push_back(band(r.bands[i], bands[i].loDeg, bands[i].hiDeg));
  }
  // Four answers, none standing for another: same photons (counts, locations, colours, info
  // bytes), same directions (every decoded direction equal), directions within the tolerance,
  // and the result (exit 0).
  j["same_photons"] = v.samePhotons;
  j["same_directions"] = v.sameDirections;
  j["within_tolerance"] = v.withinTolerance;
  j["same"] = v.same;
  j["verdict"] = v.text;
  out << j.dump(2) << "\n";
}

// A row per band and one for all, each with the two maps' paths (so the rows of several
// comparisons can be put together); a band without photons has empty figures, never 0.
void printCsv(const CompareReport& r, const CompareFlags& f, const LatitudeBands& bands,
              std::ostream& out) {
  out << "a,b,scope,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg\n";
  if (!r.samePhotons()) return;
  const std::string paths = csvField(f.a) + "," + csvField(f.b) + ",";
  auto row = [&](const char* scope, double lo, double hi, const ErrorFigures& e) {
    out << paths << scope << "," << lo << "," << hi << "," << e.photons << ",";
    if (e.photons)
      out << fixed(e.meanDeg(), 6) << "," << fixed(e.rmsDeg(), 6) << "," << fixed(e.maxDeg, 6);
    else
      out << ",,";
    out << "\n";
  };
  for (size_t i = 0; i < r.bands.size(); ++i)
    row("band", bands[i].loDeg, bands[i].hiDeg, r.bands[i]);
  row("all", -90, 90, r.overall);
}

// The angles by latitude band, bands without photons left out, then all of them.
void printAngleTable(const CompareReport& r, const LatitudeBands& bands, std::ostream& out) {
  char line[128];
  auto row = [&](const char* range, const ErrorFigures& e) {
    std::snprintf(line, sizeof line, "%-16s %9llu %9.4f %9.4f %9.4f\n", range,
                  static_cast<unsigned long long>(e.photons), e.meanDeg(), e.rmsDeg(), e.maxDeg);
    out << line;
  };
  std::snprintf(line, sizeof line, "%-16s %9s %9s %9s %9s\n", "latitude (deg)", "photons", "mean",
                "rms", "max");
  out << line;
  for (size_t i = 0; i < r.bands.size(); ++i) {
    if (!r.bands[i].photons) continue;
    char range[32];
    std::snprintf(range, sizeof range, "%g .. %g", bands[i].loDeg, bands[i].hiDeg);
    row(range, r.bands[i]);
  }
  row("all", r.overall);
}

void printTable(const CompareReport& r, const CompareFlags& f, const LatitudeBands& bands,
                const Tolerance& tolerance, const Verdict& v, std::ostream& out) {
  out << "A: " << f.a << " (" << schemeName(r.schemeA) << ", " << r.surfaceA << " surface + "
      << r.mediaA << " media photons)\n";
  out << "B: " << f.b << " (" << schemeName(r.schemeB) << ", " << r.surfaceB << " surface + "
      << r.mediaB << " media photons)\n";
  if (r.sameCounts) {
    auto same = [](uint64_t n) {
      return n ? std::to_string(n) + " records differ" : std::string("identical");
    };
    out << "locations: " << same(r.locationsDiffer) << "\n";
    out << "colours: " << same(r.coloursDiffer) << "\n";
    out << "info bytes: " << same(r.infoDiffer) << "\n";
  }
  if (r.samePhotons()) {
    if (r.schemeA == r.schemeB)
      out << "direction codes: " << r.codesDiffer << " of " << r.overall.photons << " differ\n";
    else
      out << "direction codes: different schemes, compared as decoded directions\n";
    printAngleTable(r, bands, out);
    out << "tolerance: " << fixed(tolerance.deg) << " deg (" << tolerance.how << ")\n";
  }
  out << "result: " << (v.same ? "same" : "different") << ": " << v.text << "\n";
}

int run(const CompareFlags& f, std::ostream& out, std::ostream& err) {
  if (f.a == "-" && f.b == "-") {
    err << "povcodec: compare: A and B cannot both be standard input; give one of them "
           "as a file (or a process substitution such as <(povcodec convert ...))\n";
    return kUsage;
  }
  CompareOptions o;
  o.a = side(f, f.fromA, f.endianA).options();
  o.b = side(f, f.fromB, f.endianB).options();
  o.legacyDecode = f.legacyDecode;
  o.bands = latitudeBands(f.bands);
  auto r = compareMaps(f.a, f.b, o);
  if (!r) {
    err << "povcodec: " << r.error().describe() << "\n";
    if (f.format == Format::json)
      out << failedInputJson({{"a", f.a}, {"b", f.b}}, r.error(), kBadInput).dump(2) << "\n";
    return kBadInput;
  }
  const Tolerance tolerance = toleranceOf(*r, f);
  const Verdict v = verdictOf(*r, tolerance);
  switch (f.format) {
    case Format::json:
      printJson(*r, f, o.bands, tolerance, v, out);
      break;
    case Format::csv:
      printCsv(*r, f, o.bands, out);
      break;
    case Format::table:
      printTable(*r, f, o.bands, tolerance, v, out);
      break;
  }
  return v.same ? kOk : kCheckFailed;
}

}  // namespace

Command setupCompare(CLI::App& root) {
  auto f = std::make_shared<CompareFlags>();
  CLI::App* app = root.add_subcommand(
      "compare",
      "Compare two maps of the same photons in the same order (e.g. a map and its conversion): "
      "bytes, and the angle between decoded directions by latitude band. Exit 0 same photons "
      "with directions within the tolerance, 1 not, 3 bad input.");
  app->add_option("a", f->a, "First map")->required();
  app->add_option("b", f->b, "Second map")->required();
  app->add_option_function<double>(
         "--max-angle", [f](double deg) { f->maxAngle = deg; },
         "Largest angle between decoded directions still counted as the same, degrees; 0: "
         "exact. Default: the exact worst cases of the two maps' schemes added (povcodec "
         "scheme prints each), the furthest a conversion between them can move a direction; "
         "the output states it")
      ->check(kFiniteNonNegative)
      ->type_name("DEG");
  addChoice(app, "--format", f->format, kFormats,
            "Output: text (for people), csv or json (data only); table, the old name of "
            "text, is still accepted",
            kFormatAliases)
      ->default_str(wordOf(kFormats, f->format));
  addChoice(app, "--bands", f->bands, kBandChoices,
            "Latitude bands: 10 or 5 degrees, or one per FS264 row")
      ->default_str(wordOf(kBandChoices, f->bands));
  addLegacyDecode(app, f->legacyDecode);
  f->read.add(app);
  const auto schemes = CLI::IsMember(schemeNames({"auto"}), CLI::ignore_case);
  const auto orders = CLI::IsMember({"auto", "little", "big"}, CLI::ignore_case);
  app->add_option("--from-a", f->fromA, "Direction scheme of A alone, over --from")
      ->transform(schemes);
  app->add_option("--from-b", f->fromB, "Direction scheme of B alone, over --from")
      ->transform(schemes);
  app->add_option("--endian-a", f->endianA, "Byte order of A alone, over --endian")
      ->transform(orders);
  app->add_option("--endian-b", f->endianB, "Byte order of B alone, over --endian")
      ->transform(orders);
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
