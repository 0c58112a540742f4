#include "povcodec/convert.h"

#include <array>

#include "povcodec/codec.h"
#include "povcodec/map_writer.h"

namespace povcodec {

namespace {

// Records per read/write: 1.25 MiB of buffer, whatever the map's size.
constexpr size_t kChunkRecords = 1 << 16;

const DirectionCodec& codecFor(DirectionScheme s, LegacyDecode legacyDecode, Fs264Encoder enc) {
  const char* name = nullptr;
  if (s == DirectionScheme::legacy)
    name = legacyDecode == LegacyDecode::centre ? "legacy-centre" : "legacy-edge";
  else if (s == DirectionScheme::tuned16)
    name = "tuned16";  // one encoder: nearest
  else
    name = enc == Fs264Encoder::seed ? "fs264-seed" : "fs264-nearest";
  return *findCodec(name);
}

}  // namespace

std::vector<uint16_t> buildTranslation(DirectionScheme from, DirectionScheme to,
                                       LegacyDecode legacyDecode, Fs264Encoder encoder) {
  std::vector<uint16_t> table(1 << 16);
  if (from == to) {
    for (uint32_t c = 0; c < table.size(); ++c) table[c] = static_cast<uint16_t>(c);
    return table;
  }
  const DirectionCodec& source = codecFor(from, legacyDecode, encoder);
  const DirectionCodec& target = codecFor(to, legacyDecode, encoder);
  for (uint32_t c = 0; c < table.size(); ++c)
    table[c] = static_cast<uint16_t>(target.encode(source.decode(c)));
  return table;
}

Result<ConvertReport> convertMap(const std::string& in, const std::string& out,
                                 const ConvertOptions& options) {
  if (in != "-" && out != "-" && (in == out || sameFile(in, out)))
    return fail(out, "is the input file; povcodec never writes over its input");
  auto reader = MapReader::open(in, options.read);
  if (!reader) return povcodec::unexpected(reader.error());
  const MapLayout& layout = reader->layout();

  ConvertReport report;
  report.from = layout.scheme;
  report.to = options.to;
  report.endian = layout.endian;
  const auto table =
      buildTranslation(report.from, report.to, options.legacyDecode, options.encoder);

  auto writer = MapWriter::create(out, layout.endian);
  if (!writer) return povcodec::unexpected(writer.error());
  if (auto ok = writer->beginSection(Section::surface, layout.surfaceCount); !ok)
    return povcodec::unexpected(ok.error());

  // One lookup per record: bits 0-15 the target code, bit 16 set for a legacy source code
  // POV-Ray never writes (the loop runs 10 million times on a 10M-photon map; with the inline
  // byte accessors of photon_map.h it is a few instructions).
  std::vector<uint32_t> lookup(table.size());
  const bool fromLegacy = report.from == DirectionScheme::legacy;
  for (uint32_t c = 0; c < table.size(); ++c) {
    const bool undefined = fromLegacy && isUndefinedLegacyCode(static_cast<uint16_t>(c));
    lookup[c] = table[c] | (undefined ? 1u << 16 : 0u);
  }

  std::vector<PhotonRecord> buffer(kChunkRecords);
  for (;;) {
    auto chunk = reader->next(buffer);
    if (!chunk) return povcodec::unexpected(chunk.error());
    if (chunk->count == 0) break;
    if (chunk->section == Section::media && chunk->first == 0) {
      if (auto ok = writer->beginSection(Section::media, *layout.mediaCount); !ok)
        return povcodec::unexpected(ok.error());
    }
    uint64_t undefined = 0;
    for (size_t i = 0; i < chunk->count; ++i) {
      PhotonRecord& r = buffer[i];
      const uint32_t t = lookup[readDirectionCode(report.from, r)];
      undefined += t >> 16;
      writeDirectionCode(report.to, static_cast<uint16_t>(t), r);
    }
    report.undefinedSourceCodes += undefined;
    (chunk->section == Section::surface ? report.surface : report.media) += chunk->count;
    if (auto ok = writer->write(std::span(buffer.data(), chunk->count)); !ok)
      return povcodec::unexpected(ok.error());
  }
  // An empty media section produced no chunk: its count still has to be written.
  if (report.media == 0)
    if (auto ok = writer->beginSection(Section::media, 0); !ok)
      return povcodec::unexpected(ok.error());
  if (auto ok = writer->finish(report.to); !ok) return povcodec::unexpected(ok.error());
  return report;
}

}  // namespace povcodec
