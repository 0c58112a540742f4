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

namespace povcodec {

namespace {

std::vector<std::unique_ptr<DirectionCodec>> buildRegistry() {
  std::vector<std::unique_ptr<DirectionCodec>> r;
  // POV-Ray 3.7's two signed bytes (legacy.h).
  r.push_back(std::make_unique<LegacyCodec>(LegacyDecode::edge));
  r.push_back(std::make_unique<LegacyCodec>(LegacyDecode::centre));
  // FS264 and its decoder variants, the FS family at other sizes (fs264.h), Smith et al. 2012.
  for (auto& c : makeFs264Codecs()) r.push_back(std::move(c));
  for (auto& c : makeFsFamilyCodecs()) r.push_back(std::move(c));
  r.push_back(makeSmith16Codec());
  // The published alternatives bench compares against (octahedral.h, fibonacci.h, snorm.h).
  for (int bitsPerAxis : {8, 10, 12})
    for (auto how : {OctahedralEncode::rtn, OctahedralEncode::precise})
      r.push_back(std::make_unique<OctahedralCodec>(bitsPerAxis, how));
  r.push_back(std::make_unique<SphericalFibonacciCodec>(65536, FibonacciDecode::formula));
  r.push_back(std::make_unique<SphericalFibonacciCodec>(65536, FibonacciDecode::table));
  r.push_back(std::make_unique<SnormCodec>());
  return r;
}

}  // namespace

const std::vector<std::unique_ptr<DirectionCodec>>& codecRegistry() {
  static const std::vector<std::unique_ptr<DirectionCodec>> registry = buildRegistry();
  return registry;
}

const DirectionCodec* findCodec(std::string_view name) {
  for (const auto& c : codecRegistry())
    if (c->name() == name) return c.get();
  return nullptr;
}

}  // namespace povcodec
