// The side-by-side PNG preview `povcodec render --png` writes: pixels from the core library's
// estimate (render/irradiance.h), labels drawn by Cairo. In the image layer, so the core library
// draws no pictures and no text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "povcodec/error.h"
#include "povcodec/render/irradiance.h"

namespace povcodec {

// An 8-bit RGB side-by-side picture of the result:
//   top row     the truth's estimate, then each codec's: grey, one scale for all (black 0, white
//               the truth's 99.5th percentile over lit pixels), display gamma 2.2
//   bottom row  a legend under the truth, then each codec's error (codec - truth): black none,
//               orange brighter than the truth, blue darker, one scale for all (the 99.5th
//               percentile of |error| over every codec's lit pixels; larger errors saturate)
// Each panel is labelled, error panels with their RMSE and max relative to the truth's mean.
struct PreviewImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, top row first
};
// Drawn by the image module (image_codecs.h); an error naming `forPath` (the PNG it is for) when
// it cannot be drawn, or the module when it cannot be loaded.
Result<PreviewImage> makePreview(const IrradianceImage& image, const std::string& forPath);

}  // namespace povcodec
