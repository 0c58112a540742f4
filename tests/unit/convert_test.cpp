// convert: every byte but the direction code kept, the translation table and loop against
// the codecs, oct24, many chunks.
#include "povcodec/format/convert.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstring>
#include <random>

#include "map_test_util.h"
#include "povcodec/analysis/direction_sets.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/octahedral.h"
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
    RingEncoder encoder;
    const char *source, *target;
  };
  using S = DirectionScheme;
  const Pair pairs[] = {
      {S::legacy, S::fs264, LegacyDecode::centre, RingEncoder::nearest, "legacy-centre",
       "fs264-nearest"},
      {S::legacy, S::fs264, LegacyDecode::edge, RingEncoder::nearest, "legacy-edge",
       "fs264-nearest"},
      {S::legacy, S::fs264, LegacyDecode::centre, RingEncoder::seed, "legacy-centre", "fs264-seed"},
      {S::legacy, S::tuned16, LegacyDecode::centre, RingEncoder::nearest, "legacy-centre",
       "tuned16"},
      {S::fs264, S::legacy, LegacyDecode::centre, RingEncoder::nearest, "fs264-nearest",
       "legacy-centre"},
      {S::tuned16, S::fs264, LegacyDecode::centre, RingEncoder::nearest, "tuned16",
       "fs264-nearest"},
      {S::fs264, S::tuned16, LegacyDecode::centre, RingEncoder::nearest, "fs264-nearest",
       "tuned16"},
      {S::legacy, S::oct24, LegacyDecode::edge, RingEncoder::nearest, "legacy-edge", "oct12-rtn"},
      {S::fs264, S::oct24, LegacyDecode::centre, RingEncoder::nearest, "fs264-nearest",
       "oct12-rtn"},
      {S::tuned16, S::oct24, LegacyDecode::centre, RingEncoder::nearest, "tuned16", "oct12-rtn"},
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
      buildTranslation(S::fs264, S::fs264, LegacyDecode::centre, RingEncoder::nearest);
  for (uint32_t c = 0; c < same.size(); ++c) ASSERT_EQ(same[c], c);
  // From oct24's 2^24 codes there is no table: translateCodes decodes and encodes each code,
  // the same function (codes above the last direction included, which decode as +X).
  EXPECT_TRUE(
      buildTranslation(S::oct24, S::fs264, LegacyDecode::centre, RingEncoder::nearest).empty());
  const DirectionCodec* oct = findCodec("oct12-rtn");
  ASSERT_TRUE(oct);
  SplitMix64 rng(5);
  std::vector<uint32_t> codes(5000), out(5000);
  for (uint32_t& c : codes) c = static_cast<uint32_t>(rng.next() & 0xffffff);
  codes[0] = kOct24CodeCount - 1, codes[1] = kOct24CodeCount, codes[2] = 0xffffff;
  for (auto [to, name] :
       {std::pair{S::fs264, "fs264-nearest"}, std::pair{S::legacy, "legacy-centre"},
        std::pair{S::tuned16, "tuned16"}}) {
    translateCodes(S::oct24, to, LegacyDecode::centre, RingEncoder::nearest, codes, out);
    const DirectionCodec* target = findCodec(name);
    for (size_t i = 0; i < codes.size(); ++i)
      ASSERT_EQ(out[i], target->encode(oct->decode(codes[i]))) << name << ", code " << codes[i];
  }
  translateCodes(S::oct24, S::oct24, LegacyDecode::centre, RingEncoder::nearest, codes, out);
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
    // convert computes on first use; all are counted.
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

}  // namespace
}  // namespace povcodec
