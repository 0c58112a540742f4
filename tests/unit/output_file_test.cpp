// The output rule of every file povcodec writes (io/output_file.h), through the library alone.
#include "povcodec/io/output_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace povcodec {
namespace {

using test::TempDir;

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string readText(const std::string& path) {
  const auto bytes = test::readBytes(path);
  return {bytes.begin(), bytes.end()};
}

Result<void> put(const std::string& path, const std::string& text, const OutputRules& r = {}) {
  auto out = OutputFile::create(path, r);
  if (!out) return povcodec::unexpected(out.error());
  if (auto ok = out->writeAll(text.data(), text.size()); !ok) return ok;
  return out->commit();
}

size_t entries(const TempDir& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++n;
  return n;
}

TEST(OutputFile, RefusesAnInputByInodeWhateverTheName) {
  TempDir dir;
  writeText(dir.file("in"), "map");
  ASSERT_EQ(::link(dir.file("in").c_str(), dir.file("hard").c_str()), 0);
  std::filesystem::create_symlink(dir.file("in"), dir.file("soft"));
  for (const char* out : {"in", "hard", "soft"}) {
    OutputRules r;
    r.inputs = {dir.file("in")};
    auto w = OutputFile::create(dir.file(out), r);
    ASSERT_FALSE(w) << out;
    EXPECT_NE(w.error().message.find("is the input file"), std::string::npos);
  }
  EXPECT_EQ(readText(dir.file("in")), "map");
  EXPECT_EQ(entries(dir), 3u);  // no temporary file
}

TEST(OutputFile, WritesThroughALinkAndKeepsTheMode) {
  TempDir dir;
  writeText(dir.file("target"), "old");
  ASSERT_EQ(::chmod(dir.file("target").c_str(), 0600), 0);
  std::filesystem::create_symlink("target", dir.file("link"));
  ASSERT_TRUE(put(dir.file("link"), "new"));
  EXPECT_TRUE(std::filesystem::is_symlink(dir.file("link")));
  EXPECT_EQ(readText(dir.file("target")), "new");
  struct stat st;
  ASSERT_EQ(::stat(dir.file("target").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  // A dangling link: its target is created, as cp does.
  std::filesystem::create_symlink("later", dir.file("dangling"));
  ASSERT_TRUE(put(dir.file("dangling"), "made"));
  EXPECT_EQ(readText(dir.file("later")), "made");
}

TEST(OutputFile, NoClobberAndDiscardLeaveOutAsItWas) {
  TempDir dir;
  writeText(dir.file("out"), "old");
  OutputRules r;
  r.noClobber = true;
  EXPECT_FALSE(put(dir.file("out"), "new", r));
  {
    auto w = OutputFile::create(dir.file("out"));  // destroyed without commit: discarded
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->writeAll("new", 3));
    EXPECT_EQ(entries(dir), 2u);  // the temporary file, beside OUT
  }
  EXPECT_EQ(readText(dir.file("out")), "old");
  EXPECT_EQ(entries(dir), 1u);
  // Created between create() and commit(): --no-clobber still holds at the rename.
  auto w = OutputFile::create(dir.file("late"), r);
  ASSERT_TRUE(w);
  writeText(dir.file("late"), "theirs");
  EXPECT_FALSE(w->commit());
  EXPECT_EQ(readText(dir.file("late")), "theirs");
  EXPECT_EQ(entries(dir), 2u);
}

TEST(OutputFile, NamesUpToTheSystemLimit) {
  TempDir dir;
  const std::string name(255, 'a');  // NAME_MAX on Linux file systems
  ASSERT_TRUE(put(dir.file(name), "x"));
  EXPECT_EQ(readText(dir.file(name)), "x");
  EXPECT_FALSE(OutputFile::create(""));
}

}  // namespace
}  // namespace povcodec
