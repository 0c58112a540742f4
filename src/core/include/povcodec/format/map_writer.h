// The one photon map writer. Output appears whole or not at all (atomic_file.h: a temporary
// file in OUT's folder, synced and renamed into place; devices, FIFOs and "-" written directly).
//
// Speed (a 10M-photon map is 200 MB): records are written with write(2) straight from the
// caller's buffer, and writeback of the temporary file is started every few MiB, so the disk
// works while the map is still being converted and the final fsync only waits for the last
// stretch instead of the whole file. Durability::none (convert --no-sync): atomic_file.h.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "povcodec/error.h"
#include "povcodec/format/atomic_file.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/format/trailer.h"

namespace povcodec {

class MapWriter {
 public:
  static Result<MapWriter> create(const std::string& path, Endian endian,
                                  Durability durability = Durability::sync);

  // Moves; destroying an unfinished writer discards the output (AtomicFile).

  // Sections in order: surface then media; exactly `count` records must follow each.
  Result<void> beginSection(Section s, uint64_t count);
  Result<void> write(std::span<const PhotonRecord> records);
  // Appends the trailer naming `scheme`, flushes, syncs (unless Durability::none) and puts
  // the file in place.
  Result<void> finish(DirectionScheme scheme);

  const std::string& path() const { return file_.path(); }

 private:
  explicit MapWriter(AtomicFile file) : file_(std::move(file)) {}
  Result<void> put(const void* data, uint64_t n);
  Result<void> flushPending();

  AtomicFile file_;
  std::string pending_;  // small writes (counts, trailer) gathered into one write(2)
  Endian endian_ = Endian::little;
  uint32_t bodyCrc_ = 0;
  int sectionsBegun_ = 0;
  uint64_t remaining_ = 0;
  bool finished_ = false;
};

// zlib's CRC-32 (crc32Update of trailer.h, same results), continued from `crc`, by Intel's
// ISA-L (carry-less multiply folding where the CPU has it). zlib 1.2.13's table code runs at
// about 4 GB/s here, a quarter of convert's CPU time on a 200 MB map.
uint32_t crc32Fast(uint32_t crc, const void* data, uint64_t size);

// True when a and b name the same existing file (same device and inode).
bool sameFile(const std::string& a, const std::string& b);

}  // namespace povcodec
