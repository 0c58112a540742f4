// Writes 8-bit RGB PNG images through libpng: the previews `povcodec render` draws (png_image.cpp
// encodes, image_files.cpp writes); the core library stays free of image dependencies.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "povcodec/error.h"
#include "povcodec/io/output_file.h"

namespace povcodec {

// rgb: width * height * 3 bytes, top row first. Writes atomically (temporary file beside
// `path`, then rename), as writeExr does.
// Written by the rules of every output file (povcodec/io/output_file.h).
Result<void> writePng(const std::string& path, int width, int height,
                      const std::vector<uint8_t>& rgb, const OutputRules& rules = {});

}  // namespace povcodec
