// povcodec scheme: a direction scheme's row table (legacy, FS264 or tuned16; for oct24, whose
// cells are not in rows, 1-degree latitude strips) with each row's exact worst case, mean error
// and cell area, and how much of the scheme's code space it uses.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

#include "commands.h"
#include "exr_image.h"
#include "options.h"
#include "povcodec/analysis/horizon.h"
#include "povcodec/analysis/scheme_geometry.h"
#include "povcodec/analysis/stats.h"
#include "povcodec/codec.h"

namespace povcodec::cli {

namespace {

struct SchemeFlags {
  std::string scheme;
  Format format = Format::table;
  std::string exr;
  int exrHeight = 900;
  OutputFlags output;
};

// The scheme's coders, in column order (scheme.h): legacy's two decoders (POV-Ray's edge
// first), FS264's two encoders (the default, nearest, first), one for the others.
std::vector<std::string> codersOf(const std::string& scheme) {
  std::vector<std::string> v;
  for (std::string_view c : findScheme(scheme)->coders)
    if (!c.empty()) v.emplace_back(c);
  return v;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

constexpr double kDeg2PerSr = kDegPerRad * kDegPerRad;

void printJson(const std::vector<const CoderGeometry*>& g, const SchemeFlags& f,
               std::ostream& out) {
  const CoderGeometry& first = *g[0];
  nlohmann::ordered_json j;
  j["format_version"] = 1;
  j["scheme"] = f.scheme;
  j["codes_defined"] = first.codesDefined;
  j["code_space"] = codeSpaceSize(first.scheme);
  j["rows_are_latitude_strips"] = first.rowsAreLatitudeStrips;
  j["coders"] = nlohmann::ordered_json::array();
  for (const CoderGeometry* c : g)
    j["coders"].push_back(
        {{"codec", c->codec}, {"max_deg", c->maxErrorDeg}, {"mean_deg", c->meanErrorDeg}});
  j["rows"] = nlohmann::ordered_json::array();
  for (size_t r = 0; r < first.rows.size(); ++r) {
    const RowGeometry& row = first.rows[r];
    nlohmann::ordered_json o = {{"row", row.row},
                                {"row_code", row.rowCode},
                                {"lat_deg", row.latDeg},
                                {"lat_lo_deg", row.latLoDeg},
                                {"lat_hi_deg", row.latHiDeg},
                                {"lng_count", row.lngCount},
                                {"lat_base", row.latBase},
                                {"cell_area_deg2", row.cellAreaSr * kDeg2PerSr}};
    for (const CoderGeometry* c : g)
      o[c->codec] = {{"max_deg", c->rows[r].maxErrorDeg}, {"mean_deg", c->rows[r].meanErrorDeg}};
    j["rows"].push_back(std::move(o));
  }
  out << j.dump(2) << "\n";
}

void printTable(const std::vector<const CoderGeometry*>& g, const SchemeFlags& f,
                std::ostream& out) {
  const CoderGeometry& first = *g[0];
  const bool csv = f.format == Format::csv;
  if (csv) {
    out << "row,row_code,lat_deg,lat_lo_deg,lat_hi_deg,lng_count,lat_base,cell_area_deg2";
    for (const CoderGeometry* c : g)
      out << "," << c->codec << "_max_deg," << c->codec << "_mean_deg";
    out << "\n";
  } else {
    const uint64_t defined = first.codesDefined;
    const uint64_t space = codeSpaceSize(first.scheme);
    out << f.scheme << ": " << first.rows.size()
        << (first.rowsAreLatitudeStrips ? " latitude strips, " : " rows, ") << defined << " of "
        << space << " codes defined ("
        << fmt(space > kCodeSpace ? "%.2f" : "%.1f", 100.0 * first.utilisation()) << "% of the "
        << schemeCodeBits(first.scheme) << "-bit code space)\n";
    for (const CoderGeometry* c : g) {
      const DirectionCodec* codec = findCodec(c->codec);
      const ErrorBound bound = codec->maxError();
      out << "  " << c->codec << ": max " << fmt("%.6f", c->maxErrorDeg) << " deg ("
          << (bound.exact ? "exact: " : "estimate: ") << bound.how << "), mean "
          << fmt("%.6f", c->meanErrorDeg) << " deg over the sphere";
      if (!c->meanHow.empty()) out << " (" << c->meanHow << ")";
      out << "\n";
      const HorizonSafety h = horizonSafety(*codec);
      out << "    horizon: " << h.failures() << " of " << h.directions << " directions within "
          << kHorizonBandDeg << " deg of it lost (" << h.zeroY << " decoded onto it, "
          << h.wrongSide << " across it)";
      if (h.failures()) out << ", all within " << fmt("%.4f", h.reachDeg) << " deg of it";
      out << "\n";
    }
    if (first.rowsAreLatitudeStrips)
      out << "  rows: 1-degree latitude strips (octahedral cells are not in rows): lng_count the "
             "codes decoded in the strip, lat_base those below; max over the cells reaching into "
             "the strip, mean sampled\n";
    out << "  cell area: square degrees (the sphere is " << fmt("%.0f", 4 * kPi * kDeg2PerSr)
        << ", " << fmt(space > kCodeSpace ? "%.6f" : "%.4f", 4 * kPi * kDeg2PerSr / space)
        << " per code of " << space << ")\n";
    if (f.scheme == "legacy")
      out << "  lat_deg: POV-Ray's decode of the theta byte (code * 180/127); row_code is the "
             "byte\n";
    out << "\n";
    out << std::string(66, ' ');
    for (const CoderGeometry* c : g) {
      std::string name = c->codec;
      name.resize(20, ' ');
      out << name;
    }
    out << "\n  row  code   lat_deg    lat_lo    lat_hi  lng_count  lat_base  cell_deg2";
    for (size_t i = 0; i < g.size(); ++i) out << "   max_deg  mean_deg";
    out << "\n";
  }
  for (size_t r = 0; r < first.rows.size(); ++r) {
    const RowGeometry& row = first.rows[r];
    char b[160];
    std::snprintf(
        b, sizeof b,
        csv ? "%d,%d,%.6f,%.6f,%.6f,%u,%u,%.6f" : "%5d %5d %9.4f %9.4f %9.4f %10u %9u %10.5f",
        row.row, row.rowCode, row.latDeg, row.latLoDeg, row.latHiDeg, row.lngCount, row.latBase,
        row.cellAreaSr * kDeg2PerSr);
    out << b;
    for (const CoderGeometry* c : g) {
      const RowGeometry& cr = c->rows[r];
      std::snprintf(b, sizeof b, csv ? ",%.6f,%.6f" : " %9.5f %9.5f", cr.maxErrorDeg,
                    cr.meanErrorDeg);
      out << b;
    }
    out << "\n";
  }
}

int run(const SchemeFlags& f, std::ostream& out, std::ostream& err) {
  std::vector<const CoderGeometry*> geometry;
  std::vector<const DirectionCodec*> codecs;
  for (const std::string& name : codersOf(f.scheme)) {
    const CoderGeometry* g = coderGeometry(name);
    const DirectionCodec* c = findCodec(name);
    if (!g || !c) {
      err << "povcodec: scheme " << f.scheme << ": codec " << name << " is not in this build\n";
      return kBadInput;
    }
    geometry.push_back(g);
    codecs.push_back(c);
  }
  if (f.format == Format::json)
    printJson(geometry, f, out);
  else
    printTable(geometry, f, out);
  if (!f.exr.empty()) {
    const ErrorImage img = intrinsicErrorImage(codecs, f.exrHeight);
    ExrImage exr{img.width, img.height, {}, {}};
    for (const ImageChannel& c : img.channels) exr.channels.push_back({c.name, c.pixels});
    exr.attributes = {{"povcodec.scheme", f.scheme},
                      {"povcodec.content",
                       "intrinsic angular error in degrees at each pixel's "
                       "centre direction: angle to decode(encode(d))"},
                      {"povcodec.projection", kEquirectangularNote}};
    if (auto ok = writeExr(f.exr, exr, f.output.rules({})); !ok) {
      err << "povcodec: " << ok.error().describe() << "\n";
      return kBadInput;
    }
  }
  return kOk;
}

}  // namespace

Command setupScheme(CLI::App& root) {
  auto f = std::make_shared<SchemeFlags>();
  CLI::App* app = root.add_subcommand(
      "scheme",
      "Print a direction scheme's rows: latitude, LngCount, LatBase, each row's exact worst-case "
      "and mean error and cell area, and how much of its code space the scheme uses (oct24: "
      "1-degree latitude strips, exact max, sampled mean)");
  std::string names;
  const std::vector<std::string> schemes = schemeNames();
  for (size_t i = 0; i < schemes.size(); ++i)
    names += (i == 0 ? "" : i + 1 == schemes.size() ? " or " : ", ") + schemes[i];
  app->add_option("scheme", f->scheme, names)
      ->required()
      ->transform(CLI::IsMember(schemeNames(), CLI::ignore_case));
  addChoice(app, "--format", f->format, kFormats,
            "Output: text (for people), csv (one line per row) or json (data only). The old "
            "spelling --csv still works, for one release",
            kFormatAliases)
      ->default_str(wordOf(kFormats, f->format));
  app->add_flag_callback(
         "--csv", [f] { f->format = Format::csv; }, "Same as --format csv")
      ->group("");
  app->add_option("--exr", f->exr,
                  std::string("Also write the intrinsic error over the sphere as an OpenEXR "
                              "image, one float channel per coder (CODER.error_deg). ") +
                      kEquirectangularNote)
      ->type_name("FILE");
  app->add_option("--exr-height", f->exrHeight, "Image height in pixels (width is twice it)")
      ->check(CLI::Range(2, 8192))
      ->capture_default_str();
  f->output.add(app);
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
