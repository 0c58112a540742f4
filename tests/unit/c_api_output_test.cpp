// The C interface's photon files (c_api_output.cpp): outputs by povcodec's rules, and a map read
// once (file, pipe, FIFO), checked as `info` checks it, and handed back as the bytes read.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <thread>
#include <vector>

#include "povcodec/c_api.h"
#include "povcodec/c_api_exact.h"
#include "povcodec/format/exact_file.h"
#include "test_util.h"

namespace povcodec {
namespace {

// A legacy map POV-Ray could have written: every location at the origin, so every split is on
// X (info byte 0) and the kd-tree check passes; directions and flux random.
std::vector<PhotonRecord> treeRecords(size_t n, uint32_t seed) {
  std::vector<PhotonRecord> v = test::syntheticRecords(n, seed);
  for (auto& r : v) {
    std::memset(r.loc, 0, sizeof r.loc);
    r.info = 0;
  }
  return v;
}

std::vector<uint8_t> goodMap() {
  return test::syntheticMapBytes(treeRecords(300, 1), treeRecords(20, 2));
}

// Writes all of bytes to fd, then closes it.
void writeAndClose(int fd, const std::vector<uint8_t>& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k <= 0) break;
    done += static_cast<size_t>(k);
  }
  ::close(fd);
}

struct Read {
  int rc;
  std::vector<uint8_t> bytes;
  povcodec_map_facts facts;
  std::string message;
};

Read readMap(const std::string& path, int (*keepWaiting)(void*) = nullptr,
             void* context = nullptr) {
  povcodec_map_bytes map{};
  char message[512] = "";
  Read r;
  r.rc = povcodec_read_map(path.c_str(), keepWaiting, context, &map, message, sizeof message);
  if (r.rc == 0) r.bytes.assign(map.data, map.data + map.size);
  r.facts = map.facts;
  r.message = message;
  povcodec_free(map.data);
  return r;
}

TEST(CApiReadMap, AFileIsReadWholeAndChecked) {
  test::TempDir dir;
  const std::string path = dir.file("m.ph");
  test::writeBytes(path, goodMap());
  const Read r = readMap(path);
  ASSERT_EQ(r.rc, 0) << r.message;
  EXPECT_EQ(r.bytes, goodMap());
  EXPECT_EQ(r.facts.scheme, POVCODEC_LEGACY);
  EXPECT_EQ(r.facts.surface_count, 300u);
  EXPECT_EQ(r.facts.media_count, 20u);
}

TEST(CApiReadMap, APipeAsDevFdAndAFifoReadLikeTheFile) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::thread writer(writeAndClose, fds[1], goodMap());
  const Read fromPipe = readMap("/dev/fd/" + std::to_string(fds[0]));
  writer.join();
  ::close(fds[0]);
  ASSERT_EQ(fromPipe.rc, 0) << fromPipe.message;
  EXPECT_EQ(fromPipe.bytes, goodMap());

  test::TempDir dir;
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The writer comes late: the reader waits for it, neither open nor read blocking for good.
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    writeAndClose(::open(fifo.c_str(), O_WRONLY), goodMap());
  });
  const Read fromFifo = readMap(fifo);
  late.join();
  ASSERT_EQ(fromFifo.rc, 0) << fromFifo.message;
  EXPECT_EQ(fromFifo.bytes, goodMap());
}

int stopAfterThree(void* calls) {
  return ++*static_cast<int*>(calls) < 3 ? 1 : 0;
}

