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
  // POV-Ray never writes. The direction bytes are read and patched in place, without the
  // per-record calls of readDirectionCode/writeDirectionCode (the loop runs 10 million times
  // on a 10M-photon map; this keeps it a few instructions).
  std::vector<uint32_t> lookup(table.size());
  const bool fromLegacy = report.from == DirectionScheme::legacy;
  for (uint32_t c = 0; c < table.size(); ++c) {
    const bool undefined = fromLegacy && isUndefinedLegacyCode(static_cast<uint16_t>(c));
    lookup[c] = table[c] | (undefined ? 1u << 16 : 0u);
  }
  const bool toLegacy = report.to == DirectionScheme::legacy;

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
      uint8_t* d = buffer[i].direction;
      // The byte layouts of photon_map.cpp's readDirectionCode/writeDirectionCode.
      const uint32_t code =
          fromLegacy ? (uint32_t{d[0]} << 8) | d[1] : d[1] | (uint32_t{d[2]} << 8);
      const uint32_t t = lookup[code];
      undefined += t >> 16;
      if (toLegacy) {
        d[0] = static_cast<uint8_t>(t >> 8);
        d[1] = static_cast<uint8_t>(t);
        d[2] = 0;  // POV-Ray's uninitialised padding; zero so output is reproducible
      } else {
        d[0] = 0;
        d[1] = static_cast<uint8_t>(t);
        d[2] = static_cast<uint8_t>(t >> 8);
      }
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
