// The help formatter's pieces (src/cli/help.h): the closest-word suggestion and the wrapping.
#include "help.h"

#include <gtest/gtest.h>

#include <sstream>

namespace povcodec::cli {
namespace {

TEST(ClosestWord, SuggestsOneEditPerThreeCharacters) {
  const std::vector<std::string> commands = {"convert", "info", "compare", "scheme", "stats"};
  EXPECT_EQ(closestWord("covnert", commands), "convert");  // a swap of neighbours is one edit
  EXPECT_EQ(closestWord("comapre", commands), "compare");
  EXPECT_EQ(closestWord("inf", commands), "info");
  EXPECT_EQ(closestWord("nosuch", commands), "");
  EXPECT_EQ(closestWord("zz", commands), "");
  const std::vector<std::string> options = {"--to", "--from", "--max-angle", "--version"};
  EXPECT_EQ(closestWord("--too", options), "--to");
  EXPECT_EQ(closestWord("--max-angel", options), "--max-angle");
  EXPECT_EQ(closestWord("--versoin", options), "--version");
  EXPECT_EQ(closestWord("--max", options), "--max-angle");  // the one option the word begins
  EXPECT_EQ(closestWord("--bogus", options), "");
}

TEST(Wrap, KeepsEveryLineWithinTheWidthAndIndentsTheRest) {
  const std::string text =
      "Re-encode photon directions (legacy, FS264, tuned16, oct24), keeping record order, "
      "locations, colours and info bytes bit for bit.\nA second paragraph.";
  const std::string out = wrap(text, 40, 4, 10);
  std::istringstream lines(out);
  std::string line;
  bool first = true;
  while (std::getline(lines, line)) {
    EXPECT_LE(line.size() + (first ? 10 : 0), 40u) << line;
    if (!first) {
      EXPECT_EQ(line.rfind("    ", 0), 0u) << line;
    }
    first = false;
  }
  EXPECT_NE(out.find("\n    A second paragraph."), std::string::npos) << out;
}

}  // namespace
}  // namespace povcodec::cli
