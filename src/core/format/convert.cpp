#include "povcodec/format/convert.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <optional>
#include <vector>

#include "povcodec/codec.h"
#include "povcodec/codecs/octahedral.h"
#include "povcodec/format/map_writer.h"
#include "povcodec/io/work_behind.h"
#include "povcodec/io/working_memory.h"

namespace povcodec {

namespace {

// Records per read/write: 320 KiB, three buffers of it in flight (write-behind below), whatever
// the map's size. Together they stay within a 1 MiB L2, so the translation, the CRC and
// write(2)'s copy find the records read(2) just put there: 80-82 ms against 89 ms with 2^16
// records per chunk for a 10M-photon map here (--no-sync, best of 5, same run).
constexpr size_t kChunkRecords = 1 << 14;
// The parallel path's (convertInParts): 1.25 MiB a pread and a pwrite. Its two threads take
// turns on OUT's inode lock, so what counts is how long each write holds it and how many times
// the lock changes hands: measured side by side (10M photons, --no-sync, medians of 11
// interleaved runs, 2026-12-19): 2^14 records 56.3 ms, 2^15 53.1, 2^16 51.0 (`cp` 43.2).
// Tried and dropped: chunks of 2 MiB and 20 bytes, each write cut at a multiple of 2 MiB of the
// file (the page cache's largest folios). --no-sync gained about 2 ms in 55, but durable
// convert's fsync then took 350-520 ms instead of 150-200 in two to four runs of seven (1 MiB
// cuts the same), which builds with 2^16-record chunks never showed in 56 runs.
constexpr size_t kPartChunkRecords = 1 << 16;

// From a 16-bit scheme, one table lookup per record. An entry holds the target code in bits
// 0-23, bit 31 set for a legacy code POV-Ray never writes (isUndefinedLegacyCode: 33,151 of the
// 65,536, the theta bytes beyond +-63 and phi -128), and bit 30 while such an entry is not
// computed yet: convertMap encodes only the codes POV-Ray writes up front, the others the first
// time a map holds one (the two workers of the parallel path may both compute one; they store
// the same value).
constexpr uint32_t kUndefinedSource = 1u << 31;
constexpr uint32_t kNotYet = 1u << 30;

struct Lookup {
  std::span<uint32_t> table;  // empty: from oct24, no table
  DirectionScheme from = DirectionScheme::legacy, to = DirectionScheme::legacy;
  LegacyDecode legacyDecode = LegacyDecode::centre;
  Fs264Encoder encoder = Fs264Encoder::nearest;

