// The C interface (c_api.h) against the C++ code it wraps: the same codes and directions, the
// record byte layout, the trailer, and the map check's verdicts and messages.
#include "povcodec/c_api.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/codecs/tuned16.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/format/trailer.h"
#include "random_directions.h"
#include "test_util.h"

namespace povcodec {
namespace {

TEST(CApi, SchemeNamesAndIds) {
  EXPECT_EQ(povcodec_scheme_id("legacy"), POVCODEC_LEGACY);
  EXPECT_EQ(povcodec_scheme_id("fs264"), POVCODEC_FS264);
  EXPECT_EQ(povcodec_scheme_id("tuned16"), POVCODEC_TUNED16);
  EXPECT_EQ(povcodec_scheme_id("oct24"), POVCODEC_OCT24);
  // In any case: "FS264" as the proposal and the README spell it (issue 26).
  EXPECT_EQ(povcodec_scheme_id("FS264"), POVCODEC_FS264);
  EXPECT_EQ(povcodec_scheme_id("Oct24"), POVCODEC_OCT24);
  EXPECT_EQ(povcodec_scheme_id("fs-264"), -1);
  EXPECT_EQ(povcodec_scheme_id("fs2640"), -1);
  EXPECT_EQ(povcodec_scheme_id(""), -1);
  EXPECT_EQ(povcodec_scheme_id(nullptr), -1);
  for (int id : {POVCODEC_LEGACY, POVCODEC_FS264, POVCODEC_TUNED16, POVCODEC_OCT24}) {
    ASSERT_NE(povcodec_scheme_name(id), nullptr);
    EXPECT_EQ(povcodec_scheme_id(povcodec_scheme_name(id)), id);
    EXPECT_EQ(povcodec_scheme_name(id), schemeName(static_cast<DirectionScheme>(id)));
  }
  EXPECT_EQ(povcodec_scheme_name(-1), nullptr);
  EXPECT_EQ(povcodec_scheme_name(99), nullptr);
  EXPECT_EQ(povcodec_scheme_name(1 << 30), nullptr);
  // Every name the library knows, quoted, in id order (what a parse error lists).
  std::string expected;
  for (uint32_t id = 0; id < 256; ++id) {
    const std::string_view name = schemeName(static_cast<DirectionScheme>(id));
    if (name == "unknown") continue;
    if (!expected.empty()) expected += "|";
    expected += '"' + std::string(name) + '"';
  }
  std::string choices = povcodec_scheme_choices();
  for (const char* sep : {", ", " or "})
    for (size_t at; (at = choices.find(sep)) != std::string::npos;)
      choices.replace(at, std::strlen(sep), "|");
  EXPECT_EQ(choices, expected);
  EXPECT_EQ(std::string(povcodec_scheme_choices()).rfind(" or "),
            std::string(povcodec_scheme_choices()).size() - std::strlen(" or \"oct24\""));
}

TEST(CApi, CodesAndDirectionsAreTheLibrarys) {
  test::Rng rng(13);
  for (int i = 0; i < 100000; ++i) {
    const Vec3 d = rng.direction();
    const Vec3 scaled = 3.5 * d;  // unit length not required
    EXPECT_EQ(povcodec_encode(POVCODEC_FS264, scaled.x, scaled.y, scaled.z), fs264Encode(d));
    EXPECT_EQ(povcodec_encode(POVCODEC_TUNED16, d.x, d.y, d.z), tuned16Encode(d));
    EXPECT_EQ(povcodec_encode(POVCODEC_LEGACY, d.x, d.y, d.z), legacyCode(legacyEncodeAngles(d)));
    EXPECT_EQ(povcodec_encode(POVCODEC_OCT24, scaled.x, scaled.y, scaled.z), oct24Encode(d));
    const uint16_t code = static_cast<uint16_t>(rng.next());
    double out[3];
    ASSERT_EQ(povcodec_decode(POVCODEC_FS264, code, out), 0);
    const Vec3 f = fs264Decode(code);
    EXPECT_EQ(out[0], f.x);
    EXPECT_EQ(out[1], f.y);
    EXPECT_EQ(out[2], f.z);
    ASSERT_EQ(povcodec_decode(POVCODEC_TUNED16, code, out), 0);
    const Vec3 t = tuned16Decode(code);
    EXPECT_EQ(out[0], t.x);
    EXPECT_EQ(out[1], t.y);
    EXPECT_EQ(out[2], t.z);
    const uint32_t code24 = static_cast<uint32_t>(rng.next()) % kOct24CodeCount;
    ASSERT_EQ(povcodec_decode(POVCODEC_OCT24, code24, out), 0);
    const Vec3 o = oct24Decode(code24);
    EXPECT_EQ(out[0], o.x);
    EXPECT_EQ(out[1], o.y);
    EXPECT_EQ(out[2], o.z);
  }
}

TEST(CApi, RecordBytesHoldTheCodeWherePhotonMapHSaysSo) {
  unsigned char b[3] = {0xAB, 0xAB, 0xAB};
  ASSERT_EQ(povcodec_put_direction(POVCODEC_FS264, 0x1234, b), 0);
  EXPECT_EQ(b[0], 0);
  EXPECT_EQ(b[1], 0x34);
  EXPECT_EQ(b[2], 0x12);
  EXPECT_EQ(povcodec_get_direction(POVCODEC_FS264, b), 0x1234u);
  ASSERT_EQ(povcodec_put_direction(POVCODEC_TUNED16, 0xFEDC, b), 0);
  EXPECT_EQ(b[0], 0);
  EXPECT_EQ(b[1], 0xDC);
  EXPECT_EQ(b[2], 0xFE);
  // The same bytes as the converter's readDirectionCode / writeDirectionCode.
  PhotonRecord r{};
  std::memcpy(r.direction, b, 3);
  EXPECT_EQ(readDirectionCode(DirectionScheme::tuned16, r), 0xFEDC);
  // oct24: all three bytes, little-endian.
  ASSERT_EQ(povcodec_put_direction(POVCODEC_OCT24, 0xABCDEF, b), 0);
  EXPECT_EQ(b[0], 0xEF);
  EXPECT_EQ(b[1], 0xCD);
  EXPECT_EQ(b[2], 0xAB);
  EXPECT_EQ(povcodec_get_direction(POVCODEC_OCT24, b), 0xABCDEFu);
  std::memcpy(r.direction, b, 3);
  EXPECT_EQ(readDirectionCode(DirectionScheme::oct24, r), 0xABCDEFu);
  // Legacy: theta in byte 17, phi in byte 18, byte 19 (POV-Ray's padding) left alone.
  unsigned char l[3] = {0xAB, 0xAB, 0xAB};
  const LegacyAngles a{-5, 100};
  ASSERT_EQ(povcodec_put_direction(POVCODEC_LEGACY, legacyCode(a), l), 0);
  EXPECT_EQ(static_cast<signed char>(l[0]), -5);
  EXPECT_EQ(static_cast<signed char>(l[1]), 100);
  EXPECT_EQ(l[2], 0xAB);
  EXPECT_EQ(povcodec_get_direction(POVCODEC_LEGACY, l), legacyCode(a));
  // Unknown scheme: nothing written.
  unsigned char u[3] = {1, 2, 3};
  EXPECT_EQ(povcodec_put_direction(7, 0xFFFF, u), -1);
  EXPECT_EQ(povcodec_encode_direction(-1, 1, 0, 0, u), -1);
  EXPECT_EQ(u[0], 1);
  EXPECT_EQ(u[1], 2);
  EXPECT_EQ(u[2], 3);
  EXPECT_EQ(povcodec_get_direction(7, u), 0u);
}

// povcodec_encode_direction switches on the scheme id itself (no name look-up per photon): it
// must accept exactly the ids that have a name, and write nothing for the others.
TEST(CApi, EncodeDirectionAcceptsExactlyTheNamedSchemes) {
  for (int id = -2; id < 300; ++id) {
    unsigned char b[3] = {7, 7, 7};
    const int rc = povcodec_encode_direction(id, 0.6, 0.0, 0.8, b);
    if (povcodec_scheme_name(id) != nullptr) {
      EXPECT_EQ(rc, 0) << id;
      unsigned char p[3] = {7, 7, 7};
      ASSERT_EQ(povcodec_put_direction(id, povcodec_encode(id, 0.6, 0.0, 0.8), p), 0) << id;
      EXPECT_EQ(std::memcmp(b, p, 3), 0) << id;
    } else {
      EXPECT_EQ(rc, -1) << id;
      EXPECT_EQ(b[0] == 7 && b[1] == 7 && b[2] == 7, true) << id;
    }
  }
}

// The batch call is what the patched POV-Ray's shoot uses: byte for byte the single call's
// codes, across chunk edges (n not a multiple of the chunk or of the kernel's four lanes), with
// poles, the equator and non-unit input mixed in; untouched bytes[i][2] where a scheme leaves it.
TEST(CApi, EncodeDirectionsIsTheSingleCallInBatches) {
  test::Rng rng(2024);
  const size_t n = 1000 + 3;
  std::vector<double> xyz(3 * n);
  for (size_t i = 0; i < n; ++i) {
    Vec3 d = rng.direction();
    if (i % 7 == 0) d = Vec3{d.x * 1e-3, 1.0, d.z * 1e-3};  // near the north pole
    if (i % 11 == 0) d = Vec3{d.x, 0.0, d.z};               // on the equator
    if (i % 13 == 0) d = Vec3{3 * d.x, 3 * d.y, 3 * d.z};   // not unit length
    xyz[3 * i] = d.x, xyz[3 * i + 1] = d.y, xyz[3 * i + 2] = d.z;
  }
  for (int scheme : {POVCODEC_LEGACY, POVCODEC_FS264, POVCODEC_TUNED16, POVCODEC_OCT24}) {
    std::vector<unsigned char> batch(3 * n, 0x5a), single(3 * n, 0x5a);
    std::vector<unsigned char*> ptrs(n);
    for (size_t i = 0; i < n; ++i) ptrs[i] = &batch[3 * i];
    ASSERT_EQ(povcodec_encode_directions(scheme, n, xyz.data(), ptrs.data()), 0);
    for (size_t i = 0; i < n; ++i)
      ASSERT_EQ(povcodec_encode_direction(scheme, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2],
                                          &single[3 * i]),
                0);
    EXPECT_EQ(batch, single) << povcodec_scheme_name(scheme);
  }
  unsigned char b[3] = {7, 7, 7};
  unsigned char* one[1] = {b};
  EXPECT_EQ(povcodec_encode_directions(3000, 1, xyz.data(), one), -1);
  EXPECT_EQ(b[0] == 7 && b[1] == 7 && b[2] == 7, true);
  EXPECT_EQ(povcodec_encode_directions(POVCODEC_FS264, 0, nullptr, nullptr), 0);
}

// The gathers of the patched POV-Ray decode FS264 and tuned16 by this table: every code gives
// povcodec_decode_direction's doubles exactly, so a render is the same as one call a photon.
TEST(CApi, DecodeTableIsTheDecodeOfEveryCode) {
  for (int scheme : {POVCODEC_FS264, POVCODEC_TUNED16}) {
    const float* t = povcodec_decode_table(scheme);
    ASSERT_NE(t, nullptr) << povcodec_scheme_name(scheme);
    EXPECT_EQ(povcodec_decode_table(scheme), t);  // built once
    size_t differ = 0;
    for (uint32_t code = 0; code < 65536; ++code) {
      unsigned char b[3] = {0, 0, 0};
      ASSERT_EQ(povcodec_put_direction(scheme, code, b), 0);
      ASSERT_EQ(povcodec_code16(b), code);
      double d[3];
      ASSERT_EQ(povcodec_decode_direction(scheme, b, d), 0);
      const float* e = t + 3 * povcodec_code16(b);
      differ += double(e[0]) != d[0] || double(e[1]) != d[1] || double(e[2]) != d[2];
    }
    EXPECT_EQ(differ, 0u) << povcodec_scheme_name(scheme);
  }
  for (int scheme : {int{POVCODEC_LEGACY}, int{POVCODEC_OCT24}, 7, -1})
    EXPECT_EQ(povcodec_decode_table(scheme), nullptr) << scheme;
}

TEST(CApi, PerPhotonRoundTripWithinTheSchemesBound) {
  struct Case {
    int scheme;
    double maxDeg;
  };
  // The exact worst cases (fs264.h, tuned16.h; legacy.h: 2.0044 for the double-width cell),
  // plus the float tables' 5e-8 rad.
  for (Case c : {Case{POVCODEC_FS264, 0.568875}, Case{POVCODEC_TUNED16, 0.498412},
                 Case{POVCODEC_LEGACY, 2.0045}, Case{POVCODEC_OCT24, 0.05939}}) {
    test::Rng rng(17 + c.scheme);
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
      const Vec3 d = rng.direction();
      unsigned char b[3] = {0, 0, 0};
      ASSERT_EQ(povcodec_encode_direction(c.scheme, d.x, d.y, d.z, b), 0);
      double out[3];
      ASSERT_EQ(povcodec_decode_direction(c.scheme, b, out), 0);
      const Vec3 e{out[0], out[1], out[2]};
      EXPECT_NEAR(length(e), 1.0, 1e-6);
      worst = std::max(worst, angleDeg(d, e));
    }
    EXPECT_LT(worst, c.maxDeg) << povcodec_scheme_name(c.scheme);
    EXPECT_GT(worst, 0.8 * c.maxDeg) << povcodec_scheme_name(c.scheme);  // the bound is near
  }
  double out[3] = {0, 0, 0};
  const unsigned char b[3] = {0, 0, 0};
  EXPECT_EQ(povcodec_decode_direction(3000, b, out), -1);
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 0.0);
}

