// povcodec compare A B: the same photons? Exit 0 when identical but for directions within
// --max-angle, 1 when not, 3 on bad input (see compare.h).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

#include "commands.h"
#include "options.h"
#include "povcodec/analysis/compare.h"

namespace povcodec::cli {

namespace {

struct CompareFlags {
  std::string a, b;
  double maxAngle = 0;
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

// The outcome: same (exit 0) or not, and the verdict line that says why.
struct Verdict {
  bool same = false;
  std::string text;
};

Verdict verdictOf(const CompareReport& r, double maxAngle) {
  const bool bytesSame = r.samePhotons() && r.coloursDiffer == 0 && r.infoDiffer == 0;
  const bool anglesOk = r.samePhotons() && r.overall.maxDeg <= maxAngle;
  Verdict v{bytesSame && anglesOk, {}};
  if (!r.sameCounts)
    v.text = "different photon counts";
  else if (r.locationsDiffer)
    v.text = "not the same photons in the same order";
  else if (!bytesSame)
    v.text = "colours or info bytes differ";
  else if (!anglesOk)
    v.text = "directions differ by more than " + fixed(maxAngle) + " degrees";
  else
    v.text = "same photons; directions within " + fixed(maxAngle) + " degrees";
  return v;
}

void printJson(const CompareReport& r, const CompareFlags& f, const LatitudeBands& bands,
               const Verdict& v, std::ostream& out) {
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
  j["max_angle_limit_deg"] = f.maxAngle;
  if (r.samePhotons()) {
    auto band = [](const ErrorFigures& e, double lo, double hi) {
      return nlohmann::ordered_json{{"lat_lo_deg", lo},      {"lat_hi_deg", hi},
                                    {"photons", e.photons},  {"mean_deg", e.meanDeg()},
                                    {"rms_deg", e.rmsDeg()}, {"max_deg", e.maxDeg}};
    };
    j["overall"] = band(r.overall, -90, 90);
    j["bands"] = nlohmann::ordered_json::array();
    for (size_t i = 0; i < r.bands.size(); ++i)
      j["bands"].push_back(band(r.bands[i], bands[i].loDeg, bands[i].hiDeg));
  }
  j["identical"] = v.same;
  j["verdict"] = v.text;
  out << j.dump(2) << "\n";
}

void printCsv(const CompareReport& r, const LatitudeBands& bands, std::ostream& out) {
  out << "scope,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg\n";
  if (!r.samePhotons()) return;
  auto row = [&out](const char* scope, double lo, double hi, const ErrorFigures& e) {
    out << scope << "," << lo << "," << hi << "," << e.photons << "," << fixed(e.meanDeg(), 6)
        << "," << fixed(e.rmsDeg(), 6) << "," << fixed(e.maxDeg, 6) << "\n";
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
                const Verdict& v, std::ostream& out) {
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
    return kBadInput;
  }
  const Verdict v = verdictOf(*r, f.maxAngle);
  switch (f.format) {
    case Format::json:
      printJson(*r, f, o.bands, v, out);
      break;
    case Format::csv:
      printCsv(*r, o.bands, out);
      break;
    case Format::table:
      printTable(*r, f, o.bands, v, out);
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
      "bytes, and the angle between decoded directions by latitude band. Exit 0 same, 1 not, 3 "
      "bad input.");
  app->add_option("a", f->a, "First map")->required();
  app->add_option("b", f->b, "Second map")->required();
  app->add_option("--max-angle", f->maxAngle,
                  "Largest angle between decoded directions still counted as the same, degrees")
      ->check(kFiniteNonNegative)
      ->capture_default_str();
  addChoice(app, "--format", f->format, kFormats, "Output format")
      ->default_str(wordOf(kFormats, f->format));
  addChoice(app, "--bands", f->bands, kBandChoices,
            "Latitude bands: 10 or 5 degrees, or one per FS264 row")
      ->default_str(wordOf(kBandChoices, f->bands));
  addLegacyDecode(app, f->legacyDecode);
  f->read.add(app);
  const auto schemes = CLI::IsMember(schemeNames({"auto"}));
  const auto orders = CLI::IsMember({"auto", "little", "big"});
  app->add_option("--from-a", f->fromA, "Direction scheme of A alone, over --from")->check(schemes);
  app->add_option("--from-b", f->fromB, "Direction scheme of B alone, over --from")->check(schemes);
  app->add_option("--endian-a", f->endianA, "Byte order of A alone, over --endian")->check(orders);
  app->add_option("--endian-b", f->endianB, "Byte order of B alone, over --endian")->check(orders);
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
