// Option vocabularies shared by several subcommands, so each is spelled one way everywhere.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "povcodec/analysis/latitude_bands.h"
#include "povcodec/analysis/scheme_geometry.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/scheme.h"
#include "povcodec/io/output_file.h"

namespace povcodec::cli {

// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break, as a path may.
inline std::string csvField(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// The JSON of an input a command could not read: what names it ({"path": ...}, or "a" and "b"),
// then its error and exit code, so a script reading the JSON sees the failure, not nothing.
inline nlohmann::ordered_json failedInputJson(
    std::initializer_list<std::pair<const char*, std::string>> names, const Error& error,
    int exitCode) {
  nlohmann::ordered_json j;
  j["format_version"] = 1;
  for (const auto& [key, value] : names) j[key] = value;
  j["error"] = error.describe();
  j["exit_code"] = exitCode;
  return j;
}

inline const std::map<std::string, DirectionScheme> kSchemeNames = [] {
  std::map<std::string, DirectionScheme> m;
  for (const SchemeInfo& s : kSchemes) m.emplace(s.name, s.id);
  return m;
}();

// A --codecs entry of bench or render: a codec registry name, or a map scheme's name standing for
// the coder that reads and writes it (oct24 is oct12-rtn, fs264 fs264-nearest, legacy
// legacy-centre: scheme_geometry.h's defaultCoder).
inline std::string codecNameOf(const std::string& name) {
  if (auto it = kSchemeNames.find(name); it != kSchemeNames.end())
    return std::string(defaultCoder(it->second));
  return name;
}
inline std::vector<std::string> codecNamesOf(const std::vector<std::string>& names) {
  std::vector<std::string> v;
  for (const auto& n : names) v.push_back(codecNameOf(n));
  return v;
}

// The words an option takes and the value each names, in the order --help lists them.
template <typename T>
using Words = std::vector<std::pair<std::string, T>>;

template <typename T>
std::string wordOf(const Words<T>& words, T value) {
  for (const auto& [word, v] : words)
    if (v == value) return word;
  return {};
}

// A word option held as the value it names: CLI11's IsMember checks the word, in any case
// (FS264 as the README spells it), then its Transformer turns the word into the value. --help
// lists the words (help.cpp reads them from the description "{a,b,c}"); `hidden` words are
// accepted too but not listed (an old spelling kept for a release). Target is T, or a vector of
// T for a list.
template <typename Target, typename T>
CLI::Option* addChoice(CLI::App* app, const std::string& name, Target& target,
                       const Words<T>& words, const std::string& help,
                       const Words<T>& hidden = {}) {
  std::vector<std::string> names, shown;
  Words<T> all = words;
  all.insert(all.end(), hidden.begin(), hidden.end());
  for (const auto& [word, value] : all) names.push_back(word);
  for (const auto& [word, value] : words) shown.push_back(word);
  const CLI::Validator member = CLI::IsMember(names, CLI::ignore_case);
  const CLI::Validator toValue = CLI::Transformer(all, CLI::ignore_case);
  CLI::Validator choice(
      [member, toValue](std::string& input) {
        std::string why = member(input);
        return why.empty() ? toValue(input) : why;
      },
      CLI::IsMember(shown).get_description());
  return app->add_option(name, target, help)->transform(choice)->type_name("TEXT");
}

// The schemes as option words (--to, --against), in schemeNames' order.
inline const Words<DirectionScheme> kSchemeWords = [] {
  Words<DirectionScheme> w;
  for (const std::string& name : schemeNames()) w.emplace_back(name, findScheme(name)->id);
  return w;
}();

// --format of stats, compare, render and bench: text (for a person; "table", its old name, still
// accepted), csv or json.
enum class Format { table, csv, json };
inline const Words<Format> kFormats = {
    {"text", Format::table}, {"csv", Format::csv}, {"json", Format::json}};
inline const Words<Format> kFormatAliases = {{"table", Format::table}};

// --bands of stats and compare: 10- or 5-degree bands, or one per FS264 row.
enum class BandChoice { ten, five, rows };
inline const Words<BandChoice> kBandChoices = {
    {"10", BandChoice::ten}, {"5", BandChoice::five}, {"rows", BandChoice::rows}};
inline LatitudeBands latitudeBands(BandChoice c) {
  switch (c) {
    case BandChoice::rows:
      return LatitudeBands::fs264Rows();
    case BandChoice::five:
      return LatitudeBands::uniform(5);
    case BandChoice::ten:
      break;
  }
  return LatitudeBands::uniform(10);
}

// --from auto|legacy|fs264|tuned16|oct24 and --endian auto|little|big, filling ReadOptions.
struct ReadFlags {
  std::string from = "auto";
  std::string endian = "auto";
  void add(CLI::App* app) {
    app->add_option("--from", from,
                    "Direction scheme of the input: auto reads povcodec's trailer (a map without "
                    "one is legacy); a scheme named here overrides it")
        ->transform(CLI::IsMember(schemeNames({"auto"}), CLI::ignore_case))
        ->capture_default_str();
    app->add_option("--endian", endian,
                    "Byte order of the input: auto recognises a big-endian map by its counts")
        ->transform(CLI::IsMember({"auto", "little", "big"}, CLI::ignore_case))
        ->capture_default_str();
  }
  ReadOptions options() const {
    ReadOptions o;
    if (from != "auto") o.scheme = kSchemeNames.at(from);
    if (endian == "little") o.endian = Endian::little;
    if (endian == "big") o.endian = Endian::big;
    return o;
  }
  // Where a map's scheme came from, as info and stats print it.
  const char* schemeSource(const MapLayout& l) const {
    return l.schemeFromTrailer ? "from povcodec trailer"
           : from != "auto"    ? "from --from"
                               : "no trailer: POV-Ray's own format";
  }
};

// -n/--no-clobber for the commands that write image files, and the output rules for them: an
// output is never one of the command's inputs (povcodec/io/output_file.h).
struct OutputFlags {
  bool noClobber = false;
  void add(CLI::App* app) {
    app->add_flag("-n,--no-clobber", noClobber,
                  "Refuse to replace an existing output file (exit 3). Otherwise an output is "
                  "written whole or not at all beside its target and renamed over it: it keeps "
                  "its mode, a symbolic link is written through, other hard links keep the old "
                  "file");
  }
  OutputRules rules(std::vector<std::string> inputs) const {
    OutputRules r;
    r.inputs = std::move(inputs);
    r.noClobber = noClobber;
    return r;
  }
};

// A number >= 0 that is neither nan nor infinite: CLI11's NonNegativeNumber lets nan through,
// and a limit of nan or inf compares as "always within".
inline const CLI::Validator kFiniteNonNegative(
    [](std::string& text) {
      char* stop = nullptr;
      const double v = std::strtod(text.c_str(), &stop);
      if (stop == text.c_str() || *stop != 0 || !std::isfinite(v) || v < 0)
        return "'" + text + "' is not a finite number >= 0";
      return std::string();
    },
    "NUMBER >= 0");

inline void addLegacyDecode(CLI::App* app, LegacyDecode& target) {
  app->add_option("--legacy-decode", target,
                  "How legacy codes are read: centre of the truncation cell (halves the error "
                  "of a transcode) or edge (POV-Ray's own decode)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, LegacyDecode>{{"centre", LegacyDecode::centre},
                                              {"edge", LegacyDecode::edge}},
          CLI::ignore_case))
      ->default_str("centre");
}

inline void addEncoder(CLI::App* app, RingEncoder& target) {
  app->add_option("--encoder", target,
                  "FS264 encoder: nearest (the closest code; default) or seed (FS264's formulas "
                  "to the letter); tuned16 always encodes to the nearest code, oct24 by rounding")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, RingEncoder>{{"nearest", RingEncoder::nearest},
                                             {"seed", RingEncoder::seed}},
          CLI::ignore_case))
      ->default_str("nearest");
}

}  // namespace povcodec::cli
