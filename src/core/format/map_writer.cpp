#include "povcodec/format/map_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <limits>
#include <utility>

#include "povcodec/format/crc32.h"

namespace povcodec {

namespace {

constexpr Endian kNative =
    std::endian::native == std::endian::little ? Endian::little : Endian::big;

// Writeback of the temporary file is started each time this much has been written since the
// last start: large enough for big sequential requests, small enough that the disk starts
// early and the final fsync has at most this much (plus what is still in flight) left.
constexpr uint64_t kWritebackStep = 8u << 20;
// Writes below this size are gathered (a caller writing record by record costs no system call
// per record); larger ones go straight from the caller's buffer to write(2).
constexpr size_t kGatherBytes = 64u << 10;

}  // namespace

Result<MapWriter> MapWriter::create(const std::string& path, Endian endian, Durability durability) {
  OutputRules rules;
  rules.durability = durability;
  return create(path, endian, rules);
}

Result<MapWriter> MapWriter::create(const std::string& path, Endian endian,
                                    const OutputRules& rules) {
  POVCODEC_ASSIGN_OR_RETURN(auto out, OutputFile::create(path, rules));
  MapWriter w(std::move(out));
  w.endian_ = endian;
  return w;
}

Result<void> MapWriter::writeAll(const void* data, uint64_t n) {
  if (auto ok = out_.writeAll(data, n); !ok) return ok;
  written_ += n;
  if (written_ - writebackFrom_ >= kWritebackStep) startWriteback(false);
  return {};
}

namespace {

// Starts writeback of [from, written) of `out` and moves `from` to where it stopped: whole
// pages only unless `all`. Only the temporary file: the data has to reach the disk before the
// rename anyway, and starting now overlaps the disk with the conversion. SYNC_FILE_RANGE_WRITE
// starts I/O without waiting for it; its errors are not checked because fsync in finish()
// reports any that matter (a failure here changes nothing).
void startWritebackOf(const OutputFile& out, uint64_t& from, uint64_t written, bool all) {
  if (out.direct() || out.durability() == Durability::none) return;
  const uint64_t end = all ? written : written & ~uint64_t{4095};
  if (end <= from) return;
  ::sync_file_range(out.fd(), static_cast<off_t>(from), static_cast<off_t>(end - from),
                    SYNC_FILE_RANGE_WRITE);
  from = end;
}

}  // namespace

void MapWriter::startWriteback(bool all) {
  startWritebackOf(out_, writebackFrom_, written_, all);
}

Result<void> MapWriter::flushPending() {
  if (pending_.empty()) return {};
  std::string bytes;
  bytes.swap(pending_);
  return writeAll(bytes.data(), bytes.size());
}

Result<void> MapWriter::put(const void* data, uint64_t n) {
  bodyCrc_ = crc32Update(bodyCrc_, data, n);
  if (pending_.size() + n <= kGatherBytes) {
    pending_.append(static_cast<const char*>(data), n);
    return {};
  }
  if (auto ok = flushPending(); !ok) return ok;
  return writeAll(data, n);
}

namespace {

// A section's count as the map stores it: POV-Ray's int, in the map's byte order.
Result<uint32_t> countBytes(const std::string& name, Endian endian, Section s, uint64_t count) {
  if (count > static_cast<uint64_t>(std::numeric_limits<int32_t>::max()))
    return fail(name, std::string(sectionName(s)) + " photon count " + std::to_string(count) +
                          " does not fit POV-Ray's int count");
  uint32_t v = static_cast<uint32_t>(count);
  if (endian != kNative) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  return v;
}

}  // namespace

Result<void> MapWriter::beginSection(Section s, uint64_t count) {
  const int expected = s == Section::surface ? 0 : 1;
  if (finished_ || sectionsBegun_ != expected || remaining_ != 0)
    return fail(out_.name(), "internal error: sections written out of order");
  POVCODEC_ASSIGN_OR_RETURN(auto v, countBytes(out_.name(), endian_, s, count));
  ++sectionsBegun_;
  remaining_ = count;
  return put(&v, 4);
}

MapWriter::Part MapWriter::part(uint64_t at) const {
  Part p;
  p.writer_ = this;
  p.begin_ = p.at_ = p.writebackFrom_ = at;
  return p;
}

Result<void> MapWriter::Part::put(const void* data, uint64_t n) {
  crc_ = crc32Update(crc_, data, n);
  if (auto ok = writer_->out_.writeAt(data, n, at_); !ok) return ok;
  at_ += n;
  // Writeback of this part's stretch, as for a sequential body.
  if (at_ - writebackFrom_ >= kWritebackStep)
    startWritebackOf(writer_->out_, writebackFrom_, at_, false);
  return {};
}

Result<void> MapWriter::Part::putCount(Section s, uint64_t count) {
  POVCODEC_ASSIGN_OR_RETURN(auto v, countBytes(writer_->out_.name(), writer_->endian_, s, count));
  return put(&v, 4);
}

Result<void> MapWriter::Part::put(std::span<const PhotonRecord> records) {
  return put(records.data(), records.size() * kRecordBytes);
}

Result<void> MapWriter::finishParts(DirectionScheme scheme, std::span<const Part> parts,
                                    bool trailer) {
  if (!writesInParts() || parts.empty() || parts.front().begin() != 0)
    return fail(out_.name(), "internal error: a body in parts written out of order");
  uint32_t crc = 0;
  for (size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].writer_ != this || (k > 0 && parts[k].begin() != parts[k - 1].end()))
      return fail(out_.name(), "internal error: the parts of a body leave a gap");
    crc = crc32Combine(crc, parts[k].crc_, parts[k].end() - parts[k].begin());
  }
  // The trailer follows the body: write(2) continues at the file offset, which the parts'
  // pwrite(2) left at 0.
  const uint64_t end = parts.back().end();
  if (::lseek(out_.fd(), static_cast<off_t>(end), SEEK_SET) < 0)
    return fail(out_.name(), std::string("cannot write: ") + std::strerror(errno));
  written_ = writebackFrom_ = end;
  bodyCrc_ = crc;
  sectionsBegun_ = 2;
  remaining_ = 0;
  startWriteback(true);
  return finish(scheme, trailer);
}

Result<void> MapWriter::write(std::span<const PhotonRecord> records) {
  if (records.size() > remaining_)
    return fail(out_.name(), "internal error: more records than the section's count");
  remaining_ -= records.size();
  return put(records.data(), records.size() * kRecordBytes);
}

Result<void> MapWriter::finish(DirectionScheme scheme, bool trailer) {
  if (finished_ || sectionsBegun_ != 2 || remaining_ != 0)
    return fail(out_.name(), "internal error: map finished before both sections were complete");
  if (!trailer && scheme != DirectionScheme::legacy)
    return fail(out_.name(), "internal error: only a legacy map can go without its trailer");
  if (trailer) {
    Trailer t;
    t.scheme = scheme;
    t.tableChecksum = schemeTableChecksum(scheme);
    t.bodyCrc = bodyCrc_;
    t.endian = endian_;
    const auto bytes = serializeTrailer(t);
    if (auto ok = put(bytes.data(), bytes.size()); !ok) return ok;
  }
  if (auto ok = flushPending(); !ok) return ok;
  if (auto ok = out_.commit(); !ok) return ok;
  finished_ = true;
  return {};
}

}  // namespace povcodec
