// The C interface's photon files (the last block of c_api.h): output through OutputFile, the
// rules of every file povcodec writes, and a map read once into memory, then checked and
// loaded from that copy. No exception crosses the interface.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "c_api_message.h"
#include "povcodec/c_api.h"
#include "povcodec/c_api_exact.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/format/kd_tree_check.h"
#include "povcodec/format/map_reader.h"
#include "povcodec/io/output_file.h"

struct povcodec_output {
  povcodec::OutputFile file;
};

namespace {

using povcodec::capi::copyMessage;
using povcodec::capi::guarded;

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

// Bytes read into malloc'ed memory (handed to the caller as povcodec_map_bytes::data), grown
// by doubling: one copy of the map in memory, not two.
struct Bytes {
  unsigned char* data = nullptr;
  size_t size = 0, capacity = 0;
  Bytes() = default;
  Bytes(const Bytes&) = delete;
  Bytes& operator=(const Bytes&) = delete;
  ~Bytes() { std::free(data); }
  bool reserve(size_t n) {
    if (n <= capacity) return true;
    auto* p = static_cast<unsigned char*>(std::realloc(data, n));
    if (p == nullptr) return false;
    data = p;
    capacity = n;
    // A first touch of a 4 KiB page costs 10 to 14 us on the VMs this is measured on
    // (working_memory.h): a large buffer asks for huge pages, advice only. (malloc'ed, not
    // WorkingMemory, so that the caller frees it with povcodec_free.)
    if (n >= (size_t{1} << 21)) {
      const uintptr_t first = (reinterpret_cast<uintptr_t>(p) + 4095) & ~uintptr_t{4095};
      const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + n) & ~uintptr_t{4095};
      if (end > first) (void)::madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);
    }
    return true;
  }
  unsigned char* release() { return std::exchange(data, nullptr); }
};

// The bytes a map can hold at most, from the counts read so far, over both byte orders: its two
// sections and a trailer. Beyond that a stream that is not a regular file (a pipe, /dev/zero)
// is not read further; the reader then reports the extra bytes.
constexpr size_t kUnknown = SIZE_MAX;
size_t mapBound(const Bytes& d) {
  size_t best = 0;
  for (int big = 0; big < 2; ++big) {
    auto count = [&](size_t at, uint64_t* n) {
      if (d.size < at + 4) return false;
      uint32_t v = 0;
      for (int i = 0; i < 4; ++i) v |= uint32_t{d.data[at + (big ? 3 - i : i)]} << (8 * i);
      *n = v > 0x7fffffffu ? 0 : v;  // POV-Ray's counts are ints: a negative one is an error
      return true;
    };
    uint64_t surface = 0, media = 0;
    if (!count(0, &surface)) return kUnknown;
    const uint64_t mediaAt = 4 + povcodec::kRecordBytes * surface;
    if (!count(mediaAt, &media)) return kUnknown;
    best = std::max<size_t>(best,
                            mediaAt + 4 + povcodec::kRecordBytes * media + povcodec::kTrailerBytes);
  }
  return best;
}

