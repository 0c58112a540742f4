// The C interface (c_api.h): thin wrappers over the codecs, the trailer and the map reader. No
// exception crosses it: every entry point that can allocate catches and reports failure.
#include "povcodec/c_api.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "c_api_message.h"
#include "codecs/ring_code_private.h"
#include "povcodec/c_api_exact.h"
#include "povcodec/codec.h"
#include "povcodec/codecs/ring_code.h"
#include "povcodec/format/crc32.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/format/scheme.h"
#include "povcodec/format/trailer.h"

namespace {

using povcodec::DirectionScheme;
using povcodec::SchemeInfo;

// The scheme's row (scheme.h), or nullptr for any other int.
const SchemeInfo* schemeOf(int scheme) {
  return scheme < 0 ? nullptr : povcodec::findScheme(static_cast<uint32_t>(scheme));
}

// The codec a renderer's scheme id encodes and decodes with: the scheme's coder with POV-Ray's
// own legacy decode (edge) and the nearest ring encoder. Each found on its first use, so that a
// renderer of one scheme builds only that codec's registry group (two threads may both look one
// up: they store the same pointer).
const povcodec::DirectionCodec* codecOf(const SchemeInfo& s) {
  static std::array<std::atomic<const povcodec::DirectionCodec*>, povcodec::kSchemes.size()>
      found{};
  std::atomic<const povcodec::DirectionCodec*>& slot = found[static_cast<size_t>(s.id)];
  if (const povcodec::DirectionCodec* c = slot.load(std::memory_order_acquire)) return c;
  const povcodec::DirectionCodec* c =
      povcodec::findCodec(povcodec::schemeCoder(s.id, povcodec::LegacyDecode::edge));
  slot.store(c, std::memory_order_release);
  return c;
}

// The names povcodec_scheme_id accepts, quoted, for an error message: "legacy", "fs264", ...
std::string quotedChoices() {
  std::vector<std::string> quoted;
  for (const SchemeInfo& s : povcodec::kSchemes)
    if (s.current) quoted.push_back('"' + std::string(s.name) + '"');
  std::string choices;
  for (size_t i = 0; i < quoted.size(); ++i) {
    if (i > 0) choices += i + 1 == quoted.size() ? " or " : ", ";
    choices += quoted[i];
  }
  return choices;
}

void setPlusX(double out[3]) {
  out[0] = 1;
  out[1] = 0;
  out[2] = 0;
}

// load_exact's table (povcodec_use_exact_directions): the pointer is published after the count
// it covers, so a reader that sees the pointer sees its count.
std::atomic<uint64_t> exactCount{0};
std::atomic<const double*> exactTable{nullptr};

using povcodec::capi::copyMessage;
using povcodec::capi::guarded;

// Reads the whole map, handing each chunk and the buffer that holds it to visit (returning
// Result<void>); the first error, the reader's or visit's, stops it.
template <class Visit>
povcodec::Result<void> readWholeMap(povcodec::MapReader& reader, Visit visit) {
  std::vector<povcodec::PhotonRecord> buffer(4096);
  for (;;) {
    POVCODEC_ASSIGN_OR_RETURN(auto chunk, reader.next(buffer));
    if (chunk.count == 0) return {};
    if (auto ok = visit(chunk, std::span<const povcodec::PhotonRecord>(buffer)); !ok) return ok;
  }
}

// Every 16-bit code's direction as povcodec_decode gives it, as floats (the float table
// decoder's doubles are floats converted), by the batch decode: a renderer pays this on its first
// photon.
std::vector<float> decodeTableOf(const povcodec::DirectionCodec& codec) {
  constexpr uint32_t kCodes = 65536;
  std::vector<uint32_t> codes(kCodes);
  for (uint32_t code = 0; code < kCodes; ++code) codes[code] = code;
  std::vector<povcodec::Vec3> d(kCodes);
  codec.decodeMany(codes, d);
  std::vector<float> t(3 * size_t{kCodes});
  for (uint32_t code = 0; code < kCodes; ++code) {
    t[3 * code] = static_cast<float>(d[code].x);
    t[3 * code + 1] = static_cast<float>(d[code].y);
    t[3 * code + 2] = static_cast<float>(d[code].z);
  }
  return t;
}

// The ring code behind a scheme's coder (FS264, tuned16), or nullptr (legacy, oct24, unknown).
const povcodec::RingCode* ringOf(int scheme) {
  const SchemeInfo* s = schemeOf(scheme);
  return s ? povcodec::ringCodeOf(*codecOf(*s)) : nullptr;
}

}  // namespace

