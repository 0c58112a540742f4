// povcodec scheme: the row table of a direction scheme (legacy or FS264).
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/vec3.h"

namespace povcodec::cli {

namespace {

struct SchemeFlags {
  std::string scheme;
  bool csv = false;
};

// Legacy: one row per theta code -63..63, each with the 253 phi codes POV-Ray writes
// (-126..126; +-127 only exactly on the -X seam, FORMAT.md).
int runLegacy(const SchemeFlags& f, std::ostream& out) {
  if (f.csv)
    out << "row,lat_deg,lng_count,lat_base\n";
  else
    out << "  row  lat_deg  lng_count  lat_base\n";
  int base = 0;
  for (int t = -63; t <= 63; ++t) {
    const int row = t + 63;
    const double lat = t * 180.0 / 127.0;  // POV-Ray's own (edge) decode of the code
    char b[96];
    std::snprintf(b, sizeof b, f.csv ? "%d,%.6f,%d,%d\n" : "%5d %8.3f %10d %9d\n", row, lat, 253,
                  base);
    out << b;
    base += 253;
  }
  return kOk;
}

int run(const SchemeFlags& f) {
  if (f.scheme == "legacy") return runLegacy(f, std::cout);
  std::cerr << "povcodec: scheme fs264: the FS264 table is not in this build yet\n";
  return kUsage;
}

}  // namespace

Command setupScheme(CLI::App& root) {
  auto f = std::make_shared<SchemeFlags>();
  CLI::App* app =
      root.add_subcommand("scheme", "Print a direction scheme's row table (legacy or fs264)");
  app->add_option("scheme", f->scheme, "legacy or fs264")
      ->required()
      ->check(CLI::IsMember({"legacy", "fs264"}));
  app->add_flag("--csv", f->csv, "CSV on stdout instead of a table");
  return {app, [f] { return run(*f); }};
}

}  // namespace povcodec::cli
