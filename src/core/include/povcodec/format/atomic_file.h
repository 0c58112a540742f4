// An output file that appears whole or not at all: what MapWriter and the exact-direction writer
// (exact_file.h) both write through. A regular (or not yet existing) OUT is written to a
// temporary file in OUT's own folder, synced and renamed over OUT; on any failure the temporary
// file is removed and OUT is untouched. A device, FIFO or "-" (standard output) is written
// directly, since renaming over it would replace it.
//
// Writeback of the temporary file is started every few MiB (sync_file_range), so the disk works
// while the rest is still being produced and the final fsync only waits for the last stretch.
//
// Durability::none (convert --no-sync) keeps the temporary file and the rename, so OUT still
// appears whole or not at all to every other process, but does not wait for the disk: a crash
// of the operating system soon after can leave OUT empty or partly written (the kernel writes
// it later), as with cp. The same trade and wording as PostgreSQL's pg_dump --no-sync.
#pragma once

#include <cstdint>
#include <string>

#include "povcodec/error.h"

namespace povcodec {

enum class Durability {
  sync,  // OUT is on the disk when commit() returns (fsync before the rename, then its folder)
  none,  // no fsync: OUT is whole for other processes, on the disk when the kernel gets to it
};

class AtomicFile {
 public:
  static Result<AtomicFile> create(const std::string& path,
                                   Durability durability = Durability::sync);

  AtomicFile(AtomicFile&&) noexcept;
  AtomicFile& operator=(AtomicFile&&) noexcept;
  ~AtomicFile();  // discards the output unless commit() succeeded

  // write(2) straight from `data`; a failure discards the output.
  Result<void> write(const void* data, uint64_t n);
  // Syncs (unless Durability::none), closes and puts the file in place.
  Result<void> commit();
  // Removes the temporary file; OUT stays as it was. Idempotent.
  void discard();

  // OUT as given ("(standard output)" for "-").
  const std::string& path() const { return path_; }

 private:
  AtomicFile() = default;
  void startWriteback(bool all);

  std::string path_;
  std::string tempPath_;  // empty when writing directly
  int fd_ = -1;
  bool ownsFd_ = false;
  uint64_t written_ = 0;        // bytes handed to the kernel
  uint64_t writebackFrom_ = 0;  // start of the range whose writeback is not yet started
  Durability durability_ = Durability::sync;
  bool done_ = false;  // committed or discarded
};

}  // namespace povcodec
