// The one list of codecs. bench, stats and the tests iterate it; add a codec here and it is
// measured, compared and tested everywhere.
#include <mutex>

#include "povcodec/codec.h"
#include "povcodec/codecs/fibonacci.h"
#include "povcodec/codecs/fs264.h"
#include "povcodec/codecs/legacy.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/codecs/smith.h"
#include "povcodec/codecs/snorm.h"
#include "povcodec/codecs/tuned16.h"

namespace povcodec {

namespace {

using Codecs = std::vector<std::unique_ptr<DirectionCodec>>;

// Codecs are built in groups, on first use: a command that needs one codec (convert, stats)
// does not pay for building the others (fs24's tables alone hold 2^24 directions). The names
// are listed here so findCodec() knows which group to build; a test checks they match.
struct Group {
  std::vector<std::string> names;
  Codecs (*make)();
  std::once_flag once;
  Codecs codecs;
};

Codecs legacyCodecs() {
  // POV-Ray 3.7's two signed bytes (legacy.h).
  Codecs r;
  r.push_back(std::make_unique<LegacyCodec>(LegacyDecode::edge));
  r.push_back(std::make_unique<LegacyCodec>(LegacyDecode::centre));
  return r;
}

Codecs smithCodecs() {
  Codecs r;
  r.push_back(makeSmith16Codec());    // Smith, Petrova & Schaefer 2012 (smith.h)
  r.push_back(makeTuned16Codec());    // the ring table searched for its worst case (tuned16.h)
  r.push_back(makeTuned16V1Codec());  // its first table, kept to read maps written with it
  return r;
}

Codecs publishedAlternatives() {
  // What bench compares against (octahedral.h, fibonacci.h, snorm.h).
  Codecs r;
  for (int bitsPerAxis : {8, 10, 12})
    for (auto how : {OctahedralEncode::rtn, OctahedralEncode::precise})
      r.push_back(std::make_unique<OctahedralCodec>(bitsPerAxis, how));
  r.push_back(std::make_unique<SphericalFibonacciCodec>(65536, FibonacciDecode::formula));
  r.push_back(std::make_unique<SphericalFibonacciCodec>(65536, FibonacciDecode::table));
  r.push_back(std::make_unique<SnormCodec>());
  return r;
}

// Registry order is bench's table order.
std::vector<Group>& groups() {
  static std::vector<Group> g = [] {
    std::vector<Group> v(5);
    v[0].names = {"legacy-edge", "legacy-centre"};
    v[0].make = legacyCodecs;
    // FS264 and its decoder variants, then the FS family at other sizes (fs264.h).
    v[1].names = {"fs264-nearest",   "fs264-seed",     "fs264-trig",     "fs264-table-f64",
                  "fs264-table-i16", "fs264-table-i8", "fs264-table-i8n"};
    v[1].make = makeFs264Codecs;
    v[2].names = {"fs12", "fs14", "fs18", "fs20", "fs22", "fs24"};
    v[2].make = makeFsFamilyCodecs;
    v[3].names = {"smith16", "tuned16", "tuned16-v1"};
    v[3].make = smithCodecs;
    v[4].names = {"oct8-rtn",      "oct8-precise", "oct10-rtn",  "oct10-precise", "oct12-rtn",
                  "oct12-precise", "sf16",         "sf16-table", "snorm8x3"};
    v[4].make = publishedAlternatives;
    return v;
  }();
  return g;
}

const Codecs& built(Group& g) {
  std::call_once(g.once, [&g] { g.codecs = g.make(); });
  return g.codecs;
}

}  // namespace

const std::vector<const DirectionCodec*>& codecRegistry() {
  static const std::vector<const DirectionCodec*> all = [] {
    std::vector<const DirectionCodec*> v;
    for (Group& g : groups())
      for (const auto& c : built(g)) v.push_back(c.get());
    return v;
  }();
  return all;
}

std::vector<std::string> codecNames() {
  std::vector<std::string> v;
  for (const Group& g : groups()) v.insert(v.end(), g.names.begin(), g.names.end());
  return v;
}

const DirectionCodec* findCodec(std::string_view name) {
  for (Group& g : groups())
    for (size_t i = 0; i < g.names.size(); ++i)
      if (g.names[i] == name) {
        const Codecs& c = built(g);
        return i < c.size() && c[i]->name() == name ? c[i].get() : nullptr;
      }
  return nullptr;
}

}  // namespace povcodec
