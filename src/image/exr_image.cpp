#include "exr_image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

namespace povcodec {

Result<void> writeExr(const std::string& path, const ExrImage& image) {
  if (image.width <= 0 || image.height <= 0) return fail(path, "empty image");
  const size_t n = static_cast<size_t>(image.width) * image.height;
  for (const auto& c : image.channels)
    if (c.pixels.size() != n) return fail(path, "channel " + c.name + " has the wrong size");

  const std::filesystem::path target(path);
  std::string tmp =
      (target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path()) /
      ("." + target.filename().string() + ".tmp-" + std::to_string(getpid()));
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const auto& [k, v] : image.attributes) header.insert(k, Imf::StringAttribute(v));
    Imf::FrameBuffer fb;
    for (const auto& c : image.channels) {
      header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, (char*)c.pixels.data(), sizeof(float),
                                   sizeof(float) * image.width));
    }
    Imf::OutputFile out(tmp.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(image.height);
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    return fail(path, std::string("cannot write EXR: ") + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return fail(path, "cannot rename temporary EXR into place: " + ec.message());
  }
  return {};
}

}  // namespace povcodec
