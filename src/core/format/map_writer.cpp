#include "povcodec/format/map_writer.h"

#include <fcntl.h>
#include <isa-l/crc.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

namespace povcodec {

namespace {

constexpr Endian kNative =
    std::endian::native == std::endian::little ? Endian::little : Endian::big;

std::string systemError() {
  return std::strerror(errno);
}

// Writeback of the temporary file is started each time this much has been written since the
// last start: large enough for big sequential requests, small enough that the disk starts
// early and the final fsync has at most this much (plus what is still in flight) left.
constexpr uint64_t kWritebackStep = 8u << 20;
// Writes below this size are gathered (a caller writing record by record costs no system call
// per record); larger ones go straight from the caller's buffer to write(2).
constexpr size_t kGatherBytes = 64u << 10;

mode_t currentUmask() {
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}

}  // namespace

MapWriter::MapWriter(MapWriter&& o) noexcept {
  *this = std::move(o);
}

MapWriter& MapWriter::operator=(MapWriter&& o) noexcept {
  if (this != &o) {
    discard();
    path_ = std::move(o.path_);
    tempPath_ = std::move(o.tempPath_);
    fd_ = std::exchange(o.fd_, -1);
    ownsFd_ = std::exchange(o.ownsFd_, false);
    pending_ = std::move(o.pending_);
    written_ = o.written_;
    writebackFrom_ = o.writebackFrom_;
    endian_ = o.endian_;
    durability_ = o.durability_;
    bodyCrc_ = o.bodyCrc_;
    sectionsBegun_ = o.sectionsBegun_;
    remaining_ = o.remaining_;
    finished_ = std::exchange(o.finished_, true);
  }
  return *this;
}

MapWriter::~MapWriter() {
  discard();
}

void MapWriter::discard() {
  if (finished_) return;
  finished_ = true;
  if (fd_ >= 0 && ownsFd_) ::close(fd_);
  fd_ = -1;
  if (!tempPath_.empty()) ::unlink(tempPath_.c_str());
}

namespace {

// The rename is an entry in OUT's folder: until the folder reaches the disk a crash can undo it
// (OUT whole but old, or absent) although the data is durable. Best effort: OUT is already in
// place and whole, and some file systems refuse fsync on a folder (EINVAL), so a failure here is
// not an error of the conversion.
void syncDirectoryOf(const std::string& file) {
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  const int dfd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  (void)::fsync(dfd);
  ::close(dfd);
}

}  // namespace

Result<MapWriter> MapWriter::create(const std::string& path, Endian endian, Durability durability) {
  MapWriter w;
  w.path_ = path;
  w.endian_ = endian;
  w.durability_ = durability;
  if (path == "-") {
    w.path_ = "(standard output)";
    w.fd_ = STDOUT_FILENO;
    return w;
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail(path, "is a directory");
    if (!S_ISREG(st.st_mode)) {
      // A FIFO or device: write straight into it; a rename would replace it with a file.
      w.fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
      if (w.fd_ < 0) return fail(path, "cannot open for writing: " + systemError());
      w.ownsFd_ = true;
      return w;
    }
  }
  const std::filesystem::path target(path);
  const std::filesystem::path dir =
      target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  std::string name = target.filename().string();
  name.insert(0, 1, '.');
  name.append(".povcodec-XXXXXX");
  std::string temp = (dir / name).string();
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) return fail(path, "cannot create a file in " + dir.string() + ": " + systemError());
  ::fchmod(fd, 0666 & ~currentUmask());  // mkstemp makes 0600; give OUT the usual mode
  w.tempPath_ = temp;
  w.fd_ = fd;
  w.ownsFd_ = true;
  return w;
}

