// The writer: bit-exact round trips, the trailer, atomic output, gathered and direct writes.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstring>
#include <random>

#include "map_test_util.h"
#include "povcodec/analysis/direction_sets.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/map_writer.h"
#include "test_util.h"

namespace povcodec {
namespace {

using test::errorOf;
using test::readAll;
using test::ReadBack;
using test::sameRecords;
using test::TempDir;

TEST(MapWriter, RoundTripKeepsEveryByteAndAddsTrailer) {
  TempDir dir;
  const auto s = test::syntheticRecords(50, 3), m = test::syntheticRecords(0, 4);
  {
    auto w = MapWriter::create(dir.file("b.ph"), Endian::little);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->beginSection(Section::surface, s.size()));
    ASSERT_TRUE(w->write(s));
    ASSERT_TRUE(w->beginSection(Section::media, 0));
    ASSERT_TRUE(w->finish(DirectionScheme::fs264));
  }
  const auto bytes = test::readBytes(dir.file("b.ph"));
  auto plain = test::syntheticMapBytes(s, m);
  ASSERT_EQ(bytes.size(), plain.size() + kTrailerBytes);
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), bytes.begin()));
  auto r = readAll(dir.file("b.ph"));
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_TRUE(sameRecords(r->surface, s));
  EXPECT_EQ(r->layout.scheme, DirectionScheme::fs264);
  EXPECT_TRUE(r->layout.schemeFromTrailer);
  // --from overrides the trailer.
  auto o = readAll(dir.file("b.ph"), ReadOptions{DirectionScheme::legacy, std::nullopt});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->layout.scheme, DirectionScheme::legacy);
}

TEST(MapWriter, UnfinishedOutputLeavesNothingBehind) {
  TempDir dir;
  {
    auto w = MapWriter::create(dir.file("c.ph"), Endian::little);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->beginSection(Section::surface, 3));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(MapWriter, MissingFolderIsAnError) {
  TempDir dir;
  auto w = MapWriter::create(dir.file("no/such/dir/x.ph"), Endian::little);
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().describe().find("cannot create a file in"), std::string::npos);
}

// Small writes are gathered and large ones go straight to write(2), with writeback started
// every few MiB: the file is the same bytes whichever way the records arrive.
TEST(MapWriter, RecordByRecordAndLargeWritesGiveTheSameFile) {
  TempDir dir;
  const auto s = test::syntheticRecords(600000, 12), m = test::syntheticRecords(1000, 13);
  for (bool oneByOne : {false, true}) {
    auto w = MapWriter::create(dir.file(oneByOne ? "one.ph" : "big.ph"), Endian::little);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->beginSection(Section::surface, s.size()));
    if (oneByOne) {
      for (size_t i = 0; i < s.size(); ++i) ASSERT_TRUE(w->write(std::span(&s[i], 1)));
    } else {
      ASSERT_TRUE(w->write(s));
    }
    ASSERT_TRUE(w->beginSection(Section::media, m.size()));
    ASSERT_TRUE(w->write(m));
    ASSERT_TRUE(w->finish(DirectionScheme::fs264));
  }
  const auto one = test::readBytes(dir.file("one.ph")), big = test::readBytes(dir.file("big.ph"));
  const auto plain = test::syntheticMapBytes(s, m);
  ASSERT_EQ(one.size(), plain.size() + kTrailerBytes);
  EXPECT_EQ(one, big);
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), one.begin()));
  auto r = readAll(dir.file("one.ph"));  // the trailer's body CRC holds
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_TRUE(sameRecords(r->media, m));
}

}  // namespace
}  // namespace povcodec
