// The subcommands run as main.cpp runs them (registered on a root CLI::App, parsed, run), with
// string streams for standard output and error, so their exact output is checked here; the
// tests/cli scripts run the real binary.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "povcodec/format/photon_map.h"
#include "test_util.h"

namespace povcodec::cli {
namespace {

struct Ran {
  int code = -1;
  std::string out, err;
};

// Parses `args` (the command word first) as main.cpp does and runs the command; a parse error
// throws CLI::ParseError, as it reaches main.
Ran run(Command (*setup)(CLI::App&), std::vector<std::string> args) {
  CLI::App root{"povcodec", "povcodec"};
  root.require_subcommand(1);
  const Command command = setup(root);
  std::reverse(args.begin(), args.end());  // CLI11 takes the vector last argument first
  root.parse(args);
  std::ostringstream out, err;
  Ran r;
  r.code = command.run(out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::string firstLines(const std::string& text, size_t n) {
  size_t end = 0;
  for (size_t i = 0; i < n && end < text.size(); ++i)
    end = std::min(text.find('\n', end), text.size() - 1) + 1;
  return text.substr(0, end);
}

// A legacy record: location, RGBE flux, kd-tree axis and POV-Ray's theta and phi bytes.
PhotonRecord record(float x, float y, float z, std::array<uint8_t, 4> rgbe, uint8_t axis,
                    int8_t theta, int8_t phi) {
  PhotonRecord r{};
  r.loc[0] = x, r.loc[1] = y, r.loc[2] = z;
  std::memcpy(r.rgbe, rgbe.data(), 4);
  r.info = axis;
  r.direction[0] = static_cast<uint8_t>(theta);
  r.direction[1] = static_cast<uint8_t>(phi);
  return r;
}

// Three surface and two media photons laid out as POV-Ray's kd-trees (the middle record splits
// on the widest axis), in a legacy map without a trailer.
class CommandOnASmallMap : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<PhotonRecord> surface = {record(-1, 0, 0, {128, 64, 32, 130}, 0, 30, 10),
                                               record(0, 0.5f, 0, {200, 100, 50, 128}, 0, -20, 100),
                                               record(1, 0, 0.25f, {64, 64, 64, 129}, 0, 63, -50)};
    const std::vector<PhotonRecord> media = {record(0, 1, 0, {10, 20, 30, 127}, 1, 0, 0),
                                             record(0, 2, 0, {90, 80, 70, 126}, 0, 10, 64)};
    test::writeBytes(path, test::syntheticMapBytes(surface, media));
  }
  test::TempDir dir;
  const std::string path = dir.file("small.ph");
};

TEST_F(CommandOnASmallMap, InfoPrintsTheMapOnOutAndNothingOnErr) {
  const Ran r = run(setupInfo, {"info", path});
  const std::string kd =
      "    kd-tree: ok (every split on its range's widest axis, as POV-Ray builds it; 0 nodes with "
      "a record on the wrong side, as POV-Ray's inexact median selection leaves them)\n";
  EXPECT_EQ(r.out, path + "\n" +
                       "  scheme: legacy (no trailer: POV-Ray's own format)\n"
                       "  byte order: little-endian\n"
                       "  file size: 108 bytes\n"
                       "  surface: 3 photons\n"
                       "    bounds: x -1 .. 1, y 0 .. 0.5, z 0 .. 0.25\n"
                       "    flux per channel: 3.67342e-38 .. 3.76158e-37\n" +
                       kd +
                       "    distinct direction codes: 3\n"
                       "  media: 2 photons\n"
                       "    bounds: x 0 .. 0, y 1 .. 2, z 0 .. 0\n"
                       "    flux per channel: 3.67342e-39 .. 1.65304e-38\n" +
                       kd +
                       "    distinct direction codes: 2\n"
                       "  distinct direction codes: 5 of 32131 defined (0.0155613%)\n");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.code, kOk);
}

TEST_F(CommandOnASmallMap, InfoOfAMissingMapIsOneLineOnErrAndExit3) {
  const Ran r = run(setupInfo, {"info", dir.file("none.ph")});
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.code, kBadInput);
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.rfind("povcodec: " + dir.file("none.ph") + ": ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST_F(CommandOnASmallMap, StatsPrintsTheTable) {
  const Ran r = run(setupStats, {"stats", path});
  const std::string head =
      "  lat_lo  lat_hi    photons   mean_deg    rms_deg    max_deg  intr_mean   intr_max  "
      "codes_avail  codes_used\n";
  EXPECT_EQ(
      r.out,
      path +
          ": legacy map (no trailer: POV-Ray's own format), 3 surface + 2 media photons\n"
          "reference: the map's own directions, decoded by legacy-centre; each row is what "
          "converting to that scheme costs, beside the scheme's intrinsic error there (the floor "
          "no converter can beat)\n"
          "error: angle to the reference in degrees; intr: the scheme's own error for uniform "
          "directions in the band (mean) and its exact worst case (max); bands without photons "
          "are left out here (csv and json list every band)\n"
          "\n"
          "fs264-nearest\n" +
          head +
          "   -30.0   -20.0          1     0.3271     0.3271     0.3271     0.3018     0.5610"
          "         5373           1\n"
          "     0.0    10.0          1     0.4000     0.4000     0.4000     0.3025     0.5613"
          "         5466           1\n"
          "    10.0    20.0          1     0.2060     0.2060     0.2060     0.3018     0.5611"
          "         5742           1\n"
          "    40.0    50.0          1     0.3988     0.3988     0.3988     0.3018     0.5612"
          "         3891           1\n"
          "    80.0    90.0          1     0.3543     0.3543     0.3543     0.3018     0.5689"
          "          498           1\n"
          "\n"
          "legacy-centre\n" +
          head +
          "   -30.0   -20.0          1     0.0000     0.0000     0.0000     0.5192     1.5072"
          "         1771           1\n"
          "     0.0    10.0          1     0.0000     0.0000     0.0000     0.5857     2.0043"
          "         1771           1\n"
          "    10.0    20.0          1     0.0000     0.0000     0.0000     0.5350     1.5643"
          "         1771           1\n"
          "    40.0    50.0          1     0.0000     0.0000     0.0000     0.4688     1.2960"
          "         1771           1\n"
          "    80.0    90.0          1     0.0000     0.0000     0.0000     0.3599     0.7524"
          "         2024           1\n"
          "\n"
          "summary: 5 photons measured; excluded: none\n"
          "  fs264-nearest  mean 0.3373  rms 0.3447  max 0.4000 deg   codes used 5 of 65536   "
          "intrinsic mean 0.3019 max 0.5689\n"
          "  legacy-centre  mean 0.0000  rms 0.0000  max 0.0000 deg   codes used 5 of 32131   "
          "intrinsic mean 0.4988 max 2.0043\n"
          "  stored codes: 5 distinct of 32131 the legacy scheme defines (0.0%; 49.0% of the "
          "16-bit code space)\n"
          "  entropy of the stored codes: 2.322 bits per photon (surface 1.585, media 1.000)\n");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.code, kOk);
}

