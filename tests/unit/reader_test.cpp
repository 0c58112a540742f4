// The reader: bit-exact reads, byte order, the trailer, hostile files, the parallel read.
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

TEST(MapReader, ReadsSyntheticPovRayLayoutBitExact) {
  TempDir dir;
  const auto s = test::syntheticRecords(100, 1), m = test::syntheticRecords(33, 2);
  test::writeBytes(dir.file("a.ph"), test::syntheticMapBytes(s, m));
  auto r = readAll(dir.file("a.ph"));
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_TRUE(sameRecords(r->surface, s));
  EXPECT_TRUE(sameRecords(r->media, m));
  EXPECT_EQ(r->layout.scheme, DirectionScheme::legacy);
  EXPECT_FALSE(r->layout.trailer);
  EXPECT_EQ(r->layout.endian, Endian::little);
}

TEST(MapReader, RecognisesBigEndianMap) {
  TempDir dir;
  auto s = test::syntheticRecords(10, 5);
  std::vector<uint8_t> b;
  test::appendCount(b, 10, true);
  const uint8_t* p = reinterpret_cast<const uint8_t*>(s.data());
  b.insert(b.end(), p, p + s.size() * 20);
  test::appendCount(b, 0, true);
  test::writeBytes(dir.file("be.ph"), b);
  auto r = readAll(dir.file("be.ph"));
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->layout.endian, Endian::big);
  EXPECT_EQ(r->surface.size(), 10u);
  EXPECT_TRUE(sameRecords(r->surface, s));
  // Location bytes are swapped to native order when read as floats.
  float loc[3];
  photonLocation(s[0], Endian::big, loc);
  uint32_t raw, native;
  std::memcpy(&raw, &s[0].loc[0], 4);
  std::memcpy(&native, &loc[0], 4);
  EXPECT_EQ(native, __builtin_bswap32(raw));
}

struct Hostile {
  const char* name;
  std::vector<uint8_t> bytes;
  const char* expect;  // substring of the one-line error
};

TEST(MapReader, HostileFilesGetOneLineErrorsWithOffsets) {
  TempDir dir;
  const auto rec = test::syntheticRecords(3, 6);
  auto good = test::syntheticMapBytes(rec, {});
  std::vector<Hostile> cases;
  cases.push_back({"empty", {}, "byte 0: empty file"});
  for (int n = 1; n <= 7; ++n) {
    std::vector<uint8_t> b(good.begin(), good.begin() + n);
    cases.push_back({"short", b, n < 4 ? "truncated surface photon count" : "needs"});
  }
  {
    std::vector<uint8_t> b;
    test::appendCount(b, -5);
    test::appendCount(b, 0);
    cases.push_back({"negative", b, "byte 0: negative surface photon count -5"});
  }
  {
    auto b = good;
    b[0] = 200;  // count larger than the file
    cases.push_back({"large", b, "byte 0: surface photon count 200 needs"});
  }
  {
    auto b = good;
    b.resize(b.size() - 10);  // truncated record (and the media count gone)
    cases.push_back({"truncated", b, "byte 0: surface photon count 3 needs"});
  }
  {
    auto b = good;
    for (uint8_t junk = 1; junk <= 5; ++junk) b.push_back(junk);  // where a trailer would be
    cases.push_back(
        {"junk", b, "byte 68: 5 bytes after the media section are not a povcodec trailer"});
  }
  {
    std::vector<uint8_t> b;
    test::appendCount(b, 0);
    test::appendCount(b, -1);
    cases.push_back({"negmedia", b, "byte 4: negative media photon count -1"});
  }
  for (size_t i = 0; i < cases.size(); ++i) {
    // Built by appends: GCC 12 warns (-Wrestrict, a false positive) on "h" + to_string + ".ph".
    std::string name = "h";
    name += std::to_string(i);
    name += ".ph";
    const std::string path = dir.file(name);
    test::writeBytes(path, cases[i].bytes);
    const std::string e = errorOf(path);
    EXPECT_NE(e.find(cases[i].expect), std::string::npos) << cases[i].name << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
  }
}

TEST(MapReader, DamagedTrailerIsDetected) {
  TempDir dir;
  const auto s = test::syntheticRecords(4, 7);
  ConvertOptions o;
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(s, {}));
  ASSERT_TRUE(convertMap(dir.file("in.ph"), dir.file("out.ph"), o));
  const auto good = test::readBytes(dir.file("out.ph"));
  const uint64_t t = good.size() - kTrailerBytes;
  struct Damage {
    uint64_t at;
    const char* expect;
  };
  for (Damage d : {Damage{t + 28, "trailer CRC mismatch"}, Damage{t + 2, "not a povcodec trailer"},
                   Damage{10, "body CRC mismatch"}}) {
    auto b = good;
    b[d.at] ^= 0x40;
    test::writeBytes(dir.file("bad.ph"), b);
    const std::string e = errorOf(dir.file("bad.ph"));
    EXPECT_NE(e.find(d.expect), std::string::npos) << e;
  }
  // A valid trailer CRC over an unknown version or a foreign table checksum.
  for (auto [field, expect] : {std::pair{8, "unknown trailer version 2"},
                               std::pair{16, "table checksum does not match"}}) {
    auto b = good;
    b[t + field] += 1;
    const uint32_t crc = crc32Update(0, &b[t], 28);
    for (int i = 0; i < 4; ++i) b[t + 28 + i] = static_cast<uint8_t>(crc >> (8 * i));
    test::writeBytes(dir.file("bad.ph"), b);
    const std::string e = errorOf(dir.file("bad.ph"));
    EXPECT_NE(e.find(expect), std::string::npos) << e;
  }
}

