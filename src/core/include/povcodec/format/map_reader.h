// The one photon map reader. Streams a map in fixed-size chunks: memory does not grow with the
// map, and nothing is allocated in proportion to a count before the bytes behind it are seen.
//
// Layout and validation (docs/format.md): int32 surface count, records, int32 media count,
// records, then either nothing (a map as POV-Ray writes it) or povcodec's 32-byte trailer
// (trailer.h). Anything else after the media section is an error. Records are handed out
// exactly as stored (file byte order): a converter copies them bit for bit; photonLocation()
// reads a location in either byte order.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "povcodec/error.h"
#include "povcodec/format/photon_map.h"
#include "povcodec/format/trailer.h"

namespace povcodec {

struct ReadOptions {
  std::optional<DirectionScheme> scheme;  // --from; unset: the trailer's, or legacy without one
  std::optional<Endian> endian;           // --endian; unset: detected from the counts
};

struct MapLayout {
  Endian endian = Endian::little;
  DirectionScheme scheme = DirectionScheme::legacy;
  bool schemeFromTrailer = false;
  uint64_t surfaceCount = 0;
  std::optional<uint64_t> mediaCount;  // unknown on a pipe until the surface section is read
  std::optional<uint64_t> fileSize;    // unknown on a pipe
  std::optional<Trailer> trailer;      // known up front for regular files, at the end for pipes
};

struct Chunk {
  Section section = Section::surface;
  uint64_t first = 0;  // index of the chunk's first record within its section
  size_t count = 0;    // 0: the map is finished (and its trailer, if any, verified)
};

class MapReader {
 public:
  // "-" reads standard input (not seekable: the scheme must then come from --from, or the
  // map be legacy; a trailer found at the end that contradicts the assumption is an error).
  static Result<MapReader> open(const std::string& path, const ReadOptions& options = {});

  // Reads an already open stream named `name` in messages: seekable with a known size, or
  // (size unset) read once front to back like a pipe. The reader does not close it. For tests
  // and the fuzzer (fmemopen).
  static Result<MapReader> open(std::FILE* stream, const std::string& name,
                                std::optional<uint64_t> size, const ReadOptions& options = {});

  MapReader(MapReader&&) noexcept;
  MapReader& operator=(MapReader&&) noexcept;
  ~MapReader();

  const std::string& path() const { return path_; }
  const MapLayout& layout() const { return layout_; }

  // The next records of the map in file order, at most out.size(). Surface records come first,
  // then media; a chunk never spans both. count == 0 means the end.
  Result<Chunk> next(std::span<PhotonRecord> out);

  // Reads every record of the map (both sections) and calls visit(worker, chunk, records) for
  // each chunk of at most chunkRecords, then checks the end and the trailer's CRC as next()
  // does. From a regular file of at least 2^20 records, on `workers` threads at once: the
  // records are split into that many runs of the file, each thread reading its own run with
  // pread(2) into its own buffer and calling visit for it (each worker's chunks in file order;
  // visit runs on the workers' threads concurrently, so it must keep each worker's figures
  // apart). A page-cached map is read about twice as fast on two cores as read(2) alone on one:
  // the copy from the page cache is most of a single pass over a map (a mapping of the file
  // instead measured 3x slower than read(2) on this VM). Anything else: on this thread, in
  // order, as worker 0. Call on a fresh reader, instead of next().
  // The records are in the worker's own buffer, valid until visit returns.
  using Visit =
      std::function<void(int worker, const Chunk& chunk, std::span<const PhotonRecord> records)>;
  // With two workers, worker 1 starts at record `splitAt` in file order (0: half way).
  Result<void> readAll(int workers, size_t chunkRecords, const Visit& visit, uint64_t splitAt = 0);
  // Whether readAll(workers, ...) would read on that many threads.
  bool readsInParallel(int workers) const;

 private:
  MapReader() = default;
  Result<void> readExact(void* dst, uint64_t n, const char* what);
  Result<uint64_t> readCount(Section s);
  Result<void> finish();
  // readAll on this thread, with next().
  Result<void> readInOrder(size_t chunkRecords, const Visit& visit);

  std::string path_;
  ReadOptions options_;
  MapLayout layout_;
  std::FILE* file_ = nullptr;
  bool ownsFile_ = false;
  bool seekable_ = false;
  uint64_t offset_ = 0;   // bytes consumed so far
  uint32_t bodyCrc_ = 0;  // CRC-32 of the bytes consumed so far
  bool checkCrc_ = true;  // false when there is no trailer to check it against
  Section section_ = Section::surface;
  uint64_t doneInSection_ = 0;
  bool finished_ = false;
  std::unique_ptr<char[]> buffer_;  // stdio buffer
};

// A record's location as native floats, whatever the map's byte order.
void photonLocation(const PhotonRecord& r, Endian e, float out[3]);

}  // namespace povcodec