// Reads path whole, through one descriptor. O_NONBLOCK so that neither open(2) nor read(2)
// blocks on a FIFO or a pipe: poll(2) waits instead, 100 ms at a time, asking keep_waiting
// between waits.
// Returns 0, -1 (message set) or -2 (keep_waiting gave up).
int readOnce(const char* path, int (*keepWaiting)(void*), void* context, Bytes& data,
             std::string& message) {
  const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    message = std::string(path) + ": cannot open: " + std::strerror(errno);
    return -1;
  }
  auto failed = [&](std::string why) {
    ::close(fd);
    message = std::string(path) + ": " + why;
    return -1;
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0) return failed(std::string("cannot read: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return failed("is a directory, not a photon map");
  const bool regular = S_ISREG(st.st_mode);
  constexpr size_t kStep = size_t{1} << 16;
  if (!data.reserve(regular ? static_cast<size_t>(st.st_size) + 1 : kStep))
    return failed("out of memory");
  for (;;) {
    size_t want = kStep;
    if (!regular) {
      const size_t bound = mapBound(data);
      if (bound != kUnknown) {
        if (data.size > bound) break;  // one byte more than a map holds: the reader says so
        want = std::min(want, bound + 1 - data.size);
      }
      // A FIFO without a writer yet reads as the end (0) but polls as nothing: only a read
      // after poll says there is data or a hang-up can end the stream.
      struct pollfd p = {fd, POLLIN, 0};
      const int n = ::poll(&p, 1, 100);
      if (n < 0 && errno != EINTR)
        return failed(std::string("cannot wait for data: ") + std::strerror(errno));
      if (n <= 0) {
        if (keepWaiting != nullptr && keepWaiting(context) == 0) {
          ::close(fd);
          return -2;
        }
        continue;
      }
    }
    if (data.capacity - data.size < want &&
        !data.reserve(std::max(2 * data.capacity, data.size + want)))
      return failed("out of memory");
    const ssize_t k = ::read(fd, data.data + data.size, want);
    if (k > 0) {
      data.size += static_cast<size_t>(k);
      continue;
    }
    if (k == 0) break;
    if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
    return failed(std::string("cannot read: ") + std::strerror(errno));
  }
  ::close(fd);
  return 0;
}

// A stream over bytes in memory, for the map reader (which reads a stream or a path).
std::unique_ptr<std::FILE, FileCloser> memoryStream(const unsigned char* data, size_t size) {
  static unsigned char empty[1];
  // fmemopen needs a buffer; an empty map is read as zero bytes of one.
  std::FILE* f = ::fmemopen(size ? const_cast<unsigned char*>(data) : empty, size ? size : 1, "rb");
  if (f != nullptr && size == 0) std::fseek(f, 1, SEEK_SET);
  return std::unique_ptr<std::FILE, FileCloser>(f);
}

// Every check `povcodec info` makes that a renderer depends on: the kd-tree as POV-Ray builds
// it (its info bytes index three-element arrays in the gather) and finite locations.
struct SectionCheck {
  std::optional<povcodec::KdTreeCheck> tree;
  uint64_t nonFinite = 0;
};

std::string sectionProblem(const char* name, const SectionCheck& c) {
  if (c.nonFinite > 0)
    return std::to_string(c.nonFinite) + " " + name + " photons with a NaN or infinite location";
  if (!c.tree) return {};
  const povcodec::KdTreeReport& k = const_cast<povcodec::KdTreeCheck&>(*c.tree).finish();
  if (k.ok()) return {};
  return std::string(name) + " kd-tree not as POV-Ray builds it: " + std::to_string(k.infoAbove2) +
         " bad info bytes (not 0, 1 or 2), " + std::to_string(k.leafNonZero) +
         " non-zero leaves, " + std::to_string(k.axisMismatches) + " axis mismatches";
}

int checkBytes(const unsigned char* data, size_t size, const char* name, povcodec_map_facts* facts,
               std::string& message) {
  auto stream = memoryStream(data, size);
  if (!stream) {
    message = std::string(name) + ": out of memory";
    return -1;
  }
  auto reader = povcodec::MapReader::open(stream.get(), name, uint64_t{size});
  if (!reader) {
    message = reader.error().describe();
    return -1;
  }
  const povcodec::MapLayout& layout = reader->layout();
  SectionCheck sections[2];
  uint64_t records[2] = {0, 0};
  std::vector<povcodec::PhotonRecord> buffer(4096);
  for (;;) {
    auto chunk = reader->next(buffer);
    if (!chunk) {
      message = chunk.error().describe();
      return -1;
    }
    if (chunk->count == 0) break;
    const int s = chunk->section == povcodec::Section::surface ? 0 : 1;
    if (!sections[s].tree)
      sections[s].tree.emplace(s == 0 ? layout.surfaceCount : layout.mediaCount.value_or(0));
    const std::span<const povcodec::PhotonRecord> got(buffer.data(), chunk->count);
    sections[s].tree->addMany(got, layout.endian);
    for (const povcodec::PhotonRecord& r : got) {
      float loc[3];
      povcodec::photonLocation(r, layout.endian, loc);
      sections[s].nonFinite +=
          !(std::isfinite(loc[0]) && std::isfinite(loc[1]) && std::isfinite(loc[2]));
    }
    records[s] += chunk->count;
  }
  for (int s = 0; s < 2; ++s) {
    const std::string problem = sectionProblem(s == 0 ? "surface" : "media", sections[s]);
    if (!problem.empty()) {
      message = std::string(name) + ": " + problem;
      return -1;
    }
  }
  facts->scheme = static_cast<int>(layout.scheme);
  facts->has_trailer = layout.trailer.has_value() ? 1 : 0;
  facts->big_endian = layout.endian == povcodec::Endian::big ? 1 : 0;
  facts->surface_count = records[0];
  facts->media_count = records[1];
  return 0;
}

}  // namespace

