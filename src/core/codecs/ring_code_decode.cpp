// Ring codes, the decoders: the trig reference (every table's definition) and the stored
// hemisphere tables (f64, f32 with y per row, i16, i8, i8 renormalised), one by one and batched.
#include <algorithm>
#include <cmath>
#include <mutex>

#include "povcodec/codecs/ring_code.h"
#include "ring_code_internal.h"

namespace povcodec {

using namespace ring_internal;

// ---------------------------------------------------------------------------------------------
// Decoders

Vec3 RingCode::decodeTrig(uint32_t code) const {
  if (code >= codeCount_) code = 0;
  const int r = rowOf(code);
  return centreOf(r, code - base_[r]);
}

uint32_t RingCode::hemisphereIndex(uint32_t code, double* ySign) const {
  const int r = rowOf(code);
  *ySign = hemisphereSign_[r];
  return code + hemisphereShift_[r];
}

RingCode::HemisphereTables& RingCode::tables() const {
  return *tables_;
}

// The stored hemisphere's trig-decoded directions, each coordinate through `convert`.
template <class T, class Convert>
const T* RingCode::storedTable(Hemisphere<T>& h, Convert convert) const {
  if (const T* p = h.ready.load(std::memory_order_acquire)) return p;
  std::lock_guard<std::mutex> lock(h.building);
  if (const T* p = h.ready.load(std::memory_order_relaxed)) return p;
  h.data.resize(3 * size_t(codeCount_ - northBase_));
  for (uint32_t k = northBase_; k < codeCount_; ++k) {
    const Vec3 c = decodeTrig(k);
    T* e = &h.data[3 * size_t(k - northBase_)];
    e[0] = convert(c.x);
    e[1] = convert(c.y);
    e[2] = convert(c.z);
  }
  h.ready.store(h.data.data(), std::memory_order_release);
  return h.data.data();
}

const double* RingCode::f64Table() const {
  return storedTable(tables().f64, [](double v) { return v; });
}
// The float table holds x and z of each stored code (8 bytes, 256 KiB for FS264 instead of the
// seed's 384 KiB of x, y, z): y is the same float for a whole row, so it comes from
// decodeRows_ (its float, as double, with the sign of the row's hemisphere: the very double
// the three-float table gives, since a south row's sin(lat) is the north one's negated).
const float* RingCode::f32Table() const {
  Hemisphere<float>& h = tables().f32;
  if (const float* p = h.ready.load(std::memory_order_acquire)) return p;
  std::lock_guard<std::mutex> lock(h.building);
  if (const float* p = h.ready.load(std::memory_order_relaxed)) return p;
  h.data.resize(2 * size_t(codeCount_ - northBase_));
  for (uint32_t k = northBase_; k < codeCount_; ++k) {
    const Vec3 c = decodeTrig(k);
    h.data[2 * size_t(k - northBase_)] = static_cast<float>(c.x);
    h.data[2 * size_t(k - northBase_) + 1] = static_cast<float>(c.z);
  }
  h.ready.store(h.data.data(), std::memory_order_release);
  return h.data.data();
}
const int16_t* RingCode::i16Table() const {
  return storedTable(tables().i16,
                     [](double v) { return static_cast<int16_t>(std::lround(v * 32767)); });
}
const int8_t* RingCode::i8Table() const {
  return storedTable(tables().i8,
                     [](double v) { return static_cast<int8_t>(std::lround(v * 127)); });
}

namespace {

// One decoded table entry: the stored hemisphere's e, y signed, scaled back (int tables) and
// renormalised (int tables but i8). Every multiplication by the sign is exact.
template <RingDecoder D, class T>
inline Vec3 tableEntry(const T* e, double ySign) {
  if constexpr (D == RingDecoder::tableF64 || D == RingDecoder::tableF32) {
    return {static_cast<double>(e[0]), ySign * static_cast<double>(e[1]),
            static_cast<double>(e[2])};
  } else {
    constexpr double kScale = D == RingDecoder::tableI16 ? 1.0 / 32767 : 1.0 / 127;
    const Vec3 v{e[0] * kScale, ySign * (e[1] * kScale), e[2] * kScale};
    if constexpr (D == RingDecoder::tableI8) {
      return v;
    } else {
      // |v| >= 1 - sqrt(3)/254 > 0 (i8; i16 closer still): never a division by zero.
      const double s = 1.0 / length(v);
      return {v.x * s, v.y * s, v.z * s};
    }
  }
}

}  // namespace

// One code from a stored hemisphere table (f64, i16, i8; f32 keeps y per row and has its own):
// its index there and the sign of its y.
template <RingDecoder D, class T>
inline Vec3 RingCode::decodeTable(const T* table, uint32_t code) const {
  if (code >= codeCount_) code = 0;
  double sign;
  const uint32_t k = hemisphereIndex(code, &sign);
  return tableEntry<D>(table + 3 * size_t(k), sign);
}

Vec3 RingCode::decodeF64(uint32_t code) const {
  return decodeTable<RingDecoder::tableF64>(f64Table(), code);
}

Vec3 RingCode::decodeF32(uint32_t code) const {
  const float* t = f32Table();
  if (code >= codeCount_) code = 0;
  const DecodeRow& row = decodeRows_[rowOf(code)];
  const float* e = t + 2 * size_t(code + row.shift);
  return {static_cast<double>(e[0]), row.yF32, static_cast<double>(e[1])};
}

Vec3 RingCode::decodeI16(uint32_t code) const {
  return decodeTable<RingDecoder::tableI16>(i16Table(), code);
}

Vec3 RingCode::decodeI8(uint32_t code) const {
  return decodeTable<RingDecoder::tableI8>(i8Table(), code);
}

Vec3 RingCode::decodeI8Renormalised(uint32_t code) const {
  return decodeTable<RingDecoder::tableI8Renormalised>(i8Table(), code);
}

void RingCode::decodeF32Many(std::span<const uint32_t> in, std::span<Vec3> out) const {
  const float* table = f32Table();
  const uint32_t count = codeCount_;
  const DecodeRow* rows = decodeRows_.data();
  auto decodeAll = [&](auto rowOf) {
    for (size_t i = 0; i < in.size(); ++i) {
      const uint32_t code = in[i] < count ? in[i] : 0;
      const DecodeRow& row = rows[rowOf(code)];
      const float* e = table + 2 * size_t(code + row.shift);
#if POVCODEC_RING_AVX2  // x86-64: both floats in one load and one conversion (SSE2)
      const __m128d xz =
          _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(e))));
      _mm_storeu_pd(&out[i].x, _mm_unpacklo_pd(xz, _mm_set_sd(row.yF32)));
      _mm_storeh_pd(&out[i].z, xz);
#else
      out[i] = {static_cast<double>(e[0]), row.yF32, static_cast<double>(e[1])};
#endif
    }
  };
  if (codeSteps_ <= 1) {  // rowOf with its one step written out (FS264)
    const int32_t* bucketRow = codeBucketRow_.data();
    const int bucketShift = codeShift_;
    decodeAll([&](uint32_t code) {
      const int r = bucketRow[code >> bucketShift];
      return r + (rows[r].nextBase <= code);
    });
  } else {
    decodeAll([&](uint32_t code) { return rowOf(code); });
  }
}

