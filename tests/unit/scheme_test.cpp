// The scheme table (format/scheme.h) is the one source of the schemes: every place that offers
// or handles a scheme knows each of its rows. A row added to kSchemes and forgotten anywhere (a
// name lookup, a coder, the C interface, an option's choices, the trailer) fails here.
#include "povcodec/format/scheme.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <regex>
#include <string>

#include "povcodec/analysis/stats.h"
#include "povcodec/c_api.h"
#include "povcodec/codec.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/format/trailer.h"

namespace povcodec {
namespace {

TEST(SchemeTable, EveryRowHasItsNameAndIdBothWays) {
  for (const SchemeInfo& s : kSchemes) {
    DirectionScheme parsed{};
    ASSERT_TRUE(parseScheme(s.name, &parsed)) << s.name;
    EXPECT_EQ(parsed, s.id);
    EXPECT_EQ(schemeName(s.id), s.name);
    EXPECT_TRUE(s.bits == 16 || s.bits == 24) << s.name;
    EXPECT_EQ(schemeCodeBits(s.id), s.bits);
  }
  EXPECT_EQ(schemeName(static_cast<DirectionScheme>(kSchemes.size())), "unknown");
  // Names in any case (the patched POV-Ray's direction_code goes through this lookup too).
  DirectionScheme parsed{};
  ASSERT_TRUE(parseScheme("FS264", &parsed));
  EXPECT_EQ(parsed, DirectionScheme::fs264);
  EXPECT_FALSE(parseScheme("fs264 ", &parsed));
  EXPECT_FALSE(parseScheme("fs26", &parsed));
}

// Each coder the table names is in the codec registry with the scheme's code size, and every
// choice of legacy decode and encoder picks one of the row's coders.
TEST(SchemeTable, EveryCoderIsARegisteredCodecOfTheSchemesBits) {
  for (const SchemeInfo& s : kSchemes) {
    ASSERT_FALSE(s.coders[0].empty()) << s.name;
    EXPECT_EQ(s.coders[1].empty(), s.choice == CoderChoice::none) << s.name;
    for (std::string_view name : s.coders) {
      if (name.empty()) continue;
      const DirectionCodec* c = findCodec(name);
      ASSERT_NE(c, nullptr) << s.name << ": " << name << " is not in the registry";
      EXPECT_EQ(c->bits(), s.bits) << name;
    }
    for (LegacyDecode how : {LegacyDecode::edge, LegacyDecode::centre})
      for (RingEncoder e : {RingEncoder::nearest, RingEncoder::rounding}) {
        const std::string_view coder = schemeCoder(s.id, how, e);
        EXPECT_TRUE(coder == s.coders[0] || coder == s.coders[1]) << s.name << ": " << coder;
        EXPECT_EQ(schemeCodec(s.id, how, e).name(), coder);
        EXPECT_EQ(coderName(s.id, how, e), coder);
      }
  }
}

// The C interface knows every row: its name and id, an encode and decode, the byte layout (the
// same bytes as the map writer's), a trailer.
TEST(SchemeTable, TheCInterfaceTakesEveryRow) {
  const std::string choices = povcodec_scheme_choices();
  for (const SchemeInfo& s : kSchemes) {
    const int id = static_cast<int>(s.id);
    const std::string name(s.name);
    EXPECT_EQ(povcodec_scheme_id(name.c_str()), id);
    ASSERT_NE(povcodec_scheme_name(id), nullptr) << name;
    EXPECT_EQ(povcodec_scheme_name(id), name);
    EXPECT_NE(choices.find('"' + name + '"'), std::string::npos) << choices;
    const uint32_t code = povcodec_encode(id, 0.3, -0.8, 0.52);
    ASSERT_NE(code, POVCODEC_NO_CODE) << name;
    EXPECT_LT(code, uint64_t{1} << s.bits) << name;
    double out[3];
    EXPECT_EQ(povcodec_decode(id, code, out), 0) << name;
    PhotonRecord r{};
    writeDirectionCode(s.id, code, r);
    unsigned char bytes[3] = {0, 0, 0};
    ASSERT_EQ(povcodec_put_direction(id, code, bytes), 0) << name;
    EXPECT_EQ(std::memcmp(bytes, r.direction, 3), 0) << name;
    EXPECT_EQ(povcodec_get_direction(id, bytes), readDirectionCode(s.id, r)) << name;
    unsigned char trailer[POVCODEC_TRAILER_BYTES];
    EXPECT_EQ(povcodec_trailer(id, 0, 0, trailer), 0) << name;
    EXPECT_EQ(trailer[12], id) << name;
  }
  const int unknown = static_cast<int>(kSchemes.size());
  EXPECT_EQ(povcodec_scheme_name(unknown), nullptr);
  EXPECT_EQ(povcodec_encode(unknown, 0.3, -0.8, 0.52), POVCODEC_NO_CODE);
  EXPECT_EQ(povcodec_encode(-1, 0.3, -0.8, 0.52), POVCODEC_NO_CODE);
  EXPECT_EQ(povcodec_abi_version(), POVCODEC_ABI_VERSION);
}

// A trailer naming each row parses back to it, with the row's table checksum.
TEST(SchemeTable, EveryRowsTrailerParses) {
  for (const SchemeInfo& s : kSchemes) {
    Trailer t;
    t.scheme = s.id;
    t.tableChecksum = schemeTableChecksum(s.id);
    EXPECT_EQ(t.tableChecksum, s.tableChecksum);
    const auto bytes = serializeTrailer(t);
    auto parsed = parseTrailer(bytes.data(), bytes.size(), "t", 0);
    ASSERT_TRUE(parsed) << s.name << ": " << parsed.error().describe();
    EXPECT_EQ(parsed->scheme, s.id);
  }
}

std::string helpOf(const std::string& command) {
  const std::string cmd = std::string("'") + POVCODEC_BINARY + "' " + command + " --help 2>&1";
  std::string text;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
    pclose(p);
  }
  return text;
}

// Every option of the povcodec tool that takes a scheme offers every row: its --help line (the
// first that starts with it: the option's own, not a description naming it) lists the name among
// the choices, "--to legacy|fs264|tuned16|oct24" (src/cli/help.cpp).
TEST(SchemeTable, EverySchemeOptionOfTheToolOffersEveryRow) {
  const struct {
    const char* command;
    const char* option;  // as the help line starts, after the indent
  } options[] = {{"convert", "--to"},     {"convert", "--from"},   {"stats", "--against"},
                 {"info", "--from"},      {"render", "--from"},    {"compare", "--from "},
                 {"compare", "--from-a"}, {"compare", "--from-b"}, {"scheme", "SCHEME"}};
  for (const auto& o : options) {
    const std::string help = helpOf(o.command);
    std::string line;
    for (size_t at = 0; at < help.size();) {
      const size_t end = std::min(help.find('\n', at), help.size());
      const std::string l = help.substr(at, end - at);
      if (line.empty() && l.find_first_not_of(' ') != std::string::npos &&
          l.substr(l.find_first_not_of(' ')).starts_with(o.option))
        line = l;
      at = end + 1;
    }
    ASSERT_FALSE(line.empty()) << "povcodec " << o.command << " --help has no " << o.option;
    for (const SchemeInfo& s : kSchemes)
      EXPECT_TRUE(std::regex_search(line, std::regex("[ |,]" + std::string(s.name) + "([|, .]|$)")))
          << "povcodec " << o.command << " " << o.option << " does not offer " << s.name << ": "
          << line;
  }
}

}  // namespace
}  // namespace povcodec