Result<void> MapWriter::writeAll(const void* data, uint64_t n) {
  auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd_, p, std::min<uint64_t>(n, 1u << 30));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      if (k == 0) errno = ENOSPC;  // a regular file accepting nothing is out of space
      const std::string why = systemError();
      discard();
      return fail(path_, "cannot write: " + why);
    }
    p += k;
    n -= static_cast<uint64_t>(k);
    written_ += static_cast<uint64_t>(k);
  }
  if (written_ - writebackFrom_ >= kWritebackStep) startWriteback(false);
  return {};
}

void MapWriter::startWriteback(bool all) {
  // Only the temporary file: the data has to reach the disk before the rename anyway, and
  // starting now overlaps the disk with the conversion. Whole pages only, except at the end.
  // SYNC_FILE_RANGE_WRITE starts I/O without waiting for it; its errors are not checked
  // because fsync in finish() reports any that matter (a failure here changes nothing).
  if (tempPath_.empty() || durability_ == Durability::none) return;
  const uint64_t end = all ? written_ : written_ & ~uint64_t{4095};
  if (end <= writebackFrom_) return;
  ::sync_file_range(fd_, static_cast<off_t>(writebackFrom_),
                    static_cast<off_t>(end - writebackFrom_), SYNC_FILE_RANGE_WRITE);
  writebackFrom_ = end;
}

Result<void> MapWriter::flushPending() {
  if (pending_.empty()) return {};
  std::string bytes;
  bytes.swap(pending_);
  return writeAll(bytes.data(), bytes.size());
}

Result<void> MapWriter::put(const void* data, uint64_t n) {
  bodyCrc_ = crc32Fast(bodyCrc_, data, n);
  if (pending_.size() + n <= kGatherBytes) {
    pending_.append(static_cast<const char*>(data), n);
    return {};
  }
  if (auto ok = flushPending(); !ok) return ok;
  return writeAll(data, n);
}

Result<void> MapWriter::beginSection(Section s, uint64_t count) {
  const int expected = s == Section::surface ? 0 : 1;
  if (finished_ || sectionsBegun_ != expected || remaining_ != 0)
    return fail(path_, "internal error: sections written out of order");
  if (count > static_cast<uint64_t>(std::numeric_limits<int32_t>::max()))
    return fail(path_, std::string(sectionName(s)) + " photon count " + std::to_string(count) +
                           " does not fit POV-Ray's int count");
  uint32_t v = static_cast<uint32_t>(count);
  if (endian_ != kNative) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  ++sectionsBegun_;
  remaining_ = count;
  return put(&v, 4);
}

Result<void> MapWriter::write(std::span<const PhotonRecord> records) {
  if (records.size() > remaining_)
    return fail(path_, "internal error: more records than the section's count");
  remaining_ -= records.size();
  return put(records.data(), records.size() * kRecordBytes);
}

Result<void> MapWriter::finish(DirectionScheme scheme) {
  if (finished_ || sectionsBegun_ != 2 || remaining_ != 0)
    return fail(path_, "internal error: map finished before both sections were complete");
  Trailer t;
  t.scheme = scheme;
  t.tableChecksum = schemeTableChecksum(scheme);
  t.bodyCrc = bodyCrc_;
  t.endian = endian_;
  const auto bytes = serializeTrailer(t);
  if (auto ok = put(bytes.data(), bytes.size()); !ok) return ok;
  if (auto ok = flushPending(); !ok) return ok;
  // Errors of delayed writeback (a full disk, an I/O error) surface in fsync or close.
  const bool sync = !tempPath_.empty() && durability_ == Durability::sync;
  if (sync && ::fsync(fd_) != 0) {
    const std::string why = systemError();
    discard();
    return fail(path_, "cannot write: " + why);
  }
  if (ownsFd_) {
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) {
      const std::string why = systemError();
      discard();
      return fail(path_, "cannot write: " + why);
    }
  }
  if (!tempPath_.empty() && std::rename(tempPath_.c_str(), path_.c_str()) != 0) {
    const std::string why = systemError();
    discard();
    return fail(path_, "cannot move the finished file into place: " + why);
  }
  if (sync) syncDirectoryOf(tempPath_);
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