TEST(CApiReadMap, AFifoWithoutAWriterEndsWhenTheCallerStops) {
  test::TempDir dir;
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  int calls = 0;
  const auto start = std::chrono::steady_clock::now();
  const Read r = readMap(fifo, stopAfterThree, &calls);
  EXPECT_EQ(r.rc, -2);
  EXPECT_EQ(calls, 3);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(CApiReadMap, AnEndlessStreamIsReadNoFurtherThanAMap) {
  // /dev/zero: counts 0 and 0, then zeros where nothing may follow but a trailer.
  const auto start = std::chrono::steady_clock::now();
  const Read r = readMap("/dev/zero");
  EXPECT_EQ(r.rc, -1);
  EXPECT_EQ(r.message.rfind("/dev/zero: ", 0), 0u) << r.message;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(CApiReadMap, RefusesWhatInfoRefusesInOneLine) {
  test::TempDir dir;
  struct Case {
    const char* name;
    std::vector<uint8_t> bytes;
    const char* says;
  };
  std::vector<PhotonRecord> badInfo = treeRecords(300, 1);
  for (auto& r : badInfo) r.info = 255;  // POV-Ray indexes three-element arrays with it
  std::vector<PhotonRecord> nan = treeRecords(300, 1);
  nan[7].loc[1] = std::numeric_limits<float>::quiet_NaN();
  const std::vector<uint8_t> good = goodMap();
  std::vector<PhotonRecord> leaf = treeRecords(300, 1);
  leaf[0].info = 1;  // record 0 is a leaf
  std::vector<Case> cases = {
      {"info", test::syntheticMapBytes(badInfo, {}),
       "surface kd-tree not as POV-Ray builds it: 300 bad info bytes"},
      {"nan", test::syntheticMapBytes(nan, {}),
       "1 surface photons with a NaN or infinite location"},
      {"media-leaf", test::syntheticMapBytes({}, leaf), "media kd-tree not as POV-Ray builds it"},
      {"truncated", std::vector<uint8_t>(good.begin(), good.begin() + 99), "count"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.file(std::string(c.name) + ".ph");
    test::writeBytes(path, c.bytes);
    const Read r = readMap(path);
    EXPECT_EQ(r.rc, -1) << c.name;
    EXPECT_EQ(r.message.rfind(path + ": ", 0), 0u) << c.name << ": " << r.message;
    EXPECT_NE(r.message.find(c.says), std::string::npos) << c.name << ": " << r.message;
    EXPECT_EQ(r.message.find('\n'), std::string::npos) << c.name << ": " << r.message;
  }
  EXPECT_EQ(readMap(dir.path().string()).message,
            dir.path().string() + ": is a directory, not a photon map");
  EXPECT_NE(readMap(dir.file("missing.ph")).message.find("cannot open"), std::string::npos);
}

TEST(CApiReadMap, LoadExactIsCheckedAgainstTheBytesRead) {
  test::TempDir dir;
  const std::vector<PhotonRecord> s = treeRecords(300, 1), m = treeRecords(20, 2);
  const std::string mapPath = dir.file("m.ph"), exactPath = dir.file("m.exact");
  test::writeBytes(mapPath, test::syntheticMapBytes(s, m));
  std::vector<double> xyz(3 * 320, 0.0);
  for (size_t i = 0; i < 320; ++i) xyz[3 * i + 1] = 1;
  ASSERT_TRUE(
      writeExactFile(exactPath, 300, 20, locationCrcUpdate(locationCrcUpdate(0, s), m), xyz));
  povcodec_map_bytes map{};
  char message[512] = "";
  ASSERT_EQ(povcodec_read_map(mapPath.c_str(), nullptr, nullptr, &map, message, sizeof message), 0);
  // The file is replaced after the read: the exact file is checked against what was read.
  test::writeBytes(mapPath, test::syntheticMapBytes(treeRecords(5, 3), {}));
  double* out = nullptr;
  uint64_t surface = 0, media = 0;
  ASSERT_EQ(povcodec_read_exact_for(exactPath.c_str(), &map, "m.ph", &out, &surface, &media,
                                    message, sizeof message),
            0)
      << message;
  EXPECT_EQ(surface, 300u);
  EXPECT_EQ(media, 20u);
  EXPECT_EQ(out[1], 1.0);
  povcodec_free(out);
  povcodec_map_bytes other{};
  ASSERT_EQ(povcodec_read_map(mapPath.c_str(), nullptr, nullptr, &other, message, sizeof message),
            0);
  EXPECT_EQ(povcodec_read_exact_for(exactPath.c_str(), &other, "m.ph", &out, &surface, &media,
                                    message, sizeof message),
            -1);
  EXPECT_NE(std::string(message).find("m.ph"), std::string::npos) << message;
  povcodec_free(map.data);
  povcodec_free(other.data);
}

bool noTemporaryFile(const test::TempDir& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.path().filename().string().rfind(".povcodec-", 0) == 0) return false;
  return true;
}

TEST(CApiOutput, CommitReplacesDiscardKeepsTheOldFile) {
  test::TempDir dir;
  const std::string path = dir.file("m.ph");
  test::writeBytes(path, {1, 2, 3});
  char message[256] = "";
  povcodec_output* out = povcodec_output_create(path.c_str(), nullptr, 0, message, sizeof message);
  ASSERT_NE(out, nullptr) << message;
  ASSERT_EQ(povcodec_output_write(out, "abcd", 4, message, sizeof message), 0) << message;
  EXPECT_EQ(test::readBytes(path), (std::vector<uint8_t>{1, 2, 3}));  // not before the commit
  ASSERT_EQ(povcodec_output_commit(out, message, sizeof message), 0) << message;
  EXPECT_EQ(test::readBytes(path), (std::vector<uint8_t>{'a', 'b', 'c', 'd'}));
  EXPECT_TRUE(noTemporaryFile(dir));

  out = povcodec_output_create(path.c_str(), nullptr, 0, message, sizeof message);
  ASSERT_NE(out, nullptr) << message;
  ASSERT_EQ(povcodec_output_write(out, "xy", 2, message, sizeof message), 0);
  povcodec_output_discard(out);
  EXPECT_EQ(test::readBytes(path), (std::vector<uint8_t>{'a', 'b', 'c', 'd'}));
  EXPECT_TRUE(noTemporaryFile(dir));
  povcodec_output_discard(nullptr);

  // An input is never an output; a folder that is not there is one line naming the file.
  const char* inputs[] = {path.c_str()};
  EXPECT_EQ(povcodec_output_create(path.c_str(), inputs, 1, message, sizeof message), nullptr);
  EXPECT_NE(std::string(message).find("is the input file"), std::string::npos) << message;
  const std::string nowhere = dir.file("no/such/folder/m.ph");
  EXPECT_EQ(povcodec_output_create(nowhere.c_str(), nullptr, 0, message, sizeof message), nullptr);
  EXPECT_EQ(std::string(message).rfind(nowhere + ": ", 0), 0u) << message;
}

TEST(CApiOutput, SameOutputByPathLinkInodeOrFolder) {
  test::TempDir dir;
  const std::string m = dir.file("m.ph");
  test::writeBytes(m, {1});
  std::filesystem::create_symlink("m.ph", dir.file("link.ph"));
  std::filesystem::create_hard_link(m, dir.file("hard.ph"));
  std::filesystem::create_directory(dir.file("sub"));
  EXPECT_EQ(povcodec_same_output(m.c_str(), m.c_str()), 1);
  EXPECT_EQ(povcodec_same_output(m.c_str(), dir.file("link.ph").c_str()), 1);
  EXPECT_EQ(povcodec_same_output(m.c_str(), dir.file("hard.ph").c_str()), 1);
  EXPECT_EQ(povcodec_same_output(m.c_str(), dir.file("sub/../m.ph").c_str()), 1);
  // Not there yet: the same name in the same folder.
  EXPECT_EQ(povcodec_same_output(dir.file("new.ph").c_str(), dir.file("sub/../new.ph").c_str()), 1);
  EXPECT_EQ(povcodec_same_output(dir.file("new.ph").c_str(), dir.file("sub/new.ph").c_str()), 0);
  EXPECT_EQ(povcodec_same_output(m.c_str(), dir.file("new.ph").c_str()), 0);
  EXPECT_EQ(povcodec_same_output(nullptr, m.c_str()), 0);
}

}  // namespace
}  // namespace povcodec
