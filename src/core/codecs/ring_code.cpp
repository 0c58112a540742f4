// Ring codes: the machinery FS264, the FS family, Smith et al. 2012 and tuned16 share. The math,
// and why each step is exact, is in ring_code.h. The work is in one file per job:
//   ring_code_table.cpp     the table: checks and the encoder/decoder set-up, in named steps
//   ring_code_encode.cpp    the reference encoders (rounding, nearest by definition, brute force)
//   ring_code_kernel.cpp    the fast nearest encoder (branch-free kernel, AVX2 lanes)
//   ring_code_decode.cpp    the trig decoder and the hemisphere tables
//   ring_code_geometry.cpp  exact worst cases and the Voronoi vertices
// and here the names and the DirectionCodec over a ring code, for the registry.
#include "povcodec/codecs/ring_code.h"

#include <cmath>
#include <memory>
#include <string>

#include "povcodec/codec.h"
#include "ring_code_internal.h"

namespace povcodec {

using namespace ring_internal;

// ---------------------------------------------------------------------------------------------
// The DirectionCodec over a ring code

std::string ringEncoderName(RingEncoder e) {
  switch (e) {
    case RingEncoder::rounding:
      return "rounding";
    case RingEncoder::nearestReference:
      return "nearest-reference";
    case RingEncoder::nearest:
      break;
  }
  return "nearest";
}

std::string ringDecoderName(RingDecoder d) {
  switch (d) {
    case RingDecoder::trig:
      return "trig";
    case RingDecoder::tableF64:
      return "table-f64";
    case RingDecoder::tableF32:
      return "table-f32";
    case RingDecoder::tableI16:
      return "table-i16";
    case RingDecoder::tableI8:
      return "table-i8";
    case RingDecoder::tableI8Renormalised:
      break;
  }
  return "table-i8n";
}

namespace {

// What every RingCodec<E, D> can say about itself whatever E and D: ringCodeOf() finds it by
// a cross-cast from DirectionCodec.
class RingCodecIdentity {
 public:
  virtual ~RingCodecIdentity() = default;
  virtual const RingCode& ringCode() const = 0;
  virtual RingEncoder ringEncoder() const = 0;
};

template <RingEncoder E, RingDecoder D>
class RingCodec final : public CodecBase<RingCodec<E, D>>, public RingCodecIdentity {
 public:
  RingCodec(std::shared_ptr<const RingCode> code, RingCodecSpec spec)
      : code_(std::move(code)), spec_(std::move(spec)) {}

  const RingCode& ringCode() const override { return *code_; }
  RingEncoder ringEncoder() const override { return E; }

  std::string name() const override { return spec_.name; }
  std::string summary() const override { return spec_.summary; }
  int bits() const override { return spec_.bits; }
  uint64_t codeCount() const override { return code_->codeCount(); }
  uint32_t invalidInputCode() const override { return kRingInvalidInputCode; }
  // The int8 table rounds each component of a unit vector to a multiple of 1/127, an error of at
  // most 1/254 per component, so |v| is within sqrt(3)/254 = 6.8e-3 of 1 (measured: 6.2e-3).
  // Every other decoder renormalises or stores at least float precision: the default 1e-6.
  double lengthTolerance() const override {
    if constexpr (D == RingDecoder::tableI8) return std::sqrt(3.0) / 254;
    return DirectionCodec::lengthTolerance();
  }

  uint32_t encodeOne(Vec3 d) const {
    if constexpr (E == RingEncoder::rounding)
      return code_->encodeRounding(d);
    else if constexpr (E == RingEncoder::nearestReference)
      return code_->encodeNearestReference(d);
    else
      return code_->encodeNearest(d);
  }
  Vec3 decodeOne(uint32_t c) const {
    if constexpr (D == RingDecoder::trig)
      return code_->decodeTrig(c);
    else if constexpr (D == RingDecoder::tableF64)
      return code_->decodeF64(c);
    else if constexpr (D == RingDecoder::tableF32)
      return code_->decodeF32(c);
    else if constexpr (D == RingDecoder::tableI16)
      return code_->decodeI16(c);
    else if constexpr (D == RingDecoder::tableI8)
      return code_->decodeI8(c);
    else
      return code_->decodeI8Renormalised(c);
  }

  // The batch forms through the ring code's own: one table look-up per batch, and the nearest
  // encoder's vectorised kernel.
  void encodeMany(std::span<const Vec3> in, std::span<uint32_t> out) const override {
    if constexpr (E == RingEncoder::nearest)
      code_->encodeNearestMany(in, out);
    else
      CodecBase<RingCodec<E, D>>::encodeMany(in, out);
  }
  void decodeMany(std::span<const uint32_t> in, std::span<Vec3> out) const override {
    code_->decodeMany(D, in, out);
  }

  ErrorBound maxError() const override {
    if (spec_.tabulatedMaxDeg) return {*spec_.tabulatedMaxDeg, true, spec_.tabulatedHow};
    const RingWorstCase w = code_->exactMaxError(E, D);
    return {w.maxDeg, true,
            E == RingEncoder::rounding
                ? "farthest cell corner from its decoded code"
                : "farthest Voronoi vertex from its decoded code (circumcentres of code triples)"};
  }

 private:
  std::shared_ptr<const RingCode> code_;
  RingCodecSpec spec_;
};

template <RingEncoder E>
std::unique_ptr<DirectionCodec> makeWithEncoder(std::shared_ptr<const RingCode> c,
                                                RingCodecSpec s) {
  switch (s.decoder) {
    case RingDecoder::trig:
      return std::make_unique<RingCodec<E, RingDecoder::trig>>(std::move(c), std::move(s));
    case RingDecoder::tableF64:
      return std::make_unique<RingCodec<E, RingDecoder::tableF64>>(std::move(c), std::move(s));
    case RingDecoder::tableF32:
      return std::make_unique<RingCodec<E, RingDecoder::tableF32>>(std::move(c), std::move(s));
    case RingDecoder::tableI16:
      return std::make_unique<RingCodec<E, RingDecoder::tableI16>>(std::move(c), std::move(s));
    case RingDecoder::tableI8:
      return std::make_unique<RingCodec<E, RingDecoder::tableI8>>(std::move(c), std::move(s));
    case RingDecoder::tableI8Renormalised:
      break;
  }
  return std::make_unique<RingCodec<E, RingDecoder::tableI8Renormalised>>(std::move(c),
                                                                          std::move(s));
}

}  // namespace

const RingCode* ringCodeOf(const DirectionCodec& codec, RingEncoder* encoder) {
  const auto* ring = dynamic_cast<const RingCodecIdentity*>(&codec);
  if (!ring) return nullptr;
  if (encoder) *encoder = ring->ringEncoder();
  return &ring->ringCode();
}

std::unique_ptr<DirectionCodec> makeRingCodec(std::shared_ptr<const RingCode> code,
                                              RingCodecSpec spec) {
  switch (spec.encoder) {
    case RingEncoder::rounding:
      return makeWithEncoder<RingEncoder::rounding>(std::move(code), std::move(spec));
    case RingEncoder::nearestReference:
      return makeWithEncoder<RingEncoder::nearestReference>(std::move(code), std::move(spec));
    case RingEncoder::nearest:
      break;
  }
  return makeWithEncoder<RingEncoder::nearest>(std::move(code), std::move(spec));
}

}  // namespace povcodec