TEST(CApi, Crc32IsZlibs) {
  const char* s = "123456789";
  EXPECT_EQ(povcodec_crc32(0, s, 9), 0xCBF43926u);
  EXPECT_EQ(povcodec_crc32(povcodec_crc32(0, s, 4), s + 4, 5), 0xCBF43926u);
  EXPECT_EQ(povcodec_crc32(0, s, 9), crc32Update(0, s, 9));
}

TEST(CApi, TrailerIsTheLibrarysAndParses) {
  for (int scheme : {POVCODEC_LEGACY, POVCODEC_FS264, POVCODEC_TUNED16, POVCODEC_OCT24})
    for (int big : {0, 1}) {
      unsigned char t[POVCODEC_TRAILER_BYTES];
      ASSERT_EQ(povcodec_trailer(scheme, 0xDEADBEEF, big, t), 0);
      Trailer want;
      want.scheme = static_cast<DirectionScheme>(scheme);
      want.tableChecksum = schemeTableChecksum(want.scheme);
      want.bodyCrc = 0xDEADBEEF;
      want.endian = big ? Endian::big : Endian::little;
      const auto bytes = serializeTrailer(want);
      EXPECT_EQ(std::memcmp(t, bytes.data(), bytes.size()), 0);
      auto parsed = parseTrailer(t, sizeof t, "t", 0);
      ASSERT_TRUE(parsed.has_value());
      EXPECT_EQ(parsed->scheme, want.scheme);
      EXPECT_EQ(parsed->bodyCrc, 0xDEADBEEFu);
      EXPECT_EQ(parsed->endian, want.endian);
    }
  unsigned char t[POVCODEC_TRAILER_BYTES] = {};
  EXPECT_EQ(povcodec_trailer(42, 0, 0, t), -1);
}

