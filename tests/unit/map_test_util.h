// Helpers of the map reader, writer and convert tests: a map read back whole, record
// comparison, the one-line error of a read.
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include "povcodec/format/map_reader.h"

namespace povcodec::test {

struct ReadBack {
  std::vector<PhotonRecord> surface, media;
  MapLayout layout;
};

inline Result<ReadBack> readAll(const std::string& path, ReadOptions o = {}) {
  auto r = MapReader::open(path, o);
  if (!r) return povcodec::unexpected(r.error());
  ReadBack out;
  std::vector<PhotonRecord> buf(7);  // small chunks: exercises chunk boundaries
  for (;;) {
    auto c = r->next(buf);
    if (!c) return povcodec::unexpected(c.error());
    if (c->count == 0) break;
    auto& dst = c->section == Section::surface ? out.surface : out.media;
    dst.insert(dst.end(), buf.begin(), buf.begin() + c->count);
  }
  out.layout = r->layout();
  return out;
}

inline bool sameRecords(const std::vector<PhotonRecord>& a, const std::vector<PhotonRecord>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(PhotonRecord)) == 0);
}

inline std::string errorOf(const std::string& path) {
  auto r = readAll(path);
  return r ? std::string("no error") : r.error().describe();
}

}  // namespace povcodec::test
