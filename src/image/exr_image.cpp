#include "exr_image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cstring>

namespace povcodec {

namespace {

// OpenEXR's output stream, in memory: the encoded image is then written by the output rules.
class MemoryStream : public Imf::OStream {
 public:
  explicit MemoryStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    const size_t end = at_ + static_cast<size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(bytes_.data() + at_, c, static_cast<size_t>(n));
    at_ = end;
  }
  uint64_t tellp() override { return at_; }
  void seekp(uint64_t pos) override { at_ = static_cast<size_t>(pos); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  size_t at_ = 0;
};

}  // namespace

Result<void> writeExr(const std::string& path, const ExrImage& image, const OutputRules& rules) {
  if (image.width <= 0 || image.height <= 0) return fail(path, "empty image");
  const size_t n = static_cast<size_t>(image.width) * image.height;
  for (const auto& c : image.channels)
    if (c.pixels.size() != n) return fail(path, "channel " + c.name + " has the wrong size");

  // The output first: a refused OUT (an input, --no-clobber) costs no encoding.
  auto out = OutputFile::create(path, rules);
  if (!out) return povcodec::unexpected(out.error());
  MemoryStream stream(path);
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
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    return fail(path, std::string("cannot encode EXR: ") + e.what());
  }
  if (auto ok = out->writeAll(stream.bytes().data(), stream.bytes().size()); !ok) return ok;
  return out->commit();
}

}  // namespace povcodec