// A map as the patched POV-Ray writes it: counts, records with `scheme`'s direction bytes,
// then the trailer over everything before it.
std::vector<uint8_t> schemeMap(int scheme, size_t surface, size_t media) {
  test::Rng rng(5);
  auto records = [&](size_t n) {
    std::vector<PhotonRecord> v = test::syntheticRecords(n, 7);
    for (auto& r : v) {
      const Vec3 d = rng.direction();
      povcodec_encode_direction(scheme, d.x, d.y, d.z, r.direction);
      r.info = 0;
    }
    return v;
  };
  std::vector<uint8_t> bytes = test::syntheticMapBytes(records(surface), records(media));
  unsigned char t[POVCODEC_TRAILER_BYTES];
  povcodec_trailer(scheme, povcodec_crc32(0, bytes.data(), bytes.size()), 0, t);
  bytes.insert(bytes.end(), t, t + sizeof t);
  return bytes;
}

TEST(CApi, CheckMapAcceptsWhatTheRendererWrites) {
  test::TempDir dir;
  for (int scheme : {POVCODEC_FS264, POVCODEC_TUNED16, POVCODEC_OCT24}) {
    const std::string path = dir.file("ok.ph");
    test::writeBytes(path, schemeMap(scheme, 300, 5000));
    povcodec_map_facts facts{};
    char message[256] = "untouched";
    ASSERT_EQ(povcodec_check_map(path.c_str(), &facts, message, sizeof message), 0) << message;
    EXPECT_EQ(facts.scheme, scheme);
    EXPECT_EQ(facts.has_trailer, 1);
    EXPECT_EQ(facts.big_endian, 0);
    EXPECT_EQ(facts.surface_count, 300u);
    EXPECT_EQ(facts.media_count, 5000u);
  }
  // POV-Ray's own map: legacy, no trailer.
  const std::string path = dir.file("legacy.ph");
  test::writeBytes(path, test::syntheticMapBytes(test::syntheticRecords(10, 1), {}));
  povcodec_map_facts facts{};
  ASSERT_EQ(povcodec_check_map(path.c_str(), &facts, nullptr, 0), 0);
  EXPECT_EQ(facts.scheme, POVCODEC_LEGACY);
  EXPECT_EQ(facts.has_trailer, 0);
  EXPECT_EQ(facts.surface_count, 10u);
  EXPECT_EQ(facts.media_count, 0u);
}

