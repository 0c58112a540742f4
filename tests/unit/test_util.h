// Helpers shared by the unit tests: temporary folders and synthetic maps (made here, named as
// synthetic; real POV-Ray maps come from the render_scenes fixture).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "povcodec/format/photon_map.h"

namespace povcodec::test {

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("povcodec-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// Random records: every byte random except the padding, as a POV-Ray map would not have them
// but a converter must carry them all.
inline std::vector<PhotonRecord> syntheticRecords(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<PhotonRecord> r(n);
  for (auto& p : r) {
    uint8_t* b = reinterpret_cast<uint8_t*>(&p);
    for (size_t i = 0; i < sizeof p; ++i) b[i] = static_cast<uint8_t>(rng());
  }
  return r;
}

inline void appendCount(std::vector<uint8_t>& out, int32_t n, bool bigEndian = false) {
  uint8_t b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<uint8_t>(static_cast<uint32_t>(n) >> (8 * i));
  if (bigEndian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
  out.insert(out.end(), b, b + 4);
}

// Bytes of a synthetic map laid out as POV-Ray writes one (little-endian, no trailer).
inline std::vector<uint8_t> syntheticMapBytes(const std::vector<PhotonRecord>& surface,
                                              const std::vector<PhotonRecord>& media) {
  std::vector<uint8_t> b;
  // Reserved up front: one allocation, and GCC 12 then sees no reallocating insert to warn
  // about (-Wstringop-overflow, a false positive on vector::insert after a 4-byte insert).
  b.reserve(8 + (surface.size() + media.size()) * sizeof(PhotonRecord));
  appendCount(b, static_cast<int32_t>(surface.size()));
  auto add = [&](const std::vector<PhotonRecord>& v) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(v.data());
    b.insert(b.end(), p, p + v.size() * sizeof(PhotonRecord));
  };
  add(surface);
  appendCount(b, static_cast<int32_t>(media.size()));
  add(media);
  return b;
}

}  // namespace povcodec::test
