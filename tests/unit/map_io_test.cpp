// The reader and writer: bit-exact round trips, the trailer, byte order, and hostile files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstring>
#include <random>

#include "povcodec/analysis/direction_sets.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/format/convert.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/map_writer.h"
#include "test_util.h"

namespace povcodec {
namespace {

using test::TempDir;

struct ReadBack {
  std::vector<PhotonRecord> surface, media;
  MapLayout layout;
};

Result<ReadBack> readAll(const std::string& path, ReadOptions o = {}) {
  auto r = MapReader::open(path, o);
  if (!r) return povcodec::unexpected(r.error());
  ReadBack out;
  std::vector<PhotonRecord> buf(7);  // small chunks: exercises chunk boundaries
  for (;;) {
    auto c = r->next(buf);
    if (!c) return povcodec::unexpected(c.error());
    if (c->count == 0) break;
    auto& dst = c->section == Section::surface ? out.surface : out.media;
    dst.insert(dst.end(), buf.begin(), buf.begin() + c->count);
  }
  out.layout = r->layout();
  return out;
}

bool sameRecords(const std::vector<PhotonRecord>& a, const std::vector<PhotonRecord>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(PhotonRecord)) == 0);
}

std::string errorOf(const std::string& path) {
  auto r = readAll(path);
  return r ? std::string("no error") : r.error().describe();
}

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

TEST(Convert, RefusesToWriteOverItsInput) {
  TempDir dir;
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(test::syntheticRecords(2, 8), {}));
  const auto before = test::readBytes(dir.file("in.ph"));
  auto r = convertMap(dir.file("in.ph"), dir.file("in.ph"), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().describe().find("is the input file"), std::string::npos);
  std::filesystem::create_hard_link(dir.file("in.ph"), dir.file("link.ph"));
  EXPECT_FALSE(convertMap(dir.file("in.ph"), dir.file("link.ph"), {}));
  EXPECT_EQ(test::readBytes(dir.file("in.ph")), before);
}

TEST(Convert, KeepsEverythingButDirectionBytes) {
  TempDir dir;
  // Synthetic legacy map with codes POV-Ray writes (theta -63..63), random otherwise.
  auto s = test::syntheticRecords(500, 9), m = test::syntheticRecords(200, 10);
  for (auto* v : {&s, &m})
    for (auto& r : *v)
      r.direction[0] = static_cast<uint8_t>(static_cast<int8_t>(r.direction[0] % 64));
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(s, m));
  ConvertOptions to;
  ASSERT_TRUE(convertMap(dir.file("in.ph"), dir.file("fs.ph"), to));
  to.to = DirectionScheme::legacy;
  auto back = convertMap(dir.file("fs.ph"), dir.file("back.ph"), to);
  ASSERT_TRUE(back) << back.error().describe();
  EXPECT_EQ(back->from, DirectionScheme::fs264);
  auto a = readAll(dir.file("in.ph")), b = readAll(dir.file("fs.ph")),
       c = readAll(dir.file("back.ph"));
  ASSERT_TRUE(a && b && c);
  for (auto [x, y] : {std::pair{&a->surface, &b->surface}, std::pair{&a->media, &b->media},
                      std::pair{&a->surface, &c->surface}, std::pair{&a->media, &c->media}}) {
    ASSERT_EQ(x->size(), y->size());
    for (size_t i = 0; i < x->size(); ++i)
      ASSERT_EQ(std::memcmp(&(*x)[i], &(*y)[i], 17), 0) << "record " << i;
  }
}

