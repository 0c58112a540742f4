// Writes float images with named channels through OpenEXR's own library (exr_image.cpp encodes,
// image_files.cpp writes); the core library stays free of image dependencies.
#pragma once

#include <string>
#include <vector>

#include "povcodec/error.h"
#include "povcodec/io/output_file.h"

namespace povcodec {

struct ExrChannel {
  std::string name;           // e.g. "fs264-nearest.error_deg"
  std::vector<float> pixels;  // width * height, row-major, top row first
};

struct ExrImage {
  int width = 0;
  int height = 0;
  std::vector<ExrChannel> channels;
  std::vector<std::pair<std::string, std::string>> attributes;  // string header attributes
};

// Writes atomically (temporary file beside `path`, then rename). Channels are FLOAT, ZIP
// compressed, scanline.
// Written by the rules of every output file (povcodec/io/output_file.h): whole or not at all,
// never over one of rules.inputs. The image is encoded in memory first (OpenEXR seeks back to
// write its offset table, which a FIFO cannot take), then written out.
Result<void> writeExr(const std::string& path, const ExrImage& image,
                      const OutputRules& rules = {});

}  // namespace povcodec
