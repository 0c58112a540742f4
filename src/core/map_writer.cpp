#include "povcodec/map_writer.h"

#include <sys/stat.h>
#include <unistd.h>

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
    file_ = std::exchange(o.file_, nullptr);
    ownsFile_ = std::exchange(o.ownsFile_, false);
    endian_ = o.endian_;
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
  if (file_ && ownsFile_) std::fclose(file_);
  file_ = nullptr;
  if (!tempPath_.empty()) ::unlink(tempPath_.c_str());
}

Result<MapWriter> MapWriter::create(const std::string& path, Endian endian) {
  MapWriter w;
  w.path_ = path;
  w.endian_ = endian;
  if (path == "-") {
    w.path_ = "(standard output)";
    w.file_ = stdout;
    return w;
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail(path, "is a directory");
    if (!S_ISREG(st.st_mode)) {
      // A FIFO or device: write straight into it; a rename would replace it with a file.
      w.file_ = std::fopen(path.c_str(), "wb");
      if (!w.file_) return fail(path, "cannot open for writing: " + systemError());
      w.ownsFile_ = true;
      return w;
    }
  }
  const std::filesystem::path target(path);
  const std::filesystem::path dir =
      target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  std::string temp = (dir / ("." + target.filename().string() + ".povcodec-XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) return fail(path, "cannot create a file in " + dir.string() + ": " + systemError());
  ::fchmod(fd, 0666 & ~currentUmask());  // mkstemp makes 0600; give OUT the usual mode
  w.tempPath_ = temp;
  w.file_ = ::fdopen(fd, "wb");
  if (!w.file_) {
    ::close(fd);
    ::unlink(temp.c_str());
    return fail(path, "cannot open for writing: " + systemError());
  }
  w.ownsFile_ = true;
  return w;
}

Result<void> MapWriter::put(const void* data, uint64_t n) {
  if (std::fwrite(data, 1, n, file_) != n) {
    const std::string why = systemError();
    discard();
    return fail(path_, "cannot write: " + why);
  }
  bodyCrc_ = crc32Update(bodyCrc_, data, n);
  return {};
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
  // Errors of buffered writes (a full disk) surface here, not in fwrite.
  if (std::fflush(file_) != 0 || (!tempPath_.empty() && ::fsync(::fileno(file_)) != 0)) {
    const std::string why = systemError();
    discard();
    return fail(path_, "cannot write: " + why);
  }
  if (ownsFile_) {
    const int rc = std::fclose(file_);
    file_ = nullptr;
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
  finished_ = true;
  return {};
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace povcodec
