// The EXR encoder of image_codecs.h: the only file in the project that writes through OpenEXR.
#include "exr_image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cstring>

#include "image_codecs.h"

namespace povcodec {

namespace {

// OpenEXR's output stream, in memory: it seeks back to write its offset table, which a FIFO
// cannot take, so the image is encoded whole and then written by the output rules.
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
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
  size_t at_ = 0;
};

}  // namespace

bool encodeExr(const ExrImage& image, std::string& bytes, std::string& error) {
  MemoryStream stream("image.exr");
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
    error = e.what();
    return false;
  }
  bytes = stream.take();
  return true;
}

}  // namespace povcodec