  uint32_t at(uint32_t code) const {
    const uint32_t t = std::atomic_ref<uint32_t>(table[code]).load(std::memory_order_relaxed);
    return t & kNotYet ? fill(code) : t;
  }
  [[gnu::noinline]] uint32_t fill(uint32_t code) const {
    uint32_t target = 0;
    translateCodes(from, to, legacyDecode, encoder, std::span(&code, 1), std::span(&target, 1));
    const uint32_t t = target | kUndefinedSource;
    std::atomic_ref<uint32_t>(table[code]).store(t, std::memory_order_relaxed);
    return t;
  }
};

uint64_t translateInPlace(const Lookup& lookup, std::span<PhotonRecord> records) {
  const DirectionScheme from = lookup.from, to = lookup.to;
  uint64_t undefined = 0;
  for (PhotonRecord& r : records) {
    const uint32_t t = lookup.at(readDirectionCode(from, r));
    undefined += t >> 31;
    writeDirectionCode(to, t & 0xffffff, r);
  }
  return undefined;
}

// A regular input of 2^20 records or more into OUT's temporary file: both halves at once. Each
// of two threads reads its run of records with pread(2) (MapReader::readAll), translates it in
// its own buffer and writes it with pwrite(2) at the same offset in OUT (records keep their
// places: the converted body is as long as the input's, the trailer after it), so each core
// makes a whole pass over half of the map, where the sequential path reads and translates on
// one and writes on the other. Measured (2026-12-19, --no-sync, alternating runs): 10M photons
// 81 ms against 85 (medians of 9), 100M 425 against 500 (of 5); the writes take turns on the
// file's inode lock, which bounds the gain. The split is readAll's: part 0 from the surface
// count, the media count in the part where the media section starts (with no media photon, at
// the end of the last).
Result<ConvertReport> convertInParts(MapReader& reader, MapWriter& writer, const Lookup& lookup,
                                     ConvertReport report, bool trailer) {
  constexpr int kWorkers = 2;
  const MapLayout& layout = reader.layout();
  const uint64_t s = layout.surfaceCount, m = *layout.mediaCount, split = (s + m) / 2;
  const uint64_t splitByte = split <= s ? 4 + kRecordBytes * split : 8 + kRecordBytes * split;
  std::array<MapWriter::Part, kWorkers> parts = {writer.part(0), writer.part(splitByte)};
  std::array<std::optional<Error>, kWorkers> errors;
  struct Tally {
    uint64_t undefined = 0, surface = 0, media = 0;
  };
  std::array<Tally, kWorkers> tallies{};
  if (auto ok = parts[0].putCount(Section::surface, s); !ok)
    return povcodec::unexpected(ok.error());
  auto read = reader.readAll(
      kWorkers, kPartChunkRecords,
      [&](int w, const Chunk& c, std::span<PhotonRecord> records) {
        auto& error = errors[static_cast<size_t>(w)];
        if (error) return;  // a failed write: the rest of this part is read but not written
        MapWriter::Part& part = parts[static_cast<size_t>(w)];
        Tally& t = tallies[static_cast<size_t>(w)];
        if (c.section == Section::media && c.first == 0)
          if (auto ok = part.putCount(Section::media, m); !ok) return void(error = ok.error());
        t.undefined += translateInPlace(lookup, records);
        (c.section == Section::surface ? t.surface : t.media) += records.size();
        if (auto ok = part.put(records); !ok) error = ok.error();
      },
      split);
  if (!read) return povcodec::unexpected(read.error());
  for (const auto& e : errors)
    if (e) return povcodec::unexpected(*e);
  if (m == 0)
    if (auto ok = parts.back().putCount(Section::media, 0); !ok)
      return povcodec::unexpected(ok.error());
  for (const Tally& t : tallies) {
    report.undefinedSourceCodes += t.undefined;
    report.surface += t.surface;
    report.media += t.media;
  }
  if (auto ok = writer.finishParts(report.to, parts, trailer); !ok)
    return povcodec::unexpected(ok.error());
  return report;
}

}  // namespace

using WriteBehind = WorkBehind;

const DirectionCodec& schemeCodec(DirectionScheme s, LegacyDecode legacyDecode,
                                  Fs264Encoder encoder) {
  return *findCodec(schemeCoder(s, legacyDecode, encoder));
}

namespace {

// translateCodes over blocks of `directions`, the caller's scratch (Vec3's members have
// initialisers: a fresh block per call of the table's 32 was 1.5 MB of memset per table).
void translateCodesVia(const DirectionCodec& source, const DirectionCodec& target,
                       std::span<const uint32_t> in, std::span<uint32_t> out,
                       std::span<Vec3> directions) {
  // The batch forms: no virtual call per code, and FS264's encoder runs its vector kernel
  // (the same codes as encode(), which the fast encoder's identity tests hold it to). In
  // blocks: 1.5 MB of directions at once would be fresh memory, and page faults cost more than
  // the 65536 encodes on the VMs this was measured on.
  for (size_t first = 0; first < in.size(); first += directions.size()) {
    const size_t n = std::min(directions.size(), in.size() - first);
    source.decodeMany(in.subspan(first, n), directions.first(n));
    target.encodeMany(directions.first(n), out.subspan(first, n));
  }
}

constexpr size_t kTranslateBlock = 2048;

// table[c] for every source code c but those `skip` leaves to the caller, the codes in blocks
// on the stack.
template <class Skip>
void translateAll(const DirectionCodec& source, const DirectionCodec& target,
                  std::span<uint32_t> table, Skip skip) {
  std::array<uint32_t, kTranslateBlock> codes, targets;
  std::array<Vec3, kTranslateBlock> directions;
  size_t n = 0;
  auto flush = [&] {
    translateCodesVia(source, target, std::span(codes.data(), n), std::span(targets.data(), n),
                      directions);
    for (size_t i = 0; i < n; ++i) table[codes[i]] = targets[i];
    n = 0;
  };
  for (uint32_t c = 0; c < table.size(); ++c) {
    if (skip(c)) continue;
    codes[n++] = c;
    if (n == codes.size()) flush();
  }
  if (n > 0) flush();
}

// Fills lookup.table (a 16-bit source) as Lookup says: from legacy to another scheme, the codes
// POV-Ray writes now and the others on first use (the 65,536 decodes and encodes were 6.7 of
// the 12.8 million instructions of a convert to fs264 of a small map, callgrind).
void buildLookup(const Lookup& l) {
  const bool fromLegacy = l.from == DirectionScheme::legacy;
  const bool deferUndefined = fromLegacy && l.to != DirectionScheme::legacy;
  auto undefined = [](uint32_t c) { return isUndefinedLegacyCode(static_cast<uint16_t>(c)); };
  if (deferUndefined)
    translateAll(schemeCodec(l.from, l.legacyDecode, l.encoder),
                 schemeCodec(l.to, l.legacyDecode, l.encoder), l.table, undefined);
  else
    buildTranslation(l.from, l.to, l.legacyDecode, l.encoder, l.table);
  if (fromLegacy)
    for (uint32_t c = 0; c < l.table.size(); ++c)
      if (undefined(c)) l.table[c] = kUndefinedSource | (deferUndefined ? kNotYet : l.table[c]);
}

}  // namespace

void translateCodes(DirectionScheme from, DirectionScheme to, LegacyDecode legacyDecode,
                    Fs264Encoder encoder, std::span<const uint32_t> in, std::span<uint32_t> out) {
  if (from == to) {
    std::copy(in.begin(), in.end(), out.begin());
    return;
  }
  const DirectionCodec& source = schemeCodec(from, legacyDecode, encoder);
  const DirectionCodec& target = schemeCodec(to, legacyDecode, encoder);
  if (in.size() <= 16) {  // stats translates an oct24 map's codes one at a time
    std::array<Vec3, 16> directions;
    translateCodesVia(source, target, in, out, directions);
  } else {
    std::array<Vec3, kTranslateBlock> directions;
    translateCodesVia(source, target, in, out, directions);
  }
}

void buildTranslation(DirectionScheme from, DirectionScheme to, LegacyDecode legacyDecode,
                      Fs264Encoder encoder, std::span<uint32_t> table) {
  if (from == to) {
    for (uint32_t c = 0; c < table.size(); ++c) table[c] = c;
    return;
  }
  translateAll(schemeCodec(from, legacyDecode, encoder), schemeCodec(to, legacyDecode, encoder),
               table, [](uint32_t) { return false; });
}

std::vector<uint32_t> buildTranslation(DirectionScheme from, DirectionScheme to,
                                       LegacyDecode legacyDecode, Fs264Encoder encoder) {
  if (schemeCodeBits(from) > 16) return {};
  std::vector<uint32_t> table(1 << 16);
  buildTranslation(from, to, legacyDecode, encoder, table);
  return table;
}

Result<ConvertReport> convertMap(const std::string& in, const std::string& out,
                                 const ConvertOptions& options) {
  if (in == out && in != "-")
    return fail(out, "is the input file; povcodec never writes over its input");
  auto reader = MapReader::open(in, options.read);
  if (!reader) return povcodec::unexpected(reader.error());
  const MapLayout& layout = reader->layout();

  ConvertReport report;
  report.from = layout.scheme;
  report.to = options.to;
  report.endian = layout.endian;
  // From a 16-bit scheme, one lookup per record (Lookup above; the loop runs 10 million times
  // on a 10M-photon map; with the inline byte accessors of photon_map.h it is a few
  // instructions). From oct24 (no table) the chunk's codes are translated by translateCodes. In
  // working memory (io/working_memory.h), as are the chunk buffers: a few huge pages instead of
  // 400 faults.
  WorkingArray<uint32_t> table(schemeCodeBits(report.from) > 16 ? 0 : 1 << 16);
  const Lookup lookup{table.span(), report.from, report.to, options.legacyDecode, options.encoder};
  if (!table.empty()) buildLookup(lookup);
  std::vector<uint32_t> sourceCodes, targetCodes;
  if (table.empty()) sourceCodes.resize(kChunkRecords), targetCodes.resize(kChunkRecords);

  // Chunk k is read into buffer k % kBuffers once the write of chunk k - kBuffers is done.
  constexpr size_t kBuffers = 3;
  WorkingArray<PhotonRecord> bufferMemory;  // made on the first chunk: not for the parallel path
  std::array<std::span<PhotonRecord>, kBuffers> buffers;
  std::array<uint64_t, kBuffers> lastWrite{};  // ticket of the write that last used each buffer

  // With an exact file: its directions, encoded per chunk in place of the lookup's code.
  std::optional<ExactMatch> match;
  const DirectionCodec* exactEncoder = nullptr;
  std::vector<uint32_t> exactCodes;
  if (options.exact) {
    match.emplace(*options.exact, reader->path());
    if (auto ok = match->start(layout); !ok) return povcodec::unexpected(ok.error());
    exactEncoder = &schemeCodec(report.to, options.legacyDecode, options.encoder);
    exactCodes.resize(kChunkRecords);
    report.fromExact = true;
  }

  OutputRules rules;
  rules.inputs = {in};
  rules.noClobber = options.noClobber;
  rules.durability = options.durability;
  auto writer = MapWriter::create(out, layout.endian, rules);
  if (!writer) return povcodec::unexpected(writer.error());
  if (!match && !table.empty() && reader->readsInParallel(2) && writer->writesInParts())
    return convertInParts(*reader, *writer, lookup, report,
                          report.to != DirectionScheme::legacy || options.legacyTrailer);
  // Declared after the writer and the buffers: destroyed (joined) first, so no task outlives
  // what it writes from or to, whichever way this function returns.
  WriteBehind behind;
  // The writes of the chunk read last are held back until the next read succeeds, and the last
  // ones until the reader has checked the end of the input (convert.h): an input that fails
  // late never leaves a complete-looking map on a stream.
  std::vector<WriteBehind::Task> held;
  size_t heldBuffer = kBuffers;  // the buffer the held write reads from; kBuffers: none
  auto release = [&] {
    for (auto& task : held) {
      const uint64_t ticket = behind.post(std::move(task));
      if (heldBuffer < kBuffers) lastWrite[heldBuffer] = ticket;  // the write is posted last
    }
    held.clear();
    heldBuffer = kBuffers;
  };
  const uint64_t surfaceCount = layout.surfaceCount;
  held.push_back([&] { return writer->beginSection(Section::surface, surfaceCount); });
  for (size_t k = 0;; ++k) {
    const size_t b = k % kBuffers;
    if (k >= kBuffers) behind.waitFor(lastWrite[b]);
    if (behind.failed()) break;  // the writer's error is returned below
    if (bufferMemory.empty()) {
      bufferMemory = WorkingArray<PhotonRecord>(kBuffers * kChunkRecords);
      for (size_t i = 0; i < kBuffers; ++i)
        buffers[i] = bufferMemory.span().subspan(i * kChunkRecords, kChunkRecords);
    }
    const std::span<PhotonRecord> buffer = buffers[b];
    auto chunk = reader->next(buffer);
    if (!chunk) return povcodec::unexpected(chunk.error());
    // At the end, an exact file of other photons fails before the held writes go out.
    if (chunk->count == 0 && match)
      if (auto ok = match->finish(); !ok) return povcodec::unexpected(ok.error());
    release();
    if (chunk->count == 0) break;
    if (chunk->section == Section::media && chunk->first == 0) {
      const uint64_t mediaCount = *layout.mediaCount;
      held.push_back([&, mediaCount] { return writer->beginSection(Section::media, mediaCount); });
    }
    uint64_t undefined = 0;
    if (match) {
      auto exact = match->next(*chunk, buffer);
      if (!exact) return povcodec::unexpected(exact.error());
      exactEncoder->encodeMany(*exact, std::span(exactCodes).first(chunk->count));
      for (size_t i = 0; i < chunk->count; ++i) {
        PhotonRecord& r = buffer[i];
        // The source's undefined codes are still counted (oct24 has no lookup table).
        const uint32_t source = readDirectionCode(report.from, r);
        undefined += table.empty() ? source >= kOct24CodeCount : table[source] >> 31;
        writeDirectionCode(report.to, exactCodes[i], r);
      }
    } else if (!table.empty()) {
      undefined = translateInPlace(lookup, std::span(buffer.data(), chunk->count));
    } else {
      const size_t n = chunk->count;
      for (size_t i = 0; i < n; ++i) {
        sourceCodes[i] = readDirectionCode(report.from, buffer[i]);
        undefined += sourceCodes[i] >= kOct24CodeCount;
      }
      translateCodes(report.from, report.to, options.legacyDecode, options.encoder,
                     std::span(sourceCodes.data(), n), targetCodes);
      for (size_t i = 0; i < n; ++i) writeDirectionCode(report.to, targetCodes[i], buffer[i]);
    }
    report.undefinedSourceCodes += undefined;
    (chunk->section == Section::surface ? report.surface : report.media) += chunk->count;
    const std::span<const PhotonRecord> records(buffer.data(), chunk->count);
    held.push_back([&, records] { return writer->write(records); });
    heldBuffer = b;
  }
  if (!behind.failed()) {
    // An empty media section produced no chunk: its count still has to be written.
    if (report.media == 0) behind.post([&] { return writer->beginSection(Section::media, 0); });
    const DirectionScheme to = report.to;
    const bool trailer = to != DirectionScheme::legacy || options.legacyTrailer;
    behind.post([&, to, trailer] { return writer->finish(to, trailer); });
  }
  if (auto ok = behind.drain(); !ok) {
    Error e = ok.error();
    if (e.path.empty()) e.path = out;  // the internal error of a task names the file it wrote
    return povcodec::unexpected(std::move(e));
  }
  return report;
}

}  // namespace povcodec