// The writer's and reader's CRC (ISA-L: PCLMUL folding where the CPU has it) is zlib's
// (crc32Update), for every length around the 16- and 64-byte block edges, every alignment, and when
// continued.
TEST(Crc32Fast, EqualsZlibAtEveryLengthAlignmentAndSplit) {
  std::mt19937 rng(11);
  std::vector<uint8_t> data((5u << 20) + 64);
  for (auto& b : data) b = static_cast<uint8_t>(rng());
  for (size_t offset = 0; offset < 16; ++offset)
    for (size_t n = 0; n <= 1100; ++n)
      ASSERT_EQ(crc32Fast(0, data.data() + offset, n), crc32Update(0, data.data() + offset, n))
          << "offset " << offset << " length " << n;
  const uint32_t whole = crc32Update(0, data.data(), data.size());  // zlib
  EXPECT_EQ(crc32Fast(0, data.data(), data.size()), whole);
  for (size_t split : {1u, 15u, 63u, 64u, 65u, 4097u, 1u << 20}) {
    const uint32_t first = crc32Fast(0, data.data(), split);
    EXPECT_EQ(crc32Fast(first, data.data() + split, data.size() - split), whole) << split;
  }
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

// Each record of `got` is the record of `in` with its direction code put through `table`, every
// other byte as it was.
void expectTranslated(const std::vector<PhotonRecord>& in, const std::vector<PhotonRecord>& got,
                      DirectionScheme from, DirectionScheme to,
                      const std::vector<uint32_t>& table) {
  ASSERT_EQ(got.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    PhotonRecord expect = in[i];
    writeDirectionCode(to, table[readDirectionCode(from, expect)], expect);
    ASSERT_EQ(std::memcmp(&expect, &got[i], sizeof expect), 0) << "record " << i;
  }
}

// convert's in-place translation loop gives exactly the bytes of the per-record reference
// (readDirectionCode, the table, writeDirectionCode) for every 16-bit source code, and counts
// the legacy codes POV-Ray never writes.
TEST(Convert, TranslationLoopEqualsPerRecordReference) {
  TempDir dir;
  auto s = test::syntheticRecords(1 << 16, 14);
  for (uint32_t c = 0; c < s.size(); ++c) {
    writeDirectionCode(DirectionScheme::legacy, static_cast<uint16_t>(c), s[c]);
    s[c].direction[2] = static_cast<uint8_t>(c * 7);  // padding POV-Ray leaves uninitialised
  }
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(s, {}));
  uint64_t undefined = 0;
  for (uint32_t c = 0; c < s.size(); ++c) undefined += isUndefinedLegacyCode(c);
  for (auto [from, to, in, out] :
       {std::tuple{DirectionScheme::legacy, DirectionScheme::fs264, "in.ph", "fs.ph"},
        std::tuple{DirectionScheme::fs264, DirectionScheme::legacy, "fs.ph", "back.ph"}}) {
    const auto before = readAll(dir.file(in));
    ASSERT_TRUE(before);
    ConvertOptions o;
    o.to = to;
    auto rep = convertMap(dir.file(in), dir.file(out), o);
    ASSERT_TRUE(rep) << rep.error().describe();
    EXPECT_EQ(rep->undefinedSourceCodes, from == DirectionScheme::legacy ? undefined : 0u);
    const auto table = buildTranslation(from, to, o.legacyDecode, o.encoder);
    const auto after = readAll(dir.file(out));
    ASSERT_TRUE(after);
    ASSERT_NO_FATAL_FAILURE(expectTranslated(before->surface, after->surface, from, to, table));
  }
}

// The translation table (built through the codecs' batch forms) is, code for code, the scalar
// encode(decode(c)) of the codecs convert names, for every pair of schemes and option.
TEST(Convert, TranslationTableIsEncodeOfDecodeForEveryCode) {
  struct Pair {
    DirectionScheme from, to;
    LegacyDecode legacyDecode;
    Fs264Encoder encoder;
    const char *source, *target;
  };
  using S = DirectionScheme;
  const Pair pairs[] = {
      {S::legacy, S::fs264, LegacyDecode::centre, Fs264Encoder::nearest, "legacy-centre",
       "fs264-nearest"},
      {S::legacy, S::fs264, LegacyDecode::edge, Fs264Encoder::nearest, "legacy-edge",
       "fs264-nearest"},
      {S::legacy, S::fs264, LegacyDecode::centre, Fs264Encoder::seed, "legacy-centre",
       "fs264-seed"},
      {S::legacy, S::tuned16, LegacyDecode::centre, Fs264Encoder::nearest, "legacy-centre",
       "tuned16"},
      {S::fs264, S::legacy, LegacyDecode::centre, Fs264Encoder::nearest, "fs264-nearest",
       "legacy-centre"},
      {S::tuned16, S::fs264, LegacyDecode::centre, Fs264Encoder::nearest, "tuned16",
       "fs264-nearest"},
      {S::fs264, S::tuned16, LegacyDecode::centre, Fs264Encoder::nearest, "fs264-nearest",
       "tuned16"},
      {S::legacy, S::oct24, LegacyDecode::edge, Fs264Encoder::nearest, "legacy-edge", "oct12-rtn"},
      {S::fs264, S::oct24, LegacyDecode::centre, Fs264Encoder::nearest, "fs264-nearest",
       "oct12-rtn"},
      {S::tuned16, S::oct24, LegacyDecode::centre, Fs264Encoder::nearest, "tuned16", "oct12-rtn"},
  };
  for (const Pair& p : pairs) {
    const auto table = buildTranslation(p.from, p.to, p.legacyDecode, p.encoder);
    const DirectionCodec* source = findCodec(p.source);
    const DirectionCodec* target = findCodec(p.target);
    ASSERT_TRUE(source && target);
    ASSERT_EQ(table.size(), 1u << 16);
    for (uint32_t c = 0; c < table.size(); ++c)
      ASSERT_EQ(table[c], target->encode(source->decode(c)))
          << p.source << " -> " << p.target << ", code " << c;
  }
  const auto same =
      buildTranslation(S::fs264, S::fs264, LegacyDecode::centre, Fs264Encoder::nearest);
  for (uint32_t c = 0; c < same.size(); ++c) ASSERT_EQ(same[c], c);
  // From oct24's 2^24 codes there is no table: translateCodes decodes and encodes each code,
  // the same function (codes above the last direction included, which decode as +X).
  EXPECT_TRUE(
      buildTranslation(S::oct24, S::fs264, LegacyDecode::centre, Fs264Encoder::nearest).empty());
  const DirectionCodec* oct = findCodec("oct12-rtn");
  ASSERT_TRUE(oct);
  SplitMix64 rng(5);
  std::vector<uint32_t> codes(5000), out(5000);
  for (uint32_t& c : codes) c = static_cast<uint32_t>(rng.next() & 0xffffff);
  codes[0] = kOct24CodeCount - 1, codes[1] = kOct24CodeCount, codes[2] = 0xffffff;
  for (auto [to, name] :
       {std::pair{S::fs264, "fs264-nearest"}, std::pair{S::legacy, "legacy-centre"},
        std::pair{S::tuned16, "tuned16"}}) {
    translateCodes(S::oct24, to, LegacyDecode::centre, Fs264Encoder::nearest, codes, out);
    const DirectionCodec* target = findCodec(name);
    for (size_t i = 0; i < codes.size(); ++i)
      ASSERT_EQ(out[i], target->encode(oct->decode(codes[i]))) << name << ", code " << codes[i];
  }
  translateCodes(S::oct24, S::oct24, LegacyDecode::centre, Fs264Encoder::nearest, codes, out);
  EXPECT_EQ(out, codes);
}

