// Option vocabularies shared by several subcommands, so each is spelled one way everywhere.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "povcodec/analysis/scheme_geometry.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/scheme.h"
#include "povcodec/io/output_file.h"

namespace povcodec::cli {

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

// --from auto|legacy|fs264|tuned16|oct24 and --endian auto|little|big, filling ReadOptions.
struct ReadFlags {
  std::string from = "auto";
  std::string endian = "auto";
  void add(CLI::App* app) {
    app->add_option("--from", from,
                    "Direction scheme of the input: auto reads povcodec's trailer (a map without "
                    "one is legacy); a scheme named here overrides it")
        ->check(CLI::IsMember(schemeNames({"auto"})))
        ->capture_default_str();
    app->add_option("--endian", endian,
                    "Byte order of the input: auto recognises a big-endian map by its counts")
        ->check(CLI::IsMember({"auto", "little", "big"}))
        ->capture_default_str();
  }
  ReadOptions options() const {
    ReadOptions o;
    if (from != "auto") o.scheme = kSchemeNames.at(from);
    if (endian == "little") o.endian = Endian::little;
    if (endian == "big") o.endian = Endian::big;
    return o;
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

inline void addEncoder(CLI::App* app, Fs264Encoder& target) {
  app->add_option("--encoder", target,
                  "FS264 encoder: nearest (the closest code; default) or seed (FS264's formulas "
                  "to the letter); tuned16 always encodes to the nearest code, oct24 by rounding")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Fs264Encoder>{{"nearest", Fs264Encoder::nearest},
                                              {"seed", Fs264Encoder::seed}},
          CLI::ignore_case))
      ->default_str("nearest");
}

}  // namespace povcodec::cli
