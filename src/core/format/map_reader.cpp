#include "povcodec/format/map_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <limits>
#include <optional>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "povcodec/format/crc32.h"
#include "povcodec/io/working_memory.h"

namespace povcodec {

namespace {

// glibc's fread reads a large request straight into the caller's buffer in whole multiples of
// the stream's buffer size and copies only the rest through that buffer. Callers read records
// in chunks of 2^k records, 20 * 2^k bytes, a multiple of 64 KiB from k = 14: with this size
// they bypass the copy (a 1 MiB buffer sent most bytes through an extra memmove, 5-7% of
// convert's CPU time on a 200 MB map).
constexpr size_t kStdioBuffer = 1 << 16;
constexpr Endian kNative =
    std::endian::native == std::endian::little ? Endian::little : Endian::big;

uint32_t swap32(uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

int32_t decodeCount(const uint8_t raw[4], Endian e) {
  uint32_t v;
  std::memcpy(&v, raw, 4);
  if (e != kNative) v = swap32(v);
  return static_cast<int32_t>(v);
}

std::string systemError() {
  return std::strerror(errno);
}

// On a stream the byte order cannot be recognised from the file size: when a count read the
// other way round would be smaller, say so (a big-endian map otherwise reads as a huge count).
std::string streamEndianHint(uint32_t raw, bool seekable, const ReadOptions& o) {
  if (seekable || o.endian || swap32(raw) >= raw) return "";
  const Endian other = kNative == Endian::little ? Endian::big : Endian::little;
  return "; if this map is " + std::string(endianName(other)) + "-endian, pass --endian " +
         std::string(endianName(other)) + " (a stream's byte order cannot be detected)";
}

struct Plan {
  uint64_t surface = 0, media = 0;
  std::optional<Trailer> trailer;
};

// Reads `n` bytes at `offset` of a seekable file.
bool readAt(std::FILE* f, uint64_t offset, void* dst, size_t n) {
  return ::fseeko(f, static_cast<off_t>(offset), SEEK_SET) == 0 && std::fread(dst, 1, n, f) == n;
}

// Works out the sections of a regular file of `size` bytes read in byte order `e`, with the
// first fault found as the error.
Result<Plan> planFile(std::FILE* f, const std::string& path, uint64_t size, Endian e) {
  uint8_t raw[4];
  if (size == 0) return failAt(path, 0, "empty file: no surface photon count");
  if (size < kCountBytes)
    return failAt(path, 0,
                  "file is " + std::to_string(size) + " bytes: truncated surface photon count");
  if (!readAt(f, 0, raw, 4)) return failAt(path, 0, "cannot read: " + systemError());
  const int32_t s = decodeCount(raw, e);
  if (s < 0) return failAt(path, 0, "negative surface photon count " + std::to_string(s));
  const uint64_t mediaAt = kCountBytes + kRecordBytes * static_cast<uint64_t>(s);
  if (mediaAt > size)
    return failAt(path, 0,
                  "surface photon count " + std::to_string(s) + " needs " +
                      std::to_string(mediaAt) + " bytes but the file has " + std::to_string(size) +
                      " (truncated record, or a wrong count)");
  if (mediaAt + kCountBytes > size)
    return failAt(path, mediaAt,
                  "truncated media photon count (file ends after the surface section)");
  if (!readAt(f, mediaAt, raw, 4)) return failAt(path, mediaAt, "cannot read: " + systemError());
  const int32_t m = decodeCount(raw, e);
  if (m < 0) return failAt(path, mediaAt, "negative media photon count " + std::to_string(m));
  const uint64_t bodyEnd = mediaAt + kCountBytes + kRecordBytes * static_cast<uint64_t>(m);
  if (bodyEnd > size)
    return failAt(path, mediaAt,
                  "media photon count " + std::to_string(m) + " needs the file to be at least " +
                      std::to_string(bodyEnd) + " bytes but it has " + std::to_string(size) +
                      " (truncated record, or a wrong count)");
  Plan plan{static_cast<uint64_t>(s), static_cast<uint64_t>(m), std::nullopt};
  const uint64_t rest = size - bodyEnd;
  if (rest == 0) return plan;
  uint8_t t[kTrailerBytes] = {};
  const size_t got = static_cast<size_t>(std::min<uint64_t>(rest, kTrailerBytes));
  if (!readAt(f, bodyEnd, t, got)) return failAt(path, bodyEnd, "cannot read: " + systemError());
  POVCODEC_ASSIGN_OR_RETURN(auto trailer, parseTrailer(t, rest, path, bodyEnd));
  if (trailer.endian != e)
    return failAt(path, bodyEnd + 24,
                  "trailer says the map is " + std::string(endianName(trailer.endian)) +
                      "-endian but its counts read as " + std::string(endianName(e)) + "-endian");
  plan.trailer = trailer;
  return plan;
}

}  // namespace

MapReader::MapReader(MapReader&& o) noexcept {
  *this = std::move(o);
}

MapReader& MapReader::operator=(MapReader&& o) noexcept {
  if (this != &o) {
    if (ownsFile_ && file_) std::fclose(file_);
    path_ = std::move(o.path_);
    options_ = o.options_;
    layout_ = o.layout_;
    file_ = std::exchange(o.file_, nullptr);
    ownsFile_ = std::exchange(o.ownsFile_, false);
    seekable_ = o.seekable_;
    offset_ = o.offset_;
    bodyCrc_ = o.bodyCrc_;
    checkCrc_ = o.checkCrc_;
    section_ = o.section_;
    doneInSection_ = o.doneInSection_;
    finished_ = o.finished_;
    buffer_ = std::move(o.buffer_);
  }
  return *this;
}

MapReader::~MapReader() {
  if (ownsFile_ && file_) std::fclose(file_);
}

Result<MapReader> MapReader::open(const std::string& path, const ReadOptions& options) {
  if (path == "-") {
    struct stat in;
    if (::fstat(STDIN_FILENO, &in) != 0)
      return fail("(standard input)", "is closed: name the map, or redirect it with '<'");
    if (S_ISDIR(in.st_mode)) return fail("(standard input)", "is a directory, not a photon map");
    return open(stdin, "(standard input)", std::nullopt, options);
  }
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return fail(path, "cannot open: " + systemError());
  if (S_ISDIR(st.st_mode)) return fail(path, "is a directory, not a photon map");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return fail(path, "cannot open: " + systemError());
  std::unique_ptr<char[]> buffer(new char[kStdioBuffer]);
  std::setvbuf(f, buffer.get(), _IOFBF, kStdioBuffer);
  std::optional<uint64_t> size;
  if (S_ISREG(st.st_mode)) {
    size = static_cast<uint64_t>(st.st_size);
    // One front-to-back pass: a larger readahead when the map is not already cached. Advice
    // only; a failure changes nothing.
    ::posix_fadvise(::fileno(f), 0, 0, POSIX_FADV_SEQUENTIAL);
  }
  auto r = open(f, path, size, options);
  if (!r) {
    std::fclose(f);
    return r;
  }
  r->ownsFile_ = true;
  r->buffer_ = std::move(buffer);
  return r;
}

Result<MapReader> MapReader::open(std::FILE* stream, const std::string& name,
                                  std::optional<uint64_t> size, const ReadOptions& options) {
  MapReader r;
  const std::string& path = name;
  r.path_ = name;
  r.options_ = options;
  r.file_ = stream;
  r.seekable_ = size.has_value();
  r.layout_.fileSize = size;

  if (r.seekable_) {
    const uint64_t size = *r.layout_.fileSize;
    Result<Plan> plan = fail(path, "unreachable");
    if (options.endian) {
      r.layout_.endian = *options.endian;
      plan = planFile(r.file_, path, size, *options.endian);
    } else {
      // POV-Ray writes native order; a map from a machine of the other order is recognised by
      // its counts fitting the file size only when byte-swapped.
      const Endian other = kNative == Endian::little ? Endian::big : Endian::little;
      r.layout_.endian = kNative;
      plan = planFile(r.file_, path, size, kNative);
      if (!plan) {
        auto swapped = planFile(r.file_, path, size, other);
        if (swapped) {
          plan = swapped;
          r.layout_.endian = other;
        }
      }
    }
    if (!plan) return povcodec::unexpected(plan.error());
    r.layout_.surfaceCount = plan->surface;
    r.layout_.mediaCount = plan->media;
    r.layout_.trailer = plan->trailer;
    if (::fseeko(r.file_, 0, SEEK_SET) != 0) return fail(path, "cannot seek: " + systemError());
  } else {
    r.layout_.endian = options.endian.value_or(kNative);
  }
  // A seekable map without a trailer has no CRC to check: skip computing one.
  r.checkCrc_ = !r.seekable_ || r.layout_.trailer.has_value();
  if (r.layout_.trailer) {
    r.layout_.scheme = r.layout_.trailer->scheme;
    r.layout_.schemeFromTrailer = true;
  }
  if (options.scheme) {
    r.layout_.scheme = *options.scheme;
    r.layout_.schemeFromTrailer = false;
  }

  POVCODEC_ASSIGN_OR_RETURN(auto count, r.readCount(Section::surface));
  r.layout_.surfaceCount = count;
  return r;
}

Result<void> MapReader::readExact(void* dst, uint64_t n, const char* what) {
  const size_t got = std::fread(dst, 1, n, file_);
  if (got != n) {
    if (std::ferror(file_)) return failAt(path_, offset_ + got, "cannot read: " + systemError());
    return failAt(path_, offset_ + got, std::string("file ends inside ") + what);
  }
  if (checkCrc_) bodyCrc_ = crc32Update(bodyCrc_, dst, n);
  offset_ += n;
  return {};
}

Result<uint64_t> MapReader::readCount(Section s) {
  uint8_t raw[4];
  const uint64_t at = offset_;
  if (offset_ == 0 && !seekable_) {
    // Empty input is its own fault, not a truncated count.
    const int c = std::fgetc(file_);
    if (c == EOF) return failAt(path_, 0, "empty input: no surface photon count");
    std::ungetc(c, file_);
  }
  POVCODEC_RETURN_IF_ERROR(readExact(
      raw, 4, s == Section::surface ? "the surface photon count" : "the media photon count"));
  const int32_t v = decodeCount(raw, layout_.endian);
  if (v < 0)
    return failAt(path_, at,
                  "negative " + std::string(sectionName(s)) + " photon count " + std::to_string(v) +
                      streamEndianHint(static_cast<uint32_t>(v), seekable_, options_));
  return static_cast<uint64_t>(v);
}

Result<Chunk> MapReader::next(std::span<PhotonRecord> out) {
  if (finished_) return Chunk{Section::media, 0, 0};
  if (section_ == Section::surface && doneInSection_ == layout_.surfaceCount) {
    POVCODEC_ASSIGN_OR_RETURN(layout_.mediaCount, readCount(Section::media));
    section_ = Section::media;
    doneInSection_ = 0;
  }
  const uint64_t total = section_ == Section::surface ? layout_.surfaceCount : *layout_.mediaCount;
  if (section_ == Section::media && doneInSection_ == total) {
    POVCODEC_RETURN_IF_ERROR(finish());
    return Chunk{Section::media, doneInSection_, 0};
  }
  const size_t n = static_cast<size_t>(std::min<uint64_t>(out.size(), total - doneInSection_));
  const size_t got = std::fread(out.data(), kRecordBytes, n, file_);
  if (got != n) {
    if (std::ferror(file_)) return failAt(path_, offset_, "cannot read: " + systemError());
    const uint64_t at = offset_ + got * kRecordBytes;
    return failAt(path_, at,
                  "file ends inside " + std::string(sectionName(section_)) + " photon " +
                      std::to_string(doneInSection_ + got) + " of " + std::to_string(total) +
                      " (truncated record)" +
                      streamEndianHint(static_cast<uint32_t>(total), seekable_, options_));
  }
  if (checkCrc_) bodyCrc_ = crc32Update(bodyCrc_, out.data(), n * kRecordBytes);
  offset_ += n * kRecordBytes;
  Chunk c{section_, doneInSection_, n};
  doneInSection_ += n;
  return c;
}

bool MapReader::readsInParallel(int workers) const {
  // Below this many records, starting threads costs more than it saves.
  constexpr uint64_t kParallelFrom = 1 << 20;
  const uint64_t total = layout_.surfaceCount + layout_.mediaCount.value_or(0);
  return seekable_ && workers >= 2 && total >= kParallelFrom && offset_ == kCountBytes &&
         doneInSection_ == 0 && !finished_;
}

namespace {

// Part k of a parallel read: records [from, to) of both sections in file order, and the bytes it
// covers: its records, and the media count when the media section starts inside it (or, with
// no media photon, right after the last part). Their CRCs chain in file order (crc32Combine).
struct ReadPart {
  uint64_t from = 0, to = 0;
  uint32_t crc = 0;
  uint64_t bytes = 0;
  std::optional<Error> error;
};

// What every part's reader shares.
struct PartRead {
  int fd = -1;
  const std::string& path;
  bool checkCrc = false;
  uint64_t surface = 0, media = 0;
  size_t chunkRecords = 0;
  const MapReader::Visit& visit;
};

// Reads n bytes at `at` whole (pread may return less), into the part's CRC; on a fault, sets
// the part's error and returns false.
bool preadWhole(const PartRead& r, ReadPart& p, uint64_t at, void* dst, size_t n,
                const std::string& what) {
  size_t got = 0;
  while (got < n) {
    const ssize_t k =
        ::pread(r.fd, static_cast<char*>(dst) + got, n - got, static_cast<off_t>(at + got));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      std::string why = k < 0 ? "cannot read: " + systemError() : "file ends inside ";
      if (k == 0) why.append(what).append(" (the file shrank while it was read)");
      p.error = Error{r.path, at + got, std::move(why)};
      return false;
    }
    got += static_cast<size_t>(k);
  }
  if (r.checkCrc) p.crc = crc32Update(p.crc, dst, n);
  p.bytes += n;
  return true;
}

// Worker k's run: its records chunk by chunk to visit, the media count where it lies in them.
void readPart(const PartRead& r, int k, bool last, ReadPart& p) {
  const uint64_t s = r.surface, total = r.surface + r.media;
  const uint64_t mediaCountAt = kCountBytes + kRecordBytes * s;
  uint8_t count[4];
  WorkingArray<PhotonRecord> buffer(r.chunkRecords);  // io/working_memory.h: huge pages
  for (uint64_t i = p.from; i < p.to;) {
    if (i == s && !preadWhole(r, p, mediaCountAt, count, 4, "the media photon count")) return;
    const bool surface = i < s;
    const size_t n =
        static_cast<size_t>(std::min<uint64_t>(r.chunkRecords, (surface ? s : p.to) - i));
    const size_t take = static_cast<size_t>(std::min<uint64_t>(n, p.to - i));
    // Surface record i is at 4 + 20 i; media record j = i - s at 4 + 20 s + 4 + 20 j.
    const uint64_t at = (surface ? kCountBytes : 2 * kCountBytes) + kRecordBytes * i;
    const Section section = surface ? Section::surface : Section::media;
    const uint64_t first = surface ? i : i - s;
    if (!preadWhole(r, p, at, buffer.data(), take * kRecordBytes,
                    std::string(sectionName(section)) + " photon " + std::to_string(first) +
                        " of " + std::to_string(surface ? s : r.media)))
      return;
    r.visit(k, Chunk{section, first, take}, buffer.span().first(take));
    i += take;
  }
  if (r.media == 0 && p.to == total && last)
    (void)preadWhole(r, p, mediaCountAt, count, 4, "the media photon count");
}

// Runs work(k) for every worker k, 0 on this thread.
template <class Work>
void runWorkers(int workers, const Work& work) {
  std::vector<std::thread> threads;
  for (int k = 1; k < workers; ++k) {
    try {
      threads.emplace_back(work, k);
    } catch (const std::system_error&) {
      work(k);  // no thread to be had (`ulimit -u`): the same work here, in turn
    }
  }
  work(0);
  for (std::thread& t : threads) t.join();
}

}  // namespace

Result<void> MapReader::readInOrder(size_t chunkRecords, const Visit& visit) {
  WorkingArray<PhotonRecord> buffer(chunkRecords);  // io/working_memory.h: huge pages
  for (;;) {
    POVCODEC_ASSIGN_OR_RETURN(const Chunk c, next(buffer.span()));
    if (c.count == 0) return {};
    visit(0, c, buffer.span().first(c.count));
  }
}

Result<void> MapReader::readAll(int workers, size_t chunkRecords, const Visit& visit,
                                uint64_t splitAt) {
  if (!readsInParallel(workers)) return readInOrder(chunkRecords, visit);
  const uint64_t s = layout_.surfaceCount, m = *layout_.mediaCount, total = s + m;
  std::vector<ReadPart> parts(static_cast<size_t>(workers));
  for (size_t k = 0; k < parts.size(); ++k) {
    parts[k].from = total * k / parts.size();
    parts[k].to = total * (k + 1) / parts.size();
  }
  if (parts.size() == 2 && splitAt > 0 && splitAt < total) parts[0].to = parts[1].from = splitAt;
  const PartRead read{::fileno(file_), path_, checkCrc_, s, m, chunkRecords, visit};
  runWorkers(workers,
             [&](int k) { readPart(read, k, k + 1 == workers, parts[static_cast<size_t>(k)]); });
  for (const ReadPart& p : parts) {
    if (p.error) return povcodec::unexpected(*p.error);
    bodyCrc_ = crc32Combine(bodyCrc_, p.crc, p.bytes);
    offset_ += p.bytes;
  }
  section_ = Section::media;
  doneInSection_ = m;
  return finish();
}

Result<void> MapReader::finish() {
  finished_ = true;
  const uint64_t bodyEnd = offset_;
  if (!seekable_) {
    // What follows the media section: nothing, or a trailer. Read at most one byte more than a
    // trailer so that longer junk is recognised without reading it all.
    uint8_t t[kTrailerBytes + 1];
    const size_t got = std::fread(t, 1, sizeof t, file_);
    if (std::ferror(file_)) return failAt(path_, bodyEnd, "cannot read: " + systemError());
    if (got > kTrailerBytes) {
      // Longer than a trailer: count what follows (up to a bound: a stream may not end).
      constexpr uint64_t kCountUpTo = 1 << 20;
      uint64_t extra = got;
      uint8_t sink[4096];
      while (extra <= kCountUpTo) {
        const size_t n = std::fread(sink, 1, sizeof sink, file_);
        if (n == 0) break;
        extra += n;
      }
      if (std::ferror(file_)) return failAt(path_, bodyEnd, "cannot read: " + systemError());
      return failAt(
          path_, bodyEnd,
          (extra > kCountUpTo ? "more than " + std::to_string(kCountUpTo) : std::to_string(extra)) +
              " bytes after the media section are not a povcodec trailer");
    }
    if (got > 0) {
      POVCODEC_ASSIGN_OR_RETURN(auto trailer, parseTrailer(t, got, path_, bodyEnd));
      layout_.trailer = trailer;
      if (!options_.scheme && trailer.scheme != layout_.scheme)
        return failAt(path_, bodyEnd + 12,
                      "the trailer says this is a " + std::string(schemeName(trailer.scheme)) +
                          " map, but " + path_ + " was read as " +
                          std::string(schemeName(layout_.scheme)) +
                          " (on a stream the trailer comes last): pass --from " +
                          std::string(schemeName(trailer.scheme)));
      // Read to the end, the scheme is now known from the trailer, as for a file.
      if (!options_.scheme) layout_.schemeFromTrailer = true;
    }
  }
  if (layout_.trailer && layout_.trailer->bodyCrc != bodyCrc_)
    return failAt(path_, bodyEnd + 20,
                  "body CRC mismatch: the map was changed or damaged after povcodec wrote it");
  return {};
}

void photonLocation(const PhotonRecord& r, Endian e, float out[3]) {
  for (int i = 0; i < 3; ++i) {
    uint32_t v;
    std::memcpy(&v, &r.loc[i], 4);
    if (e != kNative) v = swap32(v);
    std::memcpy(&out[i], &v, 4);
  }
}

}  // namespace povcodec
