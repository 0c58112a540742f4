// The direction schemes a photon map can hold, in one table (kSchemes): every list of schemes,
// name lookup, option choice, coder choice, trailer table checksum and the byte layout of a
// record's direction (here, in convert and in the C interface) comes from it. docs/design.md,
// "Adding a scheme", says what else a new row needs.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/ring_code.h"

namespace povcodec {

// The scheme ids, as the trailer stores them (docs/format.md) and c_api.h numbers them.
enum class DirectionScheme : uint32_t { legacy = 0, fs264 = 1, tuned16 = 2, oct24 = 3 };

// How a scheme's code sits in a record's bytes 17-19 (photon_map.h, docs/format.md):
//  legacyAngles: byte 17 = signed char theta (latitude), byte 18 = signed char phi (longitude),
//                byte 19 = POV-Ray's padding (uninitialised there; povcodec's maps hold 0). As
//                a 16-bit code: (uint8 theta) << 8 | (uint8 phi).
//  code16:       byte 17 = 0, bytes 18-19 = the code as little-endian uint16, where a POV-Ray
//                built with FS264 keeps it in place of the two angle bytes.
//  code24:       bytes 17-19 = the code, little-endian: byte 17 the low byte. It takes byte 19,
//                the padding the compiler adds to POV-Ray's 19-byte struct (no memory, no size).
enum class CodeLayout : uint8_t { legacyAngles, code16, code24 };

// What picks between a scheme's two coders (SchemeInfo::coders).
enum class CoderChoice : uint8_t {
  none,          // one coder
  legacyDecode,  // coders[0] with LegacyDecode::edge (POV-Ray's own), coders[1] with centre
  encoder,       // coders[0] with the nearest encoder, coders[1] with the seed's (rounding)
};

struct SchemeInfo {
  DirectionScheme id;
  std::string_view name;  // as the trailer's readers, the options and the C interface spell it
  int bits;               // of a direction code
  CodeLayout layout;
  // The CRC-32 of the scheme's defining table as docs/format.md lists its bytes, stored in the
  // trailer so a map written with one table is not decoded with another. tests/unit/crc_test.cpp
  // computes each from those bytes.
  uint32_t tableChecksum;
  // Codec registry names (codec.h) of the coders that read and write the scheme, in the column
  // order of `povcodec scheme`; the second is "" when there is one.
  std::array<std::string_view, 2> coders;
  CoderChoice choice;
};

inline constexpr std::array<SchemeInfo, 4> kSchemes = {{
    {DirectionScheme::legacy,
     "legacy",
     16,
     CodeLayout::legacyAngles,
     0x42ba29f1,
     {"legacy-edge", "legacy-centre"},
     CoderChoice::legacyDecode},
    {DirectionScheme::fs264,
     "fs264",
     16,
     CodeLayout::code16,
     0x16209c73,
     {"fs264-nearest", "fs264-seed"},
     CoderChoice::encoder},
    {DirectionScheme::tuned16,
     "tuned16",
     16,
     CodeLayout::code16,
     0x63a7bb44,
     {"tuned16", ""},
     CoderChoice::none},
    {DirectionScheme::oct24,
     "oct24",
     24,
     CodeLayout::code24,
     0x4770eb97,
     {"oct12-rtn", ""},
     CoderChoice::none},
}};

static_assert(
    [] {
      for (size_t i = 0; i < kSchemes.size(); ++i)
        if (static_cast<size_t>(kSchemes[i].id) != i) return false;
      return true;
    }(),
    "kSchemes is indexed by scheme id");

// The row of a known scheme, or nullptr for an id no row has.
constexpr const SchemeInfo* findScheme(uint32_t id) {
  return id < kSchemes.size() ? &kSchemes[id] : nullptr;
}
constexpr const SchemeInfo& schemeInfo(DirectionScheme s) {
  return kSchemes[static_cast<size_t>(s)];
}

// The row of that name in any case ("FS264", as the proposal spells it, is fs264), or nullptr.
const SchemeInfo* findScheme(std::string_view name);

std::string_view schemeName(DirectionScheme s);  // "unknown" for an id no row has
bool parseScheme(std::string_view name, DirectionScheme* out);

// Every scheme's name in id order, after `first` (e.g. "auto"): an option's choices.
std::vector<std::string> schemeNames(std::vector<std::string> first = {});

// The coder (a codec registry name) that reads and writes scheme `s`, given how legacy codes are
// read and which encoder a ring code uses; with the defaults, the one convert writes (legacy:
// legacy-centre). POV-Ray's own legacy decode is LegacyDecode::edge (legacy-edge).
constexpr std::string_view schemeCoder(DirectionScheme s,
                                       LegacyDecode legacyDecode = LegacyDecode::centre,
                                       RingEncoder encoder = RingEncoder::nearest) {
  const SchemeInfo& row = schemeInfo(s);
  const bool second =
      (row.choice == CoderChoice::legacyDecode && legacyDecode != LegacyDecode::edge) ||
      (row.choice == CoderChoice::encoder && encoder == RingEncoder::rounding);
  return row.coders[second ? 1 : 0];
}

// Bits of a scheme's direction code: 24 for oct24, 16 for the others.
constexpr int schemeCodeBits(DirectionScheme s) {
  return schemeInfo(s).bits;
}

// The code in a record's direction bytes (its bytes 17-19) in `layout`.
inline uint32_t getDirectionCode(CodeLayout layout, const uint8_t bytes[3]) {
  switch (layout) {
    case CodeLayout::legacyAngles:
      return static_cast<uint32_t>(bytes[0]) << 8 | bytes[1];
    case CodeLayout::code16:
      return bytes[1] | static_cast<uint32_t>(bytes[2]) << 8;
    case CodeLayout::code24:
      break;
  }
  return bytes[0] | static_cast<uint32_t>(bytes[1]) << 8 | static_cast<uint32_t>(bytes[2]) << 16;
}

// Writes the low 16 bits of `code` (24 for code24) into the direction bytes; legacyAngles leaves
// byte 19, POV-Ray's padding, as it is.
inline void putDirectionCode(CodeLayout layout, uint32_t code, uint8_t bytes[3]) {
  switch (layout) {
    case CodeLayout::legacyAngles:
      bytes[0] = static_cast<uint8_t>(code >> 8);  // theta
      bytes[1] = static_cast<uint8_t>(code);       // phi
      return;
    case CodeLayout::code16:
      bytes[0] = 0;
      bytes[1] = static_cast<uint8_t>(code);
      bytes[2] = static_cast<uint8_t>(code >> 8);
      return;
    case CodeLayout::code24:
      break;
  }
  bytes[0] = static_cast<uint8_t>(code);
  bytes[1] = static_cast<uint8_t>(code >> 8);
  bytes[2] = static_cast<uint8_t>(code >> 16);
}

}  // namespace povcodec