template <RingDecoder D, class T>
void RingCode::decodeTableMany(const T* table, std::span<const uint32_t> in,
                               std::span<Vec3> out) const {
  const uint32_t count = codeCount_;
  const int32_t* bucketRow = codeBucketRow_.data();
  const uint32_t* base = base_.data();
  const uint32_t* shift = hemisphereShift_.data();
  const double* sign = hemisphereSign_.data();
  const int bucketShift = codeShift_;
  auto decodeAll = [&](auto rowOf) {
    for (size_t i = 0; i < in.size(); ++i) {
      const uint32_t code = in[i] < count ? in[i] : 0;
      const int r = rowOf(code);
      out[i] = tableEntry<D>(table + 3 * size_t(code + shift[r]), sign[r]);
    }
  };
  if (codeSteps_ <= 1) {  // rowOf with its one step written out (FS264)
    decodeAll([&](uint32_t code) {
      const int r = bucketRow[code >> bucketShift];
      return r + (base[r + 1] <= code);
    });
  } else {
    decodeAll([&](uint32_t code) { return rowOf(code); });
  }
}

void RingCode::decodeMany(RingDecoder dec, std::span<const uint32_t> in,
                          std::span<Vec3> out) const {
  switch (dec) {
    case RingDecoder::trig:
      for (size_t i = 0; i < in.size(); ++i) out[i] = decodeTrig(in[i]);
      return;
    case RingDecoder::tableF64:
      return decodeTableMany<RingDecoder::tableF64>(f64Table(), in, out);
    case RingDecoder::tableF32:
      return decodeF32Many(in, out);
    case RingDecoder::tableI16:
      return decodeTableMany<RingDecoder::tableI16>(i16Table(), in, out);
    case RingDecoder::tableI8:
      return decodeTableMany<RingDecoder::tableI8>(i8Table(), in, out);
    case RingDecoder::tableI8Renormalised:
      break;
  }
  decodeTableMany<RingDecoder::tableI8Renormalised>(i8Table(), in, out);
}

Vec3 RingCode::decode(RingDecoder dec, uint32_t code) const {
  switch (dec) {
    case RingDecoder::trig:
      return decodeTrig(code);
    case RingDecoder::tableF64:
      return decodeF64(code);
    case RingDecoder::tableF32:
      return decodeF32(code);
    case RingDecoder::tableI16:
      return decodeI16(code);
    case RingDecoder::tableI8:
      return decodeI8(code);
    case RingDecoder::tableI8Renormalised:
      break;
  }
  return decodeI8Renormalised(code);
}

}  // namespace povcodec
