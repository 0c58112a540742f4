// Images as files: the encoders' bytes (image_codecs.h) written by the output rules of every file
// povcodec writes (povcodec/io/output_file.h: whole or not at all, never over an input).
#include "image_codecs.h"
#include "png_image.h"

namespace povcodec {

namespace {

Result<void> writeBytes(OutputFile& out, const std::string& bytes) {
  if (auto ok = out.writeAll(bytes.data(), bytes.size()); !ok) return ok;
  return out.commit();
}

}  // namespace

Result<void> writeExr(const std::string& path, const ExrImage& image, const OutputRules& rules) {
  if (image.width <= 0 || image.height <= 0) return fail(path, "empty image");
  const size_t n = static_cast<size_t>(image.width) * image.height;
  for (const auto& c : image.channels)
    if (c.pixels.size() != n) return fail(path, "channel " + c.name + " has the wrong size");
  POVCODEC_ASSIGN_OR_RETURN(auto codecs, imageCodecs());
  // The output first: a refused OUT (an input, --no-clobber) costs no encoding.
  POVCODEC_ASSIGN_OR_RETURN(auto out, OutputFile::create(path, rules));
  std::string bytes, error;
  if (!(codecs)->encodeExr(image, bytes, error)) return fail(path, "cannot encode EXR: " + error);
  return writeBytes(out, bytes);
}

Result<void> writePng(const std::string& path, int width, int height,
                      const std::vector<uint8_t>& rgb, const OutputRules& rules) {
  if (width <= 0 || height <= 0) return fail(path, "empty image");
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    return fail(path, "pixel buffer has the wrong size");
  POVCODEC_ASSIGN_OR_RETURN(auto codecs, imageCodecs());
  POVCODEC_ASSIGN_OR_RETURN(auto out, OutputFile::create(path, rules));
  std::string bytes, error;
  if (!(codecs)->encodePng(width, height, rgb.data(), bytes, error))
    return fail(path, "cannot write PNG: " + error);
  return writeBytes(out, bytes);
}

Result<PreviewImage> makePreview(const IrradianceImage& image, const std::string& forPath) {
  POVCODEC_ASSIGN_OR_RETURN(auto codecs, imageCodecs());
  PreviewImage out;
  std::string error;
  if (!(codecs)->drawPreview(image, out, error))
    return fail(forPath, "cannot draw the preview: " + error);
  return out;
}

}  // namespace povcodec
