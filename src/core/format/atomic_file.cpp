#include "povcodec/format/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

namespace povcodec {

namespace {

std::string systemError() {
  return std::strerror(errno);
}

// Writeback of the temporary file is started each time this much has been written since the
// last start: large enough for big sequential requests, small enough that the disk starts
// early and the final fsync has at most this much (plus what is still in flight) left.
constexpr uint64_t kWritebackStep = 8u << 20;

mode_t currentUmask() {
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}

// The rename is an entry in OUT's folder: until the folder reaches the disk a crash can undo it
// (OUT whole but old, or absent) although the data is durable. Best effort: OUT is already in
// place and whole, and some file systems refuse fsync on a folder (EINVAL), so a failure here is
// not an error of the output.
void syncDirectoryOf(const std::string& file) {
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  const int dfd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  (void)::fsync(dfd);
  ::close(dfd);
}

}  // namespace

AtomicFile::AtomicFile(AtomicFile&& o) noexcept {
  *this = std::move(o);
}

AtomicFile& AtomicFile::operator=(AtomicFile&& o) noexcept {
  if (this != &o) {
    discard();
    path_ = std::move(o.path_);
    tempPath_ = std::move(o.tempPath_);
    fd_ = std::exchange(o.fd_, -1);
    ownsFd_ = std::exchange(o.ownsFd_, false);
    written_ = o.written_;
    writebackFrom_ = o.writebackFrom_;
    durability_ = o.durability_;
    done_ = std::exchange(o.done_, true);
  }
  return *this;
}

AtomicFile::~AtomicFile() {
  discard();
}

void AtomicFile::discard() {
  if (done_) return;
  done_ = true;
  if (fd_ >= 0 && ownsFd_) ::close(fd_);
  fd_ = -1;
  if (!tempPath_.empty()) ::unlink(tempPath_.c_str());
}

Result<AtomicFile> AtomicFile::create(const std::string& path, Durability durability) {
  AtomicFile f;
  f.path_ = path;
  f.durability_ = durability;
  if (path == "-") {
    f.path_ = "(standard output)";
    f.fd_ = STDOUT_FILENO;
    return f;
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail(path, "is a directory");
    if (!S_ISREG(st.st_mode)) {
      // A FIFO or device: write straight into it; a rename would replace it with a file.
      f.fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
      if (f.fd_ < 0) return fail(path, "cannot open for writing: " + systemError());
      f.ownsFd_ = true;
      return f;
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
  f.tempPath_ = temp;
  f.fd_ = fd;
  f.ownsFd_ = true;
  return f;
}

Result<void> AtomicFile::write(const void* data, uint64_t n) {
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

void AtomicFile::startWriteback(bool all) {
  // Only the temporary file: the data has to reach the disk before the rename anyway, and
  // starting now overlaps the disk with the producer. Whole pages only, except at the end.
  // SYNC_FILE_RANGE_WRITE starts I/O without waiting for it; its errors are not checked
  // because fsync in commit() reports any that matter (a failure here changes nothing).
  if (tempPath_.empty() || durability_ == Durability::none) return;
  const uint64_t end = all ? written_ : written_ & ~uint64_t{4095};
  if (end <= writebackFrom_) return;
  ::sync_file_range(fd_, static_cast<off_t>(writebackFrom_),
                    static_cast<off_t>(end - writebackFrom_), SYNC_FILE_RANGE_WRITE);
  writebackFrom_ = end;
}

Result<void> AtomicFile::commit() {
  if (done_) return fail(path_, "internal error: output committed twice or after a failure");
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
  done_ = true;
  return {};
}

}  // namespace povcodec