extern "C" {

struct povcodec_output* povcodec_output_create(const char* path, const char* const* inputs,
                                               size_t input_count, char* message,
                                               size_t message_size) {
  struct povcodec_output* made = nullptr;
  guarded(path, message, message_size, [&] {
    if (path == nullptr) {
      copyMessage("povcodec_output_create: no path", message, message_size);
      return -1;
    }
    // A write past `ulimit -f` then fails with EFBIG and is reported, instead of killing the
    // renderer with SIGXFSZ (as povcodec's own outputs do: installOutputCleanup).
    ::signal(SIGXFSZ, SIG_IGN);
    povcodec::OutputRules rules;
    for (size_t i = 0; i < input_count; ++i)
      if (inputs != nullptr && inputs[i] != nullptr) rules.inputs.emplace_back(inputs[i]);
    auto file = povcodec::OutputFile::create(path, rules);
    if (!file) {
      copyMessage(file.error().describe(), message, message_size);
      return -1;
    }
    made = new povcodec_output{std::move(*file)};
    return 0;
  });
  return made;
}

int povcodec_output_write(struct povcodec_output* out, const void* data, size_t size, char* message,
                          size_t message_size) {
  if (out == nullptr) {
    copyMessage("povcodec_output_write: no output", message, message_size);
    return -1;
  }
  return guarded(out->file.name().c_str(), message, message_size, [&] {
    auto ok = out->file.writeAll(data, size);
    if (!ok) {
      copyMessage(ok.error().describe(), message, message_size);
      return -1;
    }
    return 0;
  });
}

int povcodec_output_commit(struct povcodec_output* out, char* message, size_t message_size) {
  if (out == nullptr) {
    copyMessage("povcodec_output_commit: no output", message, message_size);
    return -1;
  }
  std::unique_ptr<povcodec_output> owned(out);
  return guarded(out->file.name().c_str(), message, message_size, [&] {
    auto ok = out->file.commit();
    if (!ok) {
      copyMessage(ok.error().describe(), message, message_size);
      return -1;
    }
    return 0;
  });
}

void povcodec_output_discard(struct povcodec_output* out) {
  delete out;  // ~OutputFile removes the temporary file
}

int povcodec_same_output(const char* a, const char* b) {
  if (a == nullptr || b == nullptr) return 0;
  try {
    if (std::strcmp(a, b) == 0) return 1;
    struct stat sa {
    }, sb{};
    if (::stat(a, &sa) == 0 && ::stat(b, &sb) == 0)
      return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino ? 1 : 0;
    // At least one is not there yet: the same name in the same folder (by device and inode).
    const std::filesystem::path pa = std::filesystem::absolute(a),
                                pb = std::filesystem::absolute(b);
    if (pa.filename() != pb.filename()) return 0;
    struct stat da {
    }, db{};
    if (::stat(pa.parent_path().c_str(), &da) != 0 || ::stat(pb.parent_path().c_str(), &db) != 0)
      return 0;
    return da.st_dev == db.st_dev && da.st_ino == db.st_ino ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

int povcodec_read_map(const char* path, int (*keep_waiting)(void* context), void* context,
                      struct povcodec_map_bytes* map, char* message, size_t message_size) {
  if (map != nullptr) *map = povcodec_map_bytes{};
  return guarded(path, message, message_size, [&] {
    if (path == nullptr || map == nullptr) {
      copyMessage("povcodec_read_map: no path or no map to fill", message, message_size);
      return -1;
    }
    Bytes data;
    std::string problem;
    const int rc = readOnce(path, keep_waiting, context, data, problem);
    if (rc == 0 && checkBytes(data.data, data.size, path, &map->facts, problem) == 0) {
      map->size = data.size;
      map->data = data.release();
      return 0;
    }
    if (rc == -2) return -2;
    copyMessage(problem, message, message_size);
    return -1;
  });
}

int povcodec_read_exact_for(const char* exact_path, const struct povcodec_map_bytes* map,
                            const char* map_name, double** xyz, uint64_t* surface_count,
                            uint64_t* media_count, char* message, size_t message_size) {
  if (xyz != nullptr) *xyz = nullptr;
  return guarded(exact_path, message, message_size, [&] {
    if (exact_path == nullptr || map == nullptr || map_name == nullptr || xyz == nullptr ||
        surface_count == nullptr || media_count == nullptr) {
      copyMessage("povcodec_read_exact_for: a NULL argument", message, message_size);
      return -1;
    }
    auto fail = [&](const povcodec::Error& e) {
      copyMessage(e.describe(), message, message_size);
      return -1;
    };
    auto exact = povcodec::readExactFile(exact_path);
    if (!exact) return fail(exact.error());
    auto stream = memoryStream(map->data, map->size);
    if (!stream) return fail(povcodec::Error{map_name, std::nullopt, "out of memory"});
    auto reader = povcodec::MapReader::open(stream.get(), map_name, uint64_t{map->size});
    if (!reader) return fail(reader.error());
    povcodec::ExactMatch match(*exact, map_name);
    if (auto started = match.start(reader->layout()); !started) return fail(started.error());
    std::vector<povcodec::PhotonRecord> buffer(4096);
    for (;;) {
      auto chunk = reader->next(buffer);
      if (!chunk) return fail(chunk.error());
      if (chunk->count == 0) break;
      auto directions = match.next(*chunk, std::span<const povcodec::PhotonRecord>(buffer));
      if (!directions) return fail(directions.error());
    }
    if (auto finished = match.finish(); !finished) return fail(finished.error());
    const size_t n = exact->directions.size();
    auto* out = static_cast<double*>(std::malloc(3 * std::max<size_t>(n, 1) * sizeof(double)));
    if (out == nullptr) return fail(povcodec::Error{exact_path, std::nullopt, "out of memory"});
    for (size_t i = 0; i < n; ++i) {
      out[3 * i] = exact->directions[i].x;
      out[3 * i + 1] = exact->directions[i].y;
      out[3 * i + 2] = exact->directions[i].z;
    }
    *xyz = out;
    *surface_count = exact->surfaceCount;
    *media_count = exact->mediaCount;
    return 0;
  });
}

}  // extern "C"
