// docs/format.md against the code: every scheme the trailer can name has its row in the trailer
// table, with this build's table checksum, and its row in the bytes 17-19 table, whose bytes
// are the ones writeDirectionCode puts there (for the layouts this test knows; a new layout gets
// its row checked for presence). A scheme added without its rows fails here.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "povcodec/format/photon_map.h"
#include "povcodec/format/trailer.h"

namespace povcodec {
namespace {

// The lines of docs/format.md from the heading `heading` up to the next heading of any level.
std::vector<std::string> section(const std::string& heading) {
  std::ifstream in(std::string(POVCODEC_SOURCE_DIR) + "/docs/format.md");
  std::vector<std::string> lines;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("#")) inside = line == heading;
    if (inside) lines.push_back(line);
  }
  return lines;
}

// Every scheme id the code knows, in id order (they are numbered from 0 without gaps).
std::vector<DirectionScheme> schemes() {
  std::vector<DirectionScheme> out;
  for (uint32_t id = 0; schemeName(static_cast<DirectionScheme>(id)) != "unknown"; ++id)
    out.push_back(static_cast<DirectionScheme>(id));
  return out;
}

std::string hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

TEST(DocsFormat, TrailerTableHasEverySchemeWithItsChecksum) {
  const auto lines = section("### The trailer");
  ASSERT_FALSE(lines.empty()) << "docs/format.md has no '### The trailer'";
  ASSERT_GE(schemes().size(), 3u);
  for (DirectionScheme s : schemes()) {
    const std::string name(schemeName(s));
    const std::string start = "| " + std::to_string(static_cast<uint32_t>(s)) + " | " + name + " |";
    const std::string checksum = hex(schemeTableChecksum(s));
    std::string quoted = "`";  // by appends: GCC 12 warns (-Wrestrict) on "`" + hex(...)
    quoted += checksum;
    quoted += '`';
    int rows = 0;
    for (const auto& l : lines)
      if (l.starts_with(start)) {
        ++rows;
        EXPECT_NE(l.find(quoted), std::string::npos)
            << name << ": the row does not state this build's checksum " << checksum << ": " << l;
      }
    EXPECT_EQ(rows, 1) << "docs/format.md's trailer table: no single row '" << start << "'";
  }
}

TEST(DocsFormat, BytesTableHasEverySchemeAsWritten) {
  const auto lines = section("### Bytes 17-19");
  ASSERT_FALSE(lines.empty()) << "docs/format.md has no '### Bytes 17-19'";
  // The table's own words for the three bytes of code 0x1234, per layout.
  PhotonRecord r{};
  for (DirectionScheme s : schemes()) {
    const std::string name(schemeName(s));
    const std::regex row("^\\| " + name + "( \\([^|]*\\))? \\|(.*)\\|$");
    std::smatch m;
    const std::string* found = nullptr;
    for (const auto& l : lines)
      if (std::regex_match(l, m, row)) found = &l;
    ASSERT_TRUE(found) << "docs/format.md's bytes 17-19 table has no row for " << name;
    writeDirectionCode(s, 0x1234, r);
    std::regex_match(*found, m, row);
    std::vector<std::string> cells;
    std::stringstream cellText(m[2].str());
    for (std::string c; std::getline(cellText, c, '|');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 3u) << *found;
    if (s == DirectionScheme::legacy) {
      // theta in byte 17, phi in byte 18 (the code's high and low bytes), byte 19 zero.
      EXPECT_EQ(r.direction[0], 0x12);
      EXPECT_EQ(r.direction[1], 0x34);
      EXPECT_EQ(r.direction[2], 0);
      EXPECT_NE(cells[0].find("theta"), std::string::npos) << *found;
      EXPECT_NE(cells[1].find("phi"), std::string::npos) << *found;
      EXPECT_NE(cells[2].find(" 0 "), std::string::npos) << *found;
    } else if (schemeInfo(s).layout == CodeLayout::code16) {
      // A 16-bit code in bytes 18-19, little-endian, byte 17 zero.
      EXPECT_EQ(r.direction[0], 0);
      EXPECT_EQ(r.direction[1], 0x34);
      EXPECT_EQ(r.direction[2], 0x12);
      EXPECT_NE(cells[0].find(" 0 "), std::string::npos) << *found;
      EXPECT_NE(cells[1].find("low byte"), std::string::npos) << *found;
      EXPECT_NE(cells[2].find("high byte"), std::string::npos) << *found;
    }
  }
}

}  // namespace
}  // namespace povcodec
