#include "povcodec/format/map_writer.h"

#include <isa-l/crc.h>
#include <sys/stat.h>

#include <bit>
#include <limits>
#include <utility>

namespace povcodec {

namespace {

constexpr Endian kNative =
    std::endian::native == std::endian::little ? Endian::little : Endian::big;

// Writes below this size are gathered (a caller writing record by record costs no system call
// per record); larger ones go straight from the caller's buffer to write(2).
constexpr size_t kGatherBytes = 64u << 10;

}  // namespace

Result<MapWriter> MapWriter::create(const std::string& path, Endian endian, Durability durability) {
  auto file = AtomicFile::create(path, durability);
  if (!file) return povcodec::unexpected(file.error());
  MapWriter w(std::move(*file));
  w.endian_ = endian;
  return w;
}

Result<void> MapWriter::flushPending() {
  if (pending_.empty()) return {};
  std::string bytes;
  bytes.swap(pending_);
  return file_.write(bytes.data(), bytes.size());
}

Result<void> MapWriter::put(const void* data, uint64_t n) {
  bodyCrc_ = crc32Fast(bodyCrc_, data, n);
  if (pending_.size() + n <= kGatherBytes) {
    pending_.append(static_cast<const char*>(data), n);
    return {};
  }
  if (auto ok = flushPending(); !ok) return ok;
  return file_.write(data, n);
}

Result<void> MapWriter::beginSection(Section s, uint64_t count) {
  const int expected = s == Section::surface ? 0 : 1;
  if (finished_ || sectionsBegun_ != expected || remaining_ != 0)
    return fail(path(), "internal error: sections written out of order");
  if (count > static_cast<uint64_t>(std::numeric_limits<int32_t>::max()))
    return fail(path(), std::string(sectionName(s)) + " photon count " + std::to_string(count) +
                            " does not fit POV-Ray's int count");
  uint32_t v = static_cast<uint32_t>(count);
  if (endian_ != kNative) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  ++sectionsBegun_;
  remaining_ = count;
  return put(&v, 4);
}

Result<void> MapWriter::write(std::span<const PhotonRecord> records) {
  if (records.size() > remaining_)
    return fail(path(), "internal error: more records than the section's count");
  remaining_ -= records.size();
  return put(records.data(), records.size() * kRecordBytes);
}

Result<void> MapWriter::finish(DirectionScheme scheme) {
  if (finished_ || sectionsBegun_ != 2 || remaining_ != 0)
    return fail(path(), "internal error: map finished before both sections were complete");
  Trailer t;
  t.scheme = scheme;
  t.tableChecksum = schemeTableChecksum(scheme);
  t.bodyCrc = bodyCrc_;
  t.endian = endian_;
  const auto bytes = serializeTrailer(t);
  if (auto ok = put(bytes.data(), bytes.size()); !ok) return ok;
  if (auto ok = flushPending(); !ok) return ok;
  if (auto ok = file_.commit(); !ok) return ok;
  finished_ = true;
  return {};
}

uint32_t crc32Fast(uint32_t crc, const void* data, uint64_t size) {
  // ISA-L's reflected CRC-32 is zlib's (same polynomial, same pre- and post-inversion, so a
  // running value chains the same way); it picks its PCLMUL/AVX-512 code at run time.
  return crc32_gzip_refl(crc, static_cast<const unsigned char*>(data), size);
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace povcodec