extern "C" {

int povcodec_abi_version(void) {
  return POVCODEC_ABI_VERSION;
}

int povcodec_scheme_id(const char* name) {
  if (name == nullptr) return -1;
  const SchemeInfo* s = povcodec::findScheme(std::string_view(name));
  return s && s->current ? static_cast<int>(s->id) : -1;
}

const char* povcodec_scheme_name(int scheme) {
  const SchemeInfo* s = schemeOf(scheme);
  return s ? s->name.data() : nullptr;  // the table's names are string literals: NUL-terminated
}

const char* povcodec_scheme_choices(void) {
  static const std::string choices = quotedChoices();
  return choices.c_str();
}

uint32_t povcodec_encode(int scheme, double x, double y, double z) {
  const SchemeInfo* s = schemeOf(scheme);
  if (!s) return POVCODEC_NO_CODE;
  return codecOf(*s)->encode(povcodec::Vec3{x, y, z});
}

int povcodec_decode(int scheme, uint32_t code, double out[3]) {
  povcodec::Vec3 d;
  if (const SchemeInfo* s = schemeOf(scheme)) {
    d = codecOf(*s)->decode(code);
  } else if (scheme == POVCODEC_EXACT_INDEX) {
    const double* table = exactTable.load(std::memory_order_acquire);
    if (table == nullptr || code >= exactCount.load(std::memory_order_relaxed)) {
      setPlusX(out);
      return -1;
    }
    d = {table[3 * size_t{code}], table[3 * size_t{code} + 1], table[3 * size_t{code} + 2]};
  } else {
    setPlusX(out);
    return -1;
  }
  out[0] = d.x;
  out[1] = d.y;
  out[2] = d.z;
  return 0;
}

int povcodec_put_direction(int scheme, uint32_t code, unsigned char bytes[3]) {
  if (const SchemeInfo* s = schemeOf(scheme))
    povcodec::putDirectionCode(s->layout, code, bytes);  // legacy: byte 19 stays as it is
  else if (scheme == POVCODEC_EXACT_INDEX)
    povcodec::putDirectionCode(povcodec::CodeLayout::code24, code, bytes);
  else
    return -1;
  return 0;
}

uint32_t povcodec_get_direction(int scheme, const unsigned char bytes[3]) {
  if (const SchemeInfo* s = schemeOf(scheme)) return povcodec::getDirectionCode(s->layout, bytes);
  if (scheme == POVCODEC_EXACT_INDEX)
    return povcodec::getDirectionCode(povcodec::CodeLayout::code24, bytes);
  return 0;
}

int povcodec_encode_direction(int scheme, double x, double y, double z, unsigned char bytes[3]) {
  // A renderer calls this for every photon it stores: the row by index, no look-up of a name.
  const SchemeInfo* s = schemeOf(scheme);
  if (!s) return -1;
  povcodec::putDirectionCode(s->layout, codecOf(*s)->encode(povcodec::Vec3{x, y, z}), bytes);
  return 0;
}

const float* povcodec_decode_table(int scheme) {
  try {
    const povcodec::RingCode* ring = ringOf(scheme);
    if (ring == nullptr || ring->codeCount() != 65536) return nullptr;
    // One table per scheme id, built on first use and never freed; the pointer is published
    // after the table it points to.
    constexpr size_t kIds = povcodec::kSchemes.size();
    static std::array<std::atomic<const float*>, kIds> ready{};
    static std::array<std::once_flag, kIds> once;
    static std::array<std::vector<float>, kIds> tables;
    const size_t id = static_cast<size_t>(scheme);
    if (const float* t = ready[id].load(std::memory_order_acquire)) return t;
    std::call_once(once[id], [&] {
      tables[id] = decodeTableOf(*codecOf(*schemeOf(scheme)));
      ready[id].store(tables[id].data(), std::memory_order_release);
    });
    return tables[id].data();
  } catch (const std::exception&) {  // no memory: the caller decodes one call a photon
  }
  return nullptr;
}

int povcodec_encode_directions(int scheme, size_t n, const double* xyz,
                               unsigned char* const* bytes) {
  const SchemeInfo* s = schemeOf(scheme);
  if (!s) return -1;
  const povcodec::RingCode* ring = ringOf(scheme);
  if (ring == nullptr) {
    // No batch kernel: legacy's and oct24's single encode is already straight-line arithmetic.
    for (size_t i = 0; i < n; ++i)
      povcodec_encode_direction(scheme, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], bytes[i]);
    return 0;
  }
  // Chunks on the stack: no allocation (a renderer calls this from every shooting thread).
  constexpr size_t kChunk = 256;
  povcodec::Vec3 in[kChunk];
  uint32_t codes[kChunk];
  for (size_t start = 0; start < n; start += kChunk) {
    const size_t m = std::min(kChunk, n - start);
    for (size_t i = 0; i < m; ++i) {
      const double* d = xyz + 3 * (start + i);
      in[i] = povcodec::Vec3{d[0], d[1], d[2]};
    }
    ring->encodeNearestMany(std::span<const povcodec::Vec3>(in, m), std::span<uint32_t>(codes, m));
    for (size_t i = 0; i < m; ++i)
      povcodec::putDirectionCode(s->layout, codes[i], bytes[start + i]);
  }
  return 0;
}

int povcodec_decode_direction(int scheme, const unsigned char bytes[3], double out[3]) {
  return povcodec_decode(scheme, povcodec_get_direction(scheme, bytes), out);
}

