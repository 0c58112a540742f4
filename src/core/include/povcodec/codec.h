// The direction-codec interface that every encoding implements, and the registry that
// `bench`, `stats` and the tests iterate.
//
// Conventions shared by every codec (they are POV-Ray's, see docs/format.md):
//  - Y is the pole; longitude runs from +X toward +Z; a photon's stored direction points from
//    its landing point back toward where it came from.
//  - encode() takes any finite non-zero vector, unit length not required, and returns a code
//    for which producesCode() holds: codes are dense, [0, codeCount()), for every codec but
//    legacy, whose 16-bit code is its two stored bytes. NaN, infinite or zero input returns
//    invalidInputCode(): a fixed, documented code, never undefined behaviour.
//  - decode() takes any 32-bit value; codes outside the codec's range decode to a documented
//    direction (never out-of-bounds reads). The result has unit length within 1e-6.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "povcodec/vec3.h"

namespace povcodec {

// The largest angular error a codec can make on valid input.
struct ErrorBound {
  double maxDeg = 0;   // degrees
  bool exact = false;  // true: derived from the cell geometry; false: dense sampling / estimate
  std::string how;     // one phrase: how maxDeg was obtained
};

class DirectionCodec {
 public:
  virtual ~DirectionCodec() = default;

  virtual std::string name() const = 0;     // registry id, e.g. "fs264-nearest"
  virtual std::string summary() const = 0;  // one line: the formula's family and its source
  virtual int bits() const = 0;             // storage bits per direction
  virtual uint64_t codeCount() const = 0;   // distinct codes the encoder can produce
  // Whether encode() can return `code`. Dense codes by default.
  virtual bool producesCode(uint32_t code) const { return code < codeCount(); }
  virtual uint32_t invalidInputCode() const { return 0; }

  virtual uint32_t encode(Vec3 d) const = 0;
  virtual Vec3 decode(uint32_t code) const = 0;

  // Batch forms, for timing without a virtual call per direction. CodecBase implements them.
  virtual void encodeMany(std::span<const Vec3> in, std::span<uint32_t> out) const = 0;
  virtual void decodeMany(std::span<const uint32_t> in, std::span<Vec3> out) const = 0;

  virtual ErrorBound maxError() const = 0;
  // How far |decode(c)| may be from 1 for any code. 1e-6 unless a codec states otherwise: a table
  // stored in few bits and not renormalised (fs264-table-i8, the seed discussion's trade-off)
  // states the bound its quantisation allows, and the stability matrix holds it to that.
  virtual double lengthTolerance() const { return 1e-6; }
};

// Implements the batch forms by calling Derived::encodeOne / decodeOne inline.
template <class Derived>
class CodecBase : public DirectionCodec {
 public:
  uint32_t encode(Vec3 d) const override { return self().encodeOne(d); }
  Vec3 decode(uint32_t code) const override { return self().decodeOne(code); }
  void encodeMany(std::span<const Vec3> in, std::span<uint32_t> out) const override {
    const Derived& s = self();
    for (size_t i = 0; i < in.size(); ++i) out[i] = s.encodeOne(in[i]);
  }
  void decodeMany(std::span<const uint32_t> in, std::span<Vec3> out) const override {
    const Derived& s = self();
    for (size_t i = 0; i < in.size(); ++i) out[i] = s.decodeOne(in[i]);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

// Every codec worth comparing, in a fixed order (the order of bench's table). Builds them all
// on first call; the objects live for the program's lifetime.
const std::vector<const DirectionCodec*>& codecRegistry();

// The registry's names, in the same order, without building any codec.
std::vector<std::string> codecNames();

// The registered codec of that name, or nullptr. Builds only that codec's group.
const DirectionCodec* findCodec(std::string_view name);

}  // namespace povcodec