// --format, --section and --bands arrive as the values they name: the csv's first rows are
// 5-degree bands of the surface photons.
TEST_F(CommandOnASmallMap, StatsTakesFormatSectionAndBandsAsWords) {
  const Ran r =
      run(setupStats, {"stats", path, "--format", "csv", "--section", "surface", "--bands", "5"});
  EXPECT_EQ(firstLines(r.out, 3),
            "path,scheme,measure,source,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg,"
            "codes_available,codes_used,intrinsic_mean_deg,intrinsic_max_deg,section\n" +
                path +
                ",fs264-nearest,conversion,legacy-centre,-90.000000,-85.000000,0,,,,135,0,0.301486,"
                "0.568874,surface\n" +
                path +
                ",fs264-nearest,conversion,legacy-centre,-85.000000,-80.000000,0,,,,363,0,0.301839,"
                "0.562163,surface\n");
  EXPECT_EQ(r.code, kOk);
}

// A word outside the list is refused with IsMember's message, and so is the number a word
// stands for (the enum's value is not an accepted spelling).
TEST_F(CommandOnASmallMap, StatsRefusesAnUnknownWordAndTheNumberBehindAWord) {
  auto message = [&](const std::vector<std::string>& args) {
    try {
      run(setupStats, args);
    } catch (const CLI::ParseError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message({"stats", path, "--bands", "7"}), "--bands: 7 not in {10,5,rows}");
  EXPECT_EQ(message({"stats", path, "--format", "0"}), "--format: 0 not in {text,csv,json,table}");
  EXPECT_EQ(message({"stats", path, "--section", "2"}), "--section: 2 not in {all,surface,media}");
  EXPECT_EQ(message({"stats", path, "--against", "3"}),
            "--against: 3 not in {legacy,fs264,tuned16,oct24}");
}

// --against takes the schemes by the scheme table's names: one comparison per scheme named.
TEST_F(CommandOnASmallMap, StatsComparesTheSchemesNamed) {
  const Ran r = run(setupStats, {"stats", path, "--against", "oct24", "tuned16"});
  EXPECT_NE(r.out.find("\n\noct12-rtn\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n\ntuned16\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("fs264-nearest"), std::string::npos) << r.out;
  EXPECT_EQ(r.code, kOk);
}

}  // namespace
}  // namespace povcodec::cli
