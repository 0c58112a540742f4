// The one photon map writer. Output appears whole or not at all: a regular (or not yet
// existing) OUT is written to a temporary file in OUT's own folder, flushed, synced and renamed
// over OUT; on any failure the temporary file is removed and OUT is untouched. A device, FIFO or
// "-" (standard output) is written directly, since renaming over it would replace it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>

#include "povcodec/error.h"
#include "povcodec/photon_map.h"
#include "povcodec/trailer.h"

namespace povcodec {

class MapWriter {
 public:
  static Result<MapWriter> create(const std::string& path, Endian endian);

  MapWriter(MapWriter&&) noexcept;
  MapWriter& operator=(MapWriter&&) noexcept;
  ~MapWriter();  // discards the output unless finish() succeeded

  // Sections in order: surface then media; exactly `count` records must follow each.
  Result<void> beginSection(Section s, uint64_t count);
  Result<void> write(std::span<const PhotonRecord> records);
  // Appends the trailer naming `scheme`, flushes, syncs and puts the file in place.
  Result<void> finish(DirectionScheme scheme);

  const std::string& path() const { return path_; }

 private:
  MapWriter() = default;
  Result<void> put(const void* data, uint64_t n);
  void discard();

  std::string path_;
  std::string tempPath_;  // empty when writing directly
  std::FILE* file_ = nullptr;
  bool ownsFile_ = false;
  Endian endian_ = Endian::little;
  uint32_t bodyCrc_ = 0;
  int sectionsBegun_ = 0;
  uint64_t remaining_ = 0;
  bool finished_ = false;
};

// True when a and b name the same existing file (same device and inode).
bool sameFile(const std::string& a, const std::string& b);

}  // namespace povcodec
