// imageCodecs() for the povcodec executable: loads povcodec-image.so on the first image a command
// writes, so the commands that write none (convert, info, compare, most of stats) never load
// OpenEXR, libpng or Cairo (image_codecs.h says what that saves).
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <string>
#include <vector>

#include "image_codecs.h"

namespace povcodec {

namespace {

// Where the module sits relative to the executable: beside it in the build tree
// (build/lib/povcodec/), under the install prefix when installed (bin/../lib/povcodec/).
std::vector<std::string> modulePaths() {
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  std::string dir = ".";
  if (n > 0) {
    dir.assign(self, static_cast<size_t>(n));
    dir.erase(dir.find_last_of('/') == std::string::npos ? 0 : dir.find_last_of('/'));
  }
  const std::string file = "/lib/povcodec/povcodec-image.so";
  return {dir + file, dir + "/.." + file};
}

Result<const ImageCodecs*> load() {
  const auto paths = modulePaths();
  for (const std::string& path : paths) {
    if (::access(path.c_str(), F_OK) != 0) continue;
    void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) return fail(path, std::string("cannot load the image module: ") + ::dlerror());
    using Entry = const ImageCodecs* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(module, "povcodec_image_codecs"));
    const ImageCodecs* table = entry ? entry() : nullptr;
    if (!table || table->abi != kImageCodecsAbi)
      return fail(path, "is not the image module of this povcodec (another build); reinstall");
    return table;  // never closed: the process keeps it to its end
  }
  return fail(paths.front(), "image module not found (nor " + paths.back() +
                                 "): povcodec writes no EXR or PNG without it; reinstall");
}

}  // namespace

Result<const ImageCodecs*> imageCodecs() {
  static const Result<const ImageCodecs*> loaded = load();
  return loaded;
}

}  // namespace povcodec
