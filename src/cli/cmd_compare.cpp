// povcodec compare A B: the same photons? Exit 0 when identical but for directions within
// --max-angle, 1 when not, 3 on bad input (see compare.h).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "options.h"
#include "povcodec/analysis/compare.h"

namespace povcodec::cli {

namespace {

struct CompareFlags {
  std::string a, b;
  double maxAngle = 0;
  std::string format = "table";
  std::string bands = "10";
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

int run(const CompareFlags& f) {
  if (f.a == "-" && f.b == "-") {
    std::cerr << "povcodec: compare: A and B cannot both be standard input; give one of them "
                 "as a file (or a process substitution such as <(povcodec convert ...))\n";
    return kUsage;
  }
  CompareOptions o;
  o.a = side(f, f.fromA, f.endianA).options();
  o.b = side(f, f.fromB, f.endianB).options();
  o.legacyDecode = f.legacyDecode;
  o.bands =
      f.bands == "rows" ? LatitudeBands::fs264Rows() : LatitudeBands::uniform(std::stod(f.bands));
  auto r = compareMaps(f.a, f.b, o);
  if (!r) {
    std::cerr << "povcodec: " << r.error().describe() << "\n";
    return kBadInput;
  }
  const bool bytesSame = r->samePhotons() && r->coloursDiffer == 0 && r->infoDiffer == 0;
  const bool anglesOk = r->samePhotons() && r->overall.maxDeg <= f.maxAngle;
  const bool ok = bytesSame && anglesOk;
  std::string verdict;
  if (!r->sameCounts)
    verdict = "different photon counts";
  else if (r->locationsDiffer)
    verdict = "not the same photons in the same order";
  else if (!bytesSame)
    verdict = "colours or info bytes differ";
  else if (!anglesOk)
    verdict = "directions differ by more than " + fixed(f.maxAngle) + " degrees";
  else
    verdict = "same photons; directions within " + fixed(f.maxAngle) + " degrees";

  if (f.format == "json") {
    nlohmann::ordered_json j;
    j["format_version"] = 1;
    j["a"] = {{"path", f.a},
              {"scheme", schemeName(r->schemeA)},
              {"surface", r->surfaceA},
              {"media", r->mediaA}};
    j["b"] = {{"path", f.b},
              {"scheme", schemeName(r->schemeB)},
              {"surface", r->surfaceB},
              {"media", r->mediaB}};
    j["same_counts"] = r->sameCounts;
    j["locations_differ"] = r->locationsDiffer;
    j["colours_differ"] = r->coloursDiffer;
    j["info_differ"] = r->infoDiffer;
    j["codes_differ"] = r->codesDiffer;
    j["max_angle_limit_deg"] = f.maxAngle;
    if (r->samePhotons()) {
      auto band = [](const ErrorFigures& e, double lo, double hi) {
        return nlohmann::ordered_json{{"lat_lo_deg", lo},      {"lat_hi_deg", hi},
                                      {"photons", e.photons},  {"mean_deg", e.meanDeg()},
                                      {"rms_deg", e.rmsDeg()}, {"max_deg", e.maxDeg}};
      };
      j["overall"] = band(r->overall, -90, 90);
      j["bands"] = nlohmann::ordered_json::array();
      for (size_t i = 0; i < r->bands.size(); ++i)
        j["bands"].push_back(band(r->bands[i], o.bands[i].loDeg, o.bands[i].hiDeg));
    }
    j["identical"] = ok;
    j["verdict"] = verdict;
    std::cout << j.dump(2) << "\n";
  } else if (f.format == "csv") {
    std::cout << "scope,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg\n";
    if (r->samePhotons()) {
      auto row = [](const char* scope, double lo, double hi, const ErrorFigures& e) {
        std::cout << scope << "," << lo << "," << hi << "," << e.photons << ","
                  << fixed(e.meanDeg(), 6) << "," << fixed(e.rmsDeg(), 6) << ","
                  << fixed(e.maxDeg, 6) << "\n";
      };
      for (size_t i = 0; i < r->bands.size(); ++i)
        row("band", o.bands[i].loDeg, o.bands[i].hiDeg, r->bands[i]);
      row("all", -90, 90, r->overall);
    }
  } else {
    std::cout << "A: " << f.a << " (" << schemeName(r->schemeA) << ", " << r->surfaceA
              << " surface + " << r->mediaA << " media photons)\n";
    std::cout << "B: " << f.b << " (" << schemeName(r->schemeB) << ", " << r->surfaceB
              << " surface + " << r->mediaB << " media photons)\n";
    if (r->sameCounts) {
      auto same = [](uint64_t n) {
        return n ? std::to_string(n) + " records differ" : std::string("identical");
      };
      std::cout << "locations: " << same(r->locationsDiffer) << "\n";
      std::cout << "colours: " << same(r->coloursDiffer) << "\n";
      std::cout << "info bytes: " << same(r->infoDiffer) << "\n";
    }
    if (r->samePhotons()) {
      if (r->schemeA == r->schemeB)
        std::cout << "direction codes: " << r->codesDiffer << " of " << r->overall.photons
                  << " differ\n";
      else
        std::cout << "direction codes: different schemes, compared as decoded directions\n";
      std::printf("%-16s %9s %9s %9s %9s\n", "latitude (deg)", "photons", "mean", "rms", "max");
      for (size_t i = 0; i < r->bands.size(); ++i) {
        const auto& e = r->bands[i];
        if (!e.photons) continue;
        char range[32];
        std::snprintf(range, sizeof range, "%g .. %g", o.bands[i].loDeg, o.bands[i].hiDeg);
        std::printf("%-16s %9llu %9.4f %9.4f %9.4f\n", range, (unsigned long long)e.photons,
                    e.meanDeg(), e.rmsDeg(), e.maxDeg);
      }
      std::printf("%-16s %9llu %9.4f %9.4f %9.4f\n", "all", (unsigned long long)r->overall.photons,
                  r->overall.meanDeg(), r->overall.rmsDeg(), r->overall.maxDeg);
      std::fflush(stdout);
    }
    std::cout << "result: " << (ok ? "same" : "different") << ": " << verdict << "\n";
  }
  return ok ? kOk : kCheckFailed;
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
  app->add_option("--format", f->format, "Output format")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  app->add_option("--bands", f->bands, "Latitude bands: 10 or 5 degrees, or one per FS264 row")
      ->check(CLI::IsMember({"10", "5", "rows"}))
      ->capture_default_str();
  addLegacyDecode(app, f->legacyDecode);
  f->read.add(app);
  const auto schemes = CLI::IsMember(schemeNames({"auto"}));
  const auto orders = CLI::IsMember({"auto", "little", "big"});
  app->add_option("--from-a", f->fromA, "Direction scheme of A alone, over --from")->check(schemes);
  app->add_option("--from-b", f->fromB, "Direction scheme of B alone, over --from")->check(schemes);
  app->add_option("--endian-a", f->endianA, "Byte order of A alone, over --endian")->check(orders);
  app->add_option("--endian-b", f->endianB, "Byte order of B alone, over --endian")->check(orders);
  return {app, [f] { return run(*f); }};
}

}  // namespace povcodec::cli
