#include "povcodec/format/exact_file.h"

#include <sys/stat.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "povcodec/format/crc32.h"

namespace povcodec {

namespace {

constexpr char kMagic[8] = {'P', 'V', 'C', 'E', 'X', 'A', 'C', 'T'};
// Records per read or write: 1.5 MiB of bytes at a time, whatever the file's size.
constexpr size_t kChunkRecords = 1 << 16;

uint32_t le32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}
uint64_t le64(const uint8_t* p) {
  return uint64_t{le32(p)} | uint64_t{le32(p + 4)} << 32;
}
void putLe32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void putLe64(uint8_t* p, uint64_t v) {
  putLe32(p, static_cast<uint32_t>(v));
  putLe32(p + 4, static_cast<uint32_t>(v >> 32));
}

std::string hex(uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", v);
  return s;
}

std::string photonName(const ExactDirections& e, uint64_t index) {
  return index < e.surfaceCount ? "surface photon " + std::to_string(index)
                                : "media photon " + std::to_string(index - e.surfaceCount);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

Result<ExactDirections> readExactFile(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) return fail(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fileno(file.get()), &st) != 0 || !S_ISREG(st.st_mode))
    return fail(path, "an exact-direction file must be a regular file");
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  const uint64_t smallest = kExactHeaderBytes + kExactCrcBytes;

  uint8_t header[kExactHeaderBytes] = {};
  const size_t got = std::fread(header, 1, sizeof header, file.get());
  if (got >= sizeof kMagic && std::memcmp(header, kMagic, sizeof kMagic) != 0)
    return failAt(path, 0, "not an exact-direction file (no PVCEXACT magic)");
  if (size < smallest || got < sizeof header)
    return fail(path, "truncated: " + std::to_string(size) +
                          " bytes, less than an exact-direction file's 32-byte header and "
                          "4-byte CRC");
  ExactDirections e;
  e.path = path;
  const uint32_t version = le32(header + 8);
  if (version != kExactVersion)
    return failAt(path, 8,
                  "exact-direction file version " + std::to_string(version) +
                      "; this povcodec reads version " + std::to_string(kExactVersion));
  e.surfaceCount = le32(header + 12);
  e.mediaCount = le32(header + 16);
  e.locationCrc = le32(header + 20);
  if (le64(header + 24) != 0) return failAt(path, 24, "reserved bytes 24-31 are not zero");
  const uint64_t n = uint64_t{e.surfaceCount} + e.mediaCount;
  const uint64_t expected = smallest + kExactRecordBytes * n;
  if (size != expected)
    return fail(path, std::to_string(size) + " bytes, but " + std::to_string(e.surfaceCount) +
                          " surface + " + std::to_string(e.mediaCount) +
                          " media photons make 32 + 24 x " + std::to_string(n) + " + 4 = " +
                          std::to_string(expected) + (size < expected ? " (truncated)" : ""));

  // The size matches the counts, so the vector is as large as the bytes behind it.
  uint32_t crc = crc32Update(0, header, sizeof header);
  e.directions.resize(n);
  std::vector<uint8_t> buffer(std::min<uint64_t>(n, kChunkRecords) * kExactRecordBytes);
  for (uint64_t first = 0; first < n; first += kChunkRecords) {
    const size_t count = static_cast<size_t>(std::min<uint64_t>(kChunkRecords, n - first));
    const size_t bytes = count * kExactRecordBytes;
    if (std::fread(buffer.data(), 1, bytes, file.get()) != bytes)
      return failAt(path, kExactHeaderBytes + first * kExactRecordBytes,
                    "unexpected end of file (did it shrink while being read?)");
    crc = crc32Update(crc, buffer.data(), bytes);
    for (size_t i = 0; i < count; ++i) {
      const uint8_t* r = buffer.data() + i * kExactRecordBytes;
      e.directions[first + i] = {std::bit_cast<double>(le64(r)), std::bit_cast<double>(le64(r + 8)),
                                 std::bit_cast<double>(le64(r + 16))};
    }
  }
  uint8_t stored[kExactCrcBytes];
  if (std::fread(stored, 1, sizeof stored, file.get()) != sizeof stored)
    return failAt(path, size - kExactCrcBytes, "unexpected end of file before the CRC-32");
  if (le32(stored) != crc)
    return failAt(path, size - kExactCrcBytes,
                  "CRC-32 mismatch: the file says " + hex(le32(stored)) + ", its bytes give " +
                      hex(crc) + " (damaged)");

  // Only after the CRC: a damaged file is reported as damaged, not as odd directions.
  for (uint64_t i = 0; i < n; ++i) {
    const Vec3 d = e.directions[i];
    const double norm2 = dot(d, d);
    if (!(std::fabs(norm2 - 1) <= kExactUnitTolerance)) {  // also catches NaN and infinities
      char v[128];
      std::snprintf(v, sizeof v, "(%.17g, %.17g, %.17g)", d.x, d.y, d.z);
      return failAt(path, kExactHeaderBytes + i * kExactRecordBytes,
                    photonName(e, i) + ": direction " + v + " is not a finite unit vector");
    }
  }
  return e;
}