TEST(CApi, CheckMapRefusesBadMapsWithOneLineNamingTheFile) {
  test::TempDir dir;
  const std::vector<uint8_t> good = schemeMap(POVCODEC_FS264, 20, 3);
  const size_t body = good.size() - POVCODEC_TRAILER_BYTES;
  struct Case {
    const char* name;
    std::vector<uint8_t> bytes;
    const char* says;  // part of the message
  };
  std::vector<Case> cases;
  auto damaged = [&](size_t at, uint8_t x) {
    std::vector<uint8_t> b = good;
    b[at] ^= x;
    return b;
  };
  cases.push_back({"truncated", std::vector<uint8_t>(good.begin(), good.begin() + 100), "count"});
  cases.push_back({"count", damaged(0, 0x40), "count"});
  cases.push_back({"body", damaged(4 + 20 * 5 + 18, 1), "CRC"});
  cases.push_back({"trailer-crc", damaged(body + 20, 1), "CRC"});
  cases.push_back({"table", damaged(body + 16, 1), ""});
  cases.push_back({"version", damaged(body + 8, 2), ""});
  cases.push_back({"scheme", damaged(body + 12, 8), ""});
  cases.push_back({"empty", {}, "empty"});
  for (const Case& c : cases) {
    const std::string path = dir.file(std::string(c.name) + ".ph");
    test::writeBytes(path, c.bytes);
    povcodec_map_facts facts{};
    char message[512] = "";
    ASSERT_EQ(povcodec_check_map(path.c_str(), &facts, message, sizeof message), -1) << c.name;
    const std::string m = message;
    EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << c.name << ": " << m;
    EXPECT_NE(m.find(c.says), std::string::npos) << c.name << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << c.name << ": " << m;
  }
  // A missing file, and a message cut to the buffer (always NUL-terminated).
  povcodec_map_facts facts{};
  char small[8];
  std::memset(small, 'x', sizeof small);
  EXPECT_EQ(povcodec_check_map(dir.file("missing.ph").c_str(), &facts, small, sizeof small), -1);
  EXPECT_EQ(std::strlen(small), 7u);
  EXPECT_EQ(povcodec_check_map(nullptr, &facts, nullptr, 0), -1);
}

}  // namespace
}  // namespace povcodec
