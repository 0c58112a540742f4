// povcodec bench: every codec's accuracy and speed side by side (bench.h), or with --stability
// the adversarial-input matrix (stability.h).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

#include "commands.h"
#include "options.h"
#include "povcodec/analysis/bench.h"
#include "povcodec/analysis/stability.h"

namespace povcodec::cli {

namespace {

struct BenchFlags {
  std::vector<std::string> codecs;
  size_t count = kBenchDefaultCount;
  std::string set = "all";
  Format format = Format::table;
  bool stability = false;
  bool list = false;
};

std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Columns of the human table, left-aligned text and right-aligned numbers.
void printTable(std::ostream& out, const std::vector<std::vector<std::string>>& rows,
                size_t leftColumns) {
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  for (const auto& r : rows) {
    std::string line;
    for (size_t c = 0; c < r.size(); ++c) {
      const std::string pad(width[c] - r[c].size(), ' ');
      line += c < leftColumns ? r[c] + pad : pad + r[c];
      if (c + 1 < r.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
}

void printBench(std::ostream& out, const BenchReport& r, Format format) {
  if (format == Format::json) {
    nlohmann::ordered_json j;
    j["format_version"] = 1;
    j["count"] = r.count;
    j["timing_batch"] = r.timingBatch;
    j["timing_rounds"] = r.timingRounds;
    j["baseline"] = r.baseline;
    j["rows"] = nlohmann::ordered_json::array();
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; };
    for (const BenchRow& row : r.rows) {
      nlohmann::ordered_json o;
      o["codec"] = row.codec;
      o["bits"] = row.bits;
      o["set"] = directionSetName(row.set);
      o["mean_deg"] = row.meanDeg;
      o["rms_deg"] = row.rmsDeg;
      o["max_deg"] = row.maxDeg();
      o["max_kind"] = row.maxKind();
      o["sampled_max_deg"] = row.sampledMaxDeg;
      o["bound_deg"] = row.bound.maxDeg;
      o["bound_exact"] = row.bound.exact;
      o["bound_how"] = row.bound.how;
      o["horizon_share"] = row.horizon.share();
      o["horizon_directions"] = row.horizon.directions;
      o["horizon_zero_y"] = row.horizon.zeroY;
      o["horizon_wrong_side"] = row.horizon.wrongSide;
      o["encode_ns"] = num(row.encodeNs);
      o["decode_ns"] = num(row.decodeNs);
      o["encode_vs_oct8"] = num(row.encodeVsBaseline);
      o["decode_vs_oct8"] = num(row.decodeVsBaseline);
      j["rows"].push_back(o);
    }
    out << j.dump(2) << "\n";
    return;
  }
  if (format == Format::csv) {
    out << "codec,bits,set,mean_deg,rms_deg,max_deg,max_kind,sampled_max_deg,bound_deg,"
           "horizon_share,encode_ns,decode_ns,encode_vs_oct8,decode_vs_oct8\n";
    for (const BenchRow& row : r.rows)
      out << row.codec << "," << row.bits << "," << directionSetName(row.set) << ","
          << fmt("%.6g", row.meanDeg) << "," << fmt("%.6g", row.rmsDeg) << ","
          << fmt("%.6g", row.maxDeg()) << "," << row.maxKind() << ","
          << fmt("%.6g", row.sampledMaxDeg) << "," << fmt("%.6g", row.bound.maxDeg) << ","
          << fmt("%.6g", row.horizon.share()) << "," << fmt("%.3f", row.encodeNs) << ","
          << fmt("%.3f", row.decodeNs) << "," << fmt("%.4f", row.encodeVsBaseline) << ","
          << fmt("%.4f", row.decodeVsBaseline) << "\n";
    return;
  }
  out << "Angular error in degrees over " << r.count
      << " directions per set; max is the codec's exact bound when it has one, else the\n"
         "largest error sampled. Speed: ns per direction through encodeMany/decodeMany, best of "
      << r.timingRounds << " rounds of " << r.timingBatch
      << ";\nx oct8 = oct8-rtn's ns / this codec's ns in the same run (above 1: faster).\n"
      << "horizon: of " << kHorizonDirections << " directions within " << kHorizonBandDeg
      << " deg of the horizon, the share decoded onto it (y = 0) or across it.\n\n";
  std::vector<std::vector<std::string>> rows = {{"codec", "bits", "set", "mean", "rms", "max",
                                                 "max is", "sampled max", "horizon", "enc ns",
                                                 "dec ns", "enc x oct8", "dec x oct8"}};
  for (const BenchRow& row : r.rows)
    rows.push_back({row.codec, std::to_string(row.bits), std::string(directionSetName(row.set)),
                    fmt("%.4g", row.meanDeg), fmt("%.4g", row.rmsDeg), fmt("%.4g", row.maxDeg()),
                    std::string(row.maxKind()), fmt("%.4g", row.sampledMaxDeg),
                    row.horizon.failures() ? fmt("%.3g%%", 100 * row.horizon.share()) : "0",
                    fmt("%.1f", row.encodeNs), fmt("%.1f", row.decodeNs),
                    fmt("%.2f", row.encodeVsBaseline), fmt("%.2f", row.decodeVsBaseline)});
  printTable(out, rows, 1);
}

void printStability(std::ostream& out, const StabilityReport& r, Format format) {
  if (format == Format::json) {
    nlohmann::ordered_json j;
    j["format_version"] = 1;
    j["valid_inputs_pass"] = r.validInputsPass();
    j["all_pass"] = r.allPass();
    j["not_run"] = r.notRun();
    j["families"] = nlohmann::ordered_json::array();
    for (size_t f = 0; f < r.families.size(); ++f)
      j["families"].push_back({{"name", r.families[f]}, {"valid", bool(r.familyValid[f])}});
    j["rows"] = nlohmann::ordered_json::array();
    for (const auto& row : r.rows) {
      nlohmann::ordered_json cells = nlohmann::ordered_json::object();
      for (size_t f = 0; f < row.cells.size(); ++f) {
        const StabilityCell& c = row.cells[f];
        cells[r.families[f]] = {{"inputs", c.inputs},
                                {"failures", c.failures},
                                {"worst_deg", c.worstDeg},
                                {"result", c.brief()},
                                {"failure", c.failure}};
      }
      j["rows"].push_back(
          {{"codec", row.codec}, {"length_tolerance", row.lengthTolerance}, {"cells", cells}});
    }
    out << j.dump(2) << "\n";
    return;
  }
  if (format == Format::csv) {
    out << "codec,family,valid,inputs,failures,worst_deg,result\n";
    for (const auto& row : r.rows)
      for (size_t f = 0; f < row.cells.size(); ++f) {
        const StabilityCell& c = row.cells[f];
        out << row.codec << "," << r.families[f] << "," << (r.familyValid[f] ? 1 : 0) << ","
            << c.inputs << "," << c.failures << "," << fmt("%.6g", c.worstDeg) << "," << c.brief()
            << "\n";
      }
    return;
  }
  std::vector<std::vector<std::string>> rows(1, {"codec"});
  for (const auto& f : r.families) rows[0].push_back(f);
  for (const auto& row : r.rows) {
    rows.push_back({row.codec});
    for (const auto& c : row.cells) rows.back().push_back(c.brief());
  }
  printTable(out, rows, rows[0].size());
  out << "\nValid-input families check code range, unit length (within 1e-6 unless "
         "the codec states more) and the error within the codec's bound;\ninvalid ones (nan, +inf, "
         "-inf, zero) the code against "
         "invalidInputCode(). \"-\": no hook for that codec.\n";
  for (const auto& row : r.rows)
    if (row.lengthTolerance != 1e-6)
      out << row.codec << " states its own length tolerance, " << fmt("%.3g", row.lengthTolerance)
          << ", and is held to it.\n";
  bool any = false;
  for (const auto& row : r.rows)
    for (size_t f = 0; f < row.cells.size(); ++f)
      if (!row.cells[f].pass()) {
        if (!any) out << "\nFailures (the first of each cell):\n";
        any = true;
        out << "  " << row.codec << ", " << r.families[f] << ": " << row.cells[f].failures << " of "
            << row.cells[f].inputs << ": " << row.cells[f].failure << "\n";
      }
  const std::vector<std::string> notRun = r.notRun();
  if (!notRun.empty()) {
    out << "\nNot run (no inputs for that codec): ";
    for (size_t i = 0; i < notRun.size(); ++i) out << (i ? ", " : "") << notRun[i];
    out << ".\n";
  }
  // "All pass." only when every cell ran: a cell without inputs checked nothing.
  const std::string unrun =
      notRun.empty() ? "" : "; " + std::to_string(notRun.size()) + " cells did not run (above)";
  if (!r.validInputsPass())
    out << "\nValid-input failures" << unrun << ".\n";
  else if (!r.allPass())
    out << "\nValid inputs pass" << unrun << ".\n";
  else
    out << (notRun.empty() ? "\nAll pass.\n" : "\nAll cells that ran pass" + unrun + ".\n");
}

int run(BenchFlags f, std::ostream& out, std::ostream& err) {
  f.codecs = codecNamesOf(f.codecs);  // oct24 for oct12-rtn (options.h)
  if (f.list) {
    for (const auto& name : benchCodecNames()) out << name << "\n";
    return kOk;
  }
  for (const auto& name : f.codecs) {
    const auto known = benchCodecNames();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      err << "povcodec: bench: unknown codec '" << name << "' (povcodec bench --list names them)\n";
      return kUsage;
    }
  }
  const bool progress = ::isatty(STDERR_FILENO);
  if (f.stability) {
    auto r = runStability(f.codecs);
    if (!r) {
      err << "povcodec: bench: " << r.error().describe() << "\n";
      return kUsage;
    }
    printStability(out, *r, f.format);
    return r->allPass() ? kOk : kCheckFailed;
  }
  BenchOptions o;
  o.codecs = f.codecs;
  o.count = f.count;
  if (f.set != "all") o.sets = {*parseDirectionSet(f.set)};
  if (progress) o.progress = [&err](const std::string& s) { err << "\r\033[K" << s << std::flush; };
  auto r = runBench(o);
  if (progress) err << "\r\033[K" << std::flush;
  if (!r) {
    err << "povcodec: bench: " << r.error().describe() << "\n";
    return kUsage;
  }
  printBench(out, *r, f.format);
  return kOk;
}

}  // namespace

Command setupBench(CLI::App& root) {
  auto f = std::make_shared<BenchFlags>();
  CLI::App* app = root.add_subcommand(
      "bench",
      "Every direction codec side by side: angular error and encode/decode speed, or "
      "with --stability the adversarial-input matrix");
  app->add_option("--codecs", f->codecs,
                  "Comma-separated codec names (default: all; --list), or a map scheme's name for "
                  "its coder (oct24: oct12-rtn)")
      ->delimiter(',')
      ->type_name("NAME,...");
  app->add_option("--count", f->count, "Directions per set for the error statistics")
      ->check(CLI::Range(size_t(1), size_t(100000000)))
      ->capture_default_str();
  app->add_option("--set", f->set, "Direction set (direction_sets.h)")
      ->check(CLI::IsMember({"uniform", "poles", "equator", "all"}))
      ->capture_default_str();
  addChoice(app, "--format", f->format, kFormats,
            "Output: text (for people), csv or json (data only); table, the old name of text, is "
            "still accepted",
            kFormatAliases)
      ->default_str(wordOf(kFormats, f->format));
  app->add_flag("--stability", f->stability,
                "Run the adversarial-input matrix instead (exit 1 if any cell fails)");
  app->add_flag("--list", f->list, "Print the codec names, in table order");
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