uint32_t povcodec_crc32(uint32_t crc, const void* data, size_t size) {
  return povcodec::crc32Update(crc, data, size);
}

int povcodec_trailer(int scheme, uint32_t body_crc, int big_endian,
                     unsigned char out[POVCODEC_TRAILER_BYTES]) {
  if (!schemeOf(scheme)) return -1;
  povcodec::Trailer t;
  t.scheme = static_cast<DirectionScheme>(scheme);
  t.tableChecksum = povcodec::schemeTableChecksum(t.scheme);
  t.bodyCrc = body_crc;
  t.endian = big_endian ? povcodec::Endian::big : povcodec::Endian::little;
  const auto bytes = povcodec::serializeTrailer(t);
  static_assert(bytes.size() == POVCODEC_TRAILER_BYTES);
  std::memcpy(out, bytes.data(), bytes.size());
  return 0;
}

int povcodec_check_map(const char* path, struct povcodec_map_facts* facts, char* message,
                       size_t message_size) {
  return guarded(path, message, message_size, [&] {
    if (path == nullptr || facts == nullptr) {
      copyMessage("povcodec_check_map: no path or no facts to fill", message, message_size);
      return -1;
    }
    auto reader = povcodec::MapReader::open(path);
    if (!reader) {
      copyMessage(reader.error().describe(), message, message_size);
      return -1;
    }
    uint64_t records[2] = {0, 0};  // surface, media
    auto read = readWholeMap(*reader, [&](const povcodec::Chunk& chunk, auto) {
      records[chunk.section == povcodec::Section::surface ? 0 : 1] += chunk.count;
      return povcodec::Result<void>{};
    });
    if (!read) {
      copyMessage(read.error().describe(), message, message_size);
      return -1;
    }
    const povcodec::MapLayout& layout = reader->layout();
    facts->scheme = static_cast<int>(layout.scheme);
    facts->has_trailer = layout.trailer.has_value() ? 1 : 0;
    facts->big_endian = layout.endian == povcodec::Endian::big ? 1 : 0;
    facts->surface_count = records[0];
    facts->media_count = records[1];
    return 0;
  });
}

int povcodec_read_exact(const char* exact_path, const char* map_path, double** xyz,
                        uint64_t* surface_count, uint64_t* media_count, char* message,
                        size_t message_size) {
  if (xyz != nullptr) *xyz = nullptr;
  return guarded(exact_path, message, message_size, [&] {
    if (exact_path == nullptr || map_path == nullptr || xyz == nullptr ||
        surface_count == nullptr || media_count == nullptr) {
      copyMessage("povcodec_read_exact: a NULL argument", message, message_size);
      return -1;
    }
    auto exact = povcodec::readExactFile(exact_path);
    if (!exact) {
      copyMessage(exact.error().describe(), message, message_size);
      return -1;
    }
    // The same check as stats/convert/render --exact: every chunk of the map through ExactMatch.
    auto reader = povcodec::MapReader::open(map_path);
    if (!reader) {
      copyMessage(reader.error().describe(), message, message_size);
      return -1;
    }
    povcodec::ExactMatch match(*exact, map_path);
    auto started = match.start(reader->layout());
    if (!started) {
      copyMessage(started.error().describe(), message, message_size);
      return -1;
    }
    auto read = readWholeMap(*reader, [&](const povcodec::Chunk& chunk, auto records) {
      auto directions = match.next(chunk, records);
      return directions ? povcodec::Result<void>{}
                        : povcodec::Result<void>(povcodec::unexpected(directions.error()));
    });
    if (!read) {
      copyMessage(read.error().describe(), message, message_size);
      return -1;
    }
    auto finished = match.finish();
    if (!finished) {
      copyMessage(finished.error().describe(), message, message_size);
      return -1;
    }
    const size_t n = exact->directions.size();
    auto* out = static_cast<double*>(std::malloc(3 * std::max<size_t>(n, 1) * sizeof(double)));
    if (out == nullptr) {
      copyMessage(std::string(exact_path) + ": out of memory", message, message_size);
      return -1;
    }
    for (size_t i = 0; i < n; ++i) {
      out[3 * i] = exact->directions[i].x;
      out[3 * i + 1] = exact->directions[i].y;
      out[3 * i + 2] = exact->directions[i].z;
    }
    *xyz = out;
    *surface_count = exact->surfaceCount;
    *media_count = exact->mediaCount;
    return 0;
  });
}

void povcodec_free(void* p) {
  std::free(p);
}

int povcodec_use_exact_directions(const double* xyz, uint64_t count) {
  if (count > POVCODEC_EXACT_INDEX_LIMIT) return -1;
  if (xyz == nullptr) count = 0;
  exactTable.store(nullptr, std::memory_order_release);
  exactCount.store(count, std::memory_order_relaxed);
  exactTable.store(xyz, std::memory_order_release);
  return 0;
}

}  // extern "C"