Result<void> writeExactFile(const std::string& path, uint32_t surfaceCount, uint32_t mediaCount,
                            uint32_t locationCrc, std::span<const double> xyz,
                            const OutputRules& rules) {
  const uint64_t n = uint64_t{surfaceCount} + mediaCount;
  if (xyz.size() != 3 * n)
    return fail(path, "internal error: " + std::to_string(xyz.size()) + " doubles given for " +
                          std::to_string(n) + " photons (3 each)");
  POVCODEC_ASSIGN_OR_RETURN(auto file, OutputFile::create(path, rules));

  uint8_t header[kExactHeaderBytes] = {};
  std::memcpy(header, kMagic, sizeof kMagic);
  putLe32(header + 8, kExactVersion);
  putLe32(header + 12, surfaceCount);
  putLe32(header + 16, mediaCount);
  putLe32(header + 20, locationCrc);
  uint32_t crc = crc32Update(0, header, sizeof header);
  if (auto ok = file.writeAll(header, sizeof header); !ok) return ok;

  std::vector<uint8_t> buffer(std::min<uint64_t>(n, kChunkRecords) * kExactRecordBytes);
  for (uint64_t first = 0; first < n; first += kChunkRecords) {
    const size_t count = static_cast<size_t>(std::min<uint64_t>(kChunkRecords, n - first));
    for (size_t i = 0; i < count; ++i)
      for (int k = 0; k < 3; ++k)
        putLe64(buffer.data() + i * kExactRecordBytes + 8 * k,
                std::bit_cast<uint64_t>(xyz[3 * (first + i) + k]));
    const size_t bytes = count * kExactRecordBytes;
    crc = crc32Update(crc, buffer.data(), bytes);
    if (auto ok = file.writeAll(buffer.data(), bytes); !ok) return ok;
  }
  uint8_t tail[kExactCrcBytes];
  putLe32(tail, crc);
  if (auto ok = file.writeAll(tail, sizeof tail); !ok) return ok;
  return file.commit();
}

uint32_t locationCrcUpdate(uint32_t crc, std::span<const PhotonRecord> records) {
  // Gathered into one buffer per stretch: one CRC call per 12 bytes would cost more than the CRC.
  constexpr size_t kStretch = 1024;
  uint8_t bytes[kStretch * 12];
  for (size_t first = 0; first < records.size(); first += kStretch) {
    const size_t count = std::min(kStretch, records.size() - first);
    for (size_t i = 0; i < count; ++i) std::memcpy(bytes + 12 * i, records[first + i].loc, 12);
    crc = crc32Update(crc, bytes, 12 * count);
  }
  return crc;
}

// ---- ExactMatch ---------------------------------------------------------------------------------

ExactMatch::ExactMatch(const ExactDirections& exact, std::string mapPath)
    : exact_(&exact), mapPath_(std::move(mapPath)) {}

Unexpected<Error> ExactMatch::countMismatch(uint64_t surface, uint64_t media) const {
  auto counts = [](uint64_t s, std::string m) {
    return std::to_string(s) + " surface + " + m + " media photons";
  };
  return fail(exact_->path, "holds the exact directions of " +
                                counts(exact_->surfaceCount, std::to_string(exact_->mediaCount)) +
                                ", " + mapPath_ + " has " +
                                counts(surface, media == UINT64_MAX ? "?" : std::to_string(media)) +
                                ": not this map's exact-direction file");
}

Result<void> ExactMatch::start(const MapLayout& layout) {
  const uint64_t media = layout.mediaCount.value_or(UINT64_MAX);
  if (layout.surfaceCount != exact_->surfaceCount ||
      (layout.mediaCount && *layout.mediaCount != exact_->mediaCount))
    return countMismatch(layout.surfaceCount, media);
  return {};
}

Result<std::span<const Vec3>> ExactMatch::next(const Chunk& chunk,
                                               std::span<const PhotonRecord> records) {
  const bool surface = chunk.section == Section::surface;
  const uint64_t have = surface ? exact_->surfaceCount : exact_->mediaCount;
  const uint64_t seen = surface ? surface_ : media_;
  // More records than the file has directions for: the counts differ (a map on a pipe, whose
  // media count start() could not see, gets here).
  if (chunk.first != seen || seen + chunk.count > have)
    return countMismatch(surface ? seen + chunk.count : exact_->surfaceCount,
                         surface ? UINT64_MAX : seen + chunk.count);
  crc_ = locationCrcUpdate(crc_, records.first(chunk.count));
  (surface ? surface_ : media_) += chunk.count;
  const uint64_t offset = (surface ? 0 : exact_->surfaceCount) + chunk.first;
  return std::span<const Vec3>(exact_->directions.data() + offset, chunk.count);
}

Result<void> ExactMatch::finish() {
  if (surface_ != exact_->surfaceCount || media_ != exact_->mediaCount)
    return countMismatch(surface_, media_);
  if (crc_ != exact_->locationCrc)
    return fail(exact_->path, "location CRC-32 " + hex(exact_->locationCrc) + " differs from " +
                                  mapPath_ + "'s " + hex(crc_) +
                                  ": the exact directions of other photons, not this map's");
  return {};
}

}  // namespace povcodec