// The oct24 trailer: scheme id 3 and a checksum of its own constants; a wrong checksum, an
// unknown scheme id or another scheme's checksum are refused with one line.
TEST(MapReader, Oct24TrailerIsChecked) {
  TempDir dir;
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(test::syntheticRecords(5, 33), {}));
  ConvertOptions o;
  o.to = DirectionScheme::oct24;
  ASSERT_TRUE(convertMap(dir.file("in.ph"), dir.file("out.ph"), o));
  const auto good = test::readBytes(dir.file("out.ph"));
  const uint64_t t = good.size() - kTrailerBytes;
  auto le32 = [&](const std::vector<uint8_t>& b, uint64_t at) {
    return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) | (uint32_t(b[at + 3]) << 24);
  };
  EXPECT_EQ(le32(good, t + 12), 3u);
  EXPECT_EQ(le32(good, t + 16), schemeTableChecksum(DirectionScheme::oct24));
  for (DirectionScheme other :
       {DirectionScheme::legacy, DirectionScheme::fs264, DirectionScheme::tuned16})
    EXPECT_NE(schemeTableChecksum(DirectionScheme::oct24), schemeTableChecksum(other));
  auto put = [](std::vector<uint8_t>& b, uint64_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
  };
  struct Case {
    uint64_t field;
    uint32_t value;
    const char* expect;
  };
  for (Case c : {Case{16, schemeTableChecksum(DirectionScheme::oct24) ^ 1,
                      "table checksum does not match this build's oct24 table"},
                 Case{16, schemeTableChecksum(DirectionScheme::fs264),
                      "table checksum does not match this build's oct24 table"},
                 Case{12, 5, "unknown direction scheme id 5"}}) {
    auto b = good;
    put(b, t + c.field, c.value);
    put(b, t + 28, crc32Update(0, &b[t], 28));
    test::writeBytes(dir.file("bad.ph"), b);
    const std::string e = errorOf(dir.file("bad.ph"));
    EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    EXPECT_NE(e.find("byte " + std::to_string(t + c.field)), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);
  }
  // A damaged oct24 trailer (its CRC no longer holds) and a damaged body.
  for (auto [at, expect] : {std::pair{t + 13, "trailer CRC mismatch"},
                            std::pair{uint64_t{4 + 18}, "body CRC mismatch"}}) {
    auto b = good;
    b[at] ^= 0x10;
    test::writeBytes(dir.file("bad.ph"), b);
    const std::string e = errorOf(dir.file("bad.ph"));
    EXPECT_NE(e.find(expect), std::string::npos) << e;
  }
}

// readAll on two workers (a regular file of 2^20 records or more is split between them) hands
// out every record once, in file order within each worker, with the right sections and
// indices, and checks the trailer's CRC over the parts as next() does over the whole.
TEST(MapReader, ReadAllOnTwoWorkersMatchesNext) {
  TempDir dir;
  struct Case {
    size_t surface, media;
  };
  // The split falls inside the surface section, on the media count, inside the media section;
  // no media photon (the count after the last part), no surface photon.
  for (Case c : {Case{900000, 300000}, Case{600000, 600000}, Case{200000, 1000000},
                 Case{1100000, 0}, Case{0, 1100000}}) {
    const auto s = test::syntheticRecords(c.surface, 3), m = test::syntheticRecords(c.media, 4);
    test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(s, m));
    ConvertOptions o;
    o.to = DirectionScheme::legacy;  // the same records, with a trailer and its body CRC
    o.legacyTrailer = true;
    ASSERT_TRUE(convertMap(dir.file("in.ph"), dir.file("t.ph"), o));
    for (const char* name : {"in.ph", "t.ph"}) {
      const auto want = readAll(dir.file(name));
      ASSERT_TRUE(want) << want.error().describe();
      auto r = MapReader::open(dir.file(name));
      ASSERT_TRUE(r) << r.error().describe();
      std::vector<PhotonRecord> got[2][2];  // worker, section
      std::array<std::vector<uint64_t>, 2> firsts;
      auto done = r->readAll(2, 1000, [&](int w, const Chunk& k, std::span<const PhotonRecord> x) {
        const int sec = k.section == Section::surface ? 0 : 1;
        firsts[w].push_back(k.first);
        got[w][sec].insert(got[w][sec].end(), x.begin(), x.end());
      });
      ASSERT_TRUE(done) << done.error().describe();
      for (int sec = 0; sec < 2; ++sec) {
        std::vector<PhotonRecord> all = got[0][sec];
        all.insert(all.end(), got[1][sec].begin(), got[1][sec].end());
        EXPECT_TRUE(sameRecords(all, sec == 0 ? want->surface : want->media))
            << name << " " << c.surface << " " << c.media << " section " << sec;
      }
      EXPECT_FALSE(firsts[1].empty()) << "the second worker read nothing";
    }
    // A damaged body fails the CRC check, wherever the damage is.
    for (uint64_t at : {uint64_t{10}, uint64_t{20} * (c.surface + c.media) - 5}) {
      auto b = test::readBytes(dir.file("t.ph"));
      b[at] ^= 0x40;
      test::writeBytes(dir.file("bad.ph"), b);
      auto r = MapReader::open(dir.file("bad.ph"));
      ASSERT_TRUE(r);
      auto done = r->readAll(2, 1000, [](int, const Chunk&, std::span<const PhotonRecord>) {});
      ASSERT_FALSE(done);
      EXPECT_NE(done.error().message.find("body CRC mismatch"), std::string::npos)
          << done.error().describe();
    }
  }
}

}  // namespace
}  // namespace povcodec