// oct24 maps through convert: a legacy map to oct24 and back, record by record against the
// codecs; oct24 to oct24 copies every byte of the records; 24-bit codes in bytes 17-19 LE.
TEST(Convert, Oct24ThereAndBack) {
  TempDir dir;
  using S = DirectionScheme;
  auto s = test::syntheticRecords(20000, 31), m = test::syntheticRecords(3001, 32);
  for (auto* v : {&s, &m})
    for (auto& r : *v) r.direction[0] = static_cast<uint8_t>(int8_t(r.direction[0]) % 64);
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(s, m));
  ConvertOptions o;
  o.to = S::oct24;
  auto rep = convertMap(dir.file("in.ph"), dir.file("oct.ph"), o);
  ASSERT_TRUE(rep) << rep.error().describe();
  EXPECT_EQ(rep->from, S::legacy);
  const auto oct = readAll(dir.file("oct.ph"));
  ASSERT_TRUE(oct) << oct.error().describe();
  EXPECT_EQ(oct->layout.scheme, S::oct24);
  ASSERT_NO_FATAL_FAILURE(
      expectTranslated(s, oct->surface, S::legacy, S::oct24,
                       buildTranslation(S::legacy, S::oct24, o.legacyDecode, o.encoder)));
  const DirectionCodec* legacy = findCodec("legacy-centre");
  const DirectionCodec* octCodec = findCodec("oct12-rtn");
  for (size_t i = 0; i < m.size(); ++i) {
    const PhotonRecord& r = oct->media[i];
    const uint32_t want = octCodec->encode(legacy->decode(readDirectionCode(S::legacy, m[i])));
    ASSERT_EQ(r.direction[0] | (r.direction[1] << 8) | (r.direction[2] << 16), int(want)) << i;
  }
  // Back to legacy: per record, legacy's encode of oct24's decode (no table from 24 bits).
  o.to = S::legacy;
  rep = convertMap(dir.file("oct.ph"), dir.file("back.ph"), o);
  ASSERT_TRUE(rep) << rep.error().describe();
  EXPECT_EQ(rep->from, S::oct24);
  EXPECT_EQ(rep->undefinedSourceCodes, 0u);
  const auto back = readAll(dir.file("back.ph"));
  ASSERT_TRUE(back) << back.error().describe();
  for (auto [in, got] :
       {std::pair{&oct->surface, &back->surface}, std::pair{&oct->media, &back->media}}) {
    ASSERT_EQ(in->size(), got->size());
    for (size_t i = 0; i < in->size(); ++i) {
      PhotonRecord expect = (*in)[i];
      writeDirectionCode(
          S::legacy, legacy->encode(octCodec->decode(readDirectionCode(S::oct24, expect))), expect);
      ASSERT_EQ(std::memcmp(&expect, &(*got)[i], sizeof expect), 0) << "record " << i;
    }
  }
  // oct24 to oct24: the records as they were, codes above the last direction counted.
  auto b = test::readBytes(dir.file("oct.ph"));
  b.resize(b.size() - kTrailerBytes);
  b[4 + 17] = 0xff, b[4 + 18] = 0xff, b[4 + 19] = 0xff;  // the first record: code 2^24 - 1
  test::writeBytes(dir.file("raw.ph"), b);
  o.to = S::oct24;
  o.read.scheme = S::oct24;
  rep = convertMap(dir.file("raw.ph"), dir.file("same.ph"), o);
  ASSERT_TRUE(rep) << rep.error().describe();
  EXPECT_EQ(rep->undefinedSourceCodes, 1u);
  const auto same = test::readBytes(dir.file("same.ph"));
  ASSERT_EQ(same.size(), b.size() + kTrailerBytes);
  EXPECT_TRUE(std::equal(b.begin(), b.end(), same.begin()));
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
                 Case{12, 4, "unknown direction scheme id 4"}}) {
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

// Converts a map of these records legacy -> fs264 with both durabilities: every record comes out
// translated in its place, both counts and the trailer's body CRC hold, and both write the same
// bytes.
void expectConvertedInBothDurabilities(const std::vector<PhotonRecord>& s,
                                       const std::vector<PhotonRecord>& m) {
  TempDir dir;
  test::writeBytes(dir.file("in.ph"), test::syntheticMapBytes(s, m));
  for (const Durability d : {Durability::sync, Durability::none}) {
    ConvertOptions o;
    o.durability = d;
    const std::string out = d == Durability::sync ? "sync.ph" : "none.ph";
    auto rep = convertMap(dir.file("in.ph"), dir.file(out), o);
    ASSERT_TRUE(rep) << rep.error().describe();
    EXPECT_EQ(rep->surface, s.size());
    EXPECT_EQ(rep->media, m.size());
    // Random bytes: about half the codes are ones POV-Ray never writes, whose table entries
    // convert computes on first use (on either thread of the parallel path); all are counted.
    uint64_t undefined = 0;
    for (const auto* records : {&s, &m})
      for (const PhotonRecord& r : *records)
        undefined += isUndefinedLegacyCode(
            static_cast<uint16_t>(readDirectionCode(DirectionScheme::legacy, r)));
    EXPECT_EQ(rep->undefinedSourceCodes, undefined);
    const auto after = readAll(dir.file(out));  // checks the body CRC
    ASSERT_TRUE(after) << after.error().describe();
    const auto table = buildTranslation(DirectionScheme::legacy, DirectionScheme::fs264,
                                        o.legacyDecode, o.encoder);
    for (const auto& [in, got] : {std::pair{&s, &after->surface}, std::pair{&m, &after->media}})
      ASSERT_NO_FATAL_FAILURE(
          expectTranslated(*in, *got, DirectionScheme::legacy, DirectionScheme::fs264, table));
  }
  EXPECT_EQ(test::readBytes(dir.file("sync.ph")), test::readBytes(dir.file("none.ph")));
}

// A map of many chunks in both sections, the surface ending inside a chunk (the writes run
// behind the reads on a second thread, in buffers that are reused).
TEST(Convert, ManyChunksInBothSections) {
  expectConvertedInBothDurabilities(test::syntheticRecords(70001, 21),
                                    test::syntheticRecords(40003, 22));
}

// From a regular file of 2^20 records or more convert reads, translates and writes the two
// halves on two threads at once (pread/pwrite, MapWriter::Part), wherever the split falls:
// inside the surface section, on the media count, inside the media section, no media photon,
// no surface photon.
TEST(Convert, InPartsAtEverySplit) {
  struct Case {
    size_t surface, media;
  };
  for (Case c : {Case{900000, 300001}, Case{600000, 600000}, Case{200001, 1000000},
                 Case{1100001, 0}, Case{0, 1100001}}) {
    SCOPED_TRACE(std::to_string(c.surface) + " + " + std::to_string(c.media));
    const auto s = test::syntheticRecords(c.surface, 5), m = test::syntheticRecords(c.media, 6);
    TempDir dir;
    test::writeBytes(dir.file("probe.ph"), test::syntheticMapBytes(s, m));
    ASSERT_TRUE(MapReader::open(dir.file("probe.ph"))->readsInParallel(2));
    ASSERT_NO_FATAL_FAILURE(expectConvertedInBothDurabilities(s, m));
  }
}

}  // namespace
}  // namespace povcodec

namespace povcodec {
namespace {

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
      auto done = r->readAll(2, 1000, [&](int w, const Chunk& k, std::span<PhotonRecord> x) {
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
