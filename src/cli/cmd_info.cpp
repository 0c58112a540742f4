// povcodec info: what a map holds (scheme, counts, size, bounds, flux, kd-tree, codes).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

#include "commands.h"
#include "options.h"
#include "povcodec/analysis/code_space.h"
#include "povcodec/analysis/map_info.h"

namespace povcodec::cli {

namespace {

struct InfoFlags {
  std::vector<std::string> maps;
  ReadFlags read;
  Format format = Format::table;
};

// One CSV row per map, in the order given; a map that could not be read has its path, its
// error and exit code, and every other field empty (no data is empty, never 0).
constexpr const char* kCsvHeader =
    "path,scheme,scheme_source,byte_order,file_size,trailer,surface,media,distinct_codes,"
    "codes_defined,kd_tree_ok,error,exit_code";

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string kdSummary(const KdTreeReport& k) {
  if (k.records == 0) return "empty";
  if (k.ok())
    return "ok (every split on its range's widest axis, as POV-Ray builds it; " +
           std::to_string(k.inexactNodes) + " nodes with a record on the wrong side, as " +
           "POV-Ray's inexact median selection leaves them)";
  return "NOT as POV-Ray builds it: " + std::to_string(k.axisMismatches) + " axis mismatches, " +
         std::to_string(k.infoAbove2) + " bad info bytes, " + std::to_string(k.leafNonZero) +
         " non-zero leaves";
}

void printSection(std::ostream& out, const char* name, const SectionInfo& s) {
  out << "  " << name << ": " << s.count << " photons\n";
  if (s.count == 0) return;
  if (s.nonFiniteLocations == s.count)
    out << "    bounds: none (no photon has a finite location)\n";
  else
    out << "    bounds: x " << num(s.min[0]) << " .. " << num(s.max[0]) << ", y " << num(s.min[1])
        << " .. " << num(s.max[1]) << ", z " << num(s.min[2]) << " .. " << num(s.max[2]) << "\n";
  out << "    flux per channel: " << num(s.fluxMin) << " .. " << num(s.fluxMax);
  if (s.zeroFlux) out << " (" << s.zeroFlux << " photons with none)";
  out << "\n";
  out << "    kd-tree: " << kdSummary(s.kdTree) << "\n";
  out << "    distinct direction codes: " << s.distinctCodes << "\n";
}

nlohmann::ordered_json sectionJson(const SectionInfo& s) {
  nlohmann::ordered_json j;
  j["photons"] = s.count;
  const bool bounded = s.nonFiniteLocations < s.count;  // null: no finite location
  j["bounds_min"] = bounded ? nlohmann::ordered_json(s.min) : nlohmann::ordered_json(nullptr);
  j["bounds_max"] = bounded ? nlohmann::ordered_json(s.max) : nlohmann::ordered_json(nullptr);
  j["flux_min"] = s.fluxMin;
  j["flux_max"] = s.fluxMax;
  j["zero_flux"] = s.zeroFlux;
  j["non_finite_locations"] = s.nonFiniteLocations;
  j["zero_exponent_with_mantissa"] = s.zeroExponentWithMantissa;
  j["distinct_codes"] = s.distinctCodes;
  j["undefined_legacy_codes"] = s.undefinedLegacyCodes;
  j["kd_tree"] = {{"ok", s.kdTree.ok()},
                  {"info_above_2", s.kdTree.infoAbove2},
                  {"leaf_non_zero", s.kdTree.leafNonZero},
                  {"inexact_nodes", s.kdTree.inexactNodes},
                  {"axis_mismatches", s.kdTree.axisMismatches}};
  return j;
}

nlohmann::ordered_json infoJson(const std::string& path, const MapInfo& info, const InfoFlags& f) {
  const MapLayout& l = info.layout;
  nlohmann::ordered_json j;
  j["format_version"] = 1;
  j["path"] = path;
  j["scheme"] = schemeName(l.scheme);
  j["scheme_source"] = f.read.schemeSource(l);
  j["byte_order"] = endianName(l.endian);
  j["file_size"] = info.fileSize;
  j["trailer"] = l.trailer.has_value();
  j["surface"] = sectionJson(info.surface);
  j["media"] = sectionJson(info.media);
  j["distinct_codes"] = info.distinctCodes;
  j["distinct_undefined_codes"] = info.distinctUndefinedCodes;
  j["codes_defined"] = codesDefined(l.scheme);
  j["warnings"] = info.warnings;
  return j;
}

void printInfo(std::ostream& out, const std::string& path, const MapInfo& info,
               const InfoFlags& f) {
  const MapLayout& l = info.layout;
  out << path << "\n";
  out << "  scheme: " << schemeName(l.scheme) << " (" << f.read.schemeSource(l) << ")\n";
  out << "  byte order: " << endianName(l.endian) << "-endian\n";
  out << "  file size: " << info.fileSize << " bytes\n";
  printSection(out, "surface", info.surface);
  printSection(out, "media", info.media);
  // Of the codes the scheme defines; legacy codes POV-Ray never writes are counted apart
  // (they are not among the defined ones, and would take the share past 100%).
  const uint64_t defined = info.distinctCodes - info.distinctUndefinedCodes;
  const double pct = 100.0 * defined / codesDefined(l.scheme);
  out << "  distinct direction codes: " << defined << " of " << codesDefined(l.scheme)
      << " defined (" << num(pct) << "%)";
  if (info.distinctUndefinedCodes)
    out << ", and " << info.distinctUndefinedCodes << " distinct codes POV-Ray never writes";
  out << "\n";
}

// The kd-tree line is a check (README, exit codes): a record order POV-Ray's loader would take
// as its tree but that is not the tree it builds fails, after the report. True when it held.
bool checkKdTree(std::ostream& err, const std::string& path, const MapInfo& info) {
  std::string notTree;
  for (const auto* s : {&info.surface, &info.media})
    if (!s->kdTree.ok())
      notTree +=
          std::string(notTree.empty() ? "" : " and ") + (s == &info.surface ? "surface" : "media");
  if (notTree.empty()) return true;
  err << "povcodec: " << path << ": kd-tree check failed: the " << notTree
      << " record order is not the tree POV-Ray builds (its loader does not rebuild it)\n";
  return false;
}

std::string csvRow(const std::string& path, const MapInfo& info, const InfoFlags& f, int code) {
  const MapLayout& l = info.layout;
  const bool kdOk = info.surface.kdTree.ok() && info.media.kdTree.ok();
  std::string row = csvField(path);
  for (const std::string& v :
       {std::string(schemeName(l.scheme)), std::string(f.read.schemeSource(l)),
        std::string(endianName(l.endian)), std::to_string(info.fileSize),
        std::string(l.trailer ? "true" : "false"), std::to_string(info.surface.count),
        std::to_string(info.media.count), std::to_string(info.distinctCodes),
        std::to_string(codesDefined(l.scheme)), std::string(kdOk ? "true" : "false"), std::string(),
        std::to_string(code)})
    row += "," + csvField(v);
  return row;
}

int run(const InfoFlags& f, std::ostream& out, std::ostream& err) {
  int exit = kOk;
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  if (f.format == Format::csv) out << kCsvHeader << "\n";
  for (const auto& path : f.maps) {
    auto info = mapInfo(path, f.read.options());
    if (!info) {
      err << "povcodec: " << info.error().describe() << "\n";
      exit = kBadInput;
      // The machine formats carry every input: a failed one with its error and exit code.
      if (f.format == Format::json)
        all.push_back(failedInputJson({{"path", path}}, info.error(), kBadInput));
      if (f.format == Format::csv)
        out << csvField(path) << ",,,,,,,,,,," << csvField(info.error().describe()) << ","
            << kBadInput << "\n";
      continue;
    }
    if (f.format == Format::table) printInfo(out, path, *info, f);  // the report, then the lines
    for (const auto& w : info->warnings) err << "povcodec: " << path << ": warning: " << w << "\n";
    const bool treeOk = checkKdTree(err, path, *info);
    if (!treeOk && exit == kOk) exit = kCheckFailed;
    const int code = treeOk ? kOk : kCheckFailed;
    switch (f.format) {
      case Format::json: {
        auto j = infoJson(path, *info, f);
        j["exit_code"] = code;
        all.push_back(std::move(j));
        break;
      }
      case Format::csv:
        out << csvRow(path, *info, f, code) << "\n";
        break;
      case Format::table:
        break;
    }
  }
  if (f.format == Format::json) out << all.dump(2) << "\n";
  return exit;
}

}  // namespace

Command setupInfo(CLI::App& root) {
  auto f = std::make_shared<InfoFlags>();
  CLI::App* app = root.add_subcommand(
      "info", "Describe photon maps: scheme, counts, size, bounds, flux, kd-tree, direction codes");
  app->footer(
      "Exit 0 every map read and its record order is POV-Ray's kd-tree; 1 a map's record order "
      "is not the tree POV-Ray builds (reported, then one line on stderr); 3 a map unreadable or "
      "malformed. Oddities that POV-Ray tolerates (NaN locations, RGBE exponent 0 with mantissas, "
      "codes POV-Ray never writes) are warnings on stderr and do not change the exit code; an info "
      "byte above 2 is no axis, so it also fails the kd-tree check.");
  app->add_option("maps", f->maps, "Photon maps ('-' for standard input)")->required();
  f->read.add(app);
  addChoice(app, "--format", f->format, kFormats,
            "Output: text (for people), csv (a row per map, with its path) or json (an array, "
            "an object per map); csv and json carry every map, one that could not be read "
            "with its error and exit code. The old spelling --json still works, for one "
            "release",
            kFormatAliases)
      ->default_str(wordOf(kFormats, f->format));
  app->add_flag_callback(
         "--json", [f] { f->format = Format::json; }, "Same as --format json")
      ->group("");
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
