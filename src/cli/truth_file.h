// Reads a scene's truth file (scenes/NAME.truth.json) into the core's SceneModel:
//   {"light": [x, y, z], "mirror": {"point": [x, y, z], "normal": [x, y, z]}}
// "mirror" is optional; the normal may have any non-zero length. The format belongs to the
// scenes (scenes/*.pov say which numbers they share with their truth file); the core stays free
// of JSON, so the parsing lives here.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "povcodec/error.h"
#include "povcodec/format/exact_file.h"
#include "povcodec/render/scene_model.h"

namespace povcodec::cli {

// Every fault is one line naming the file: unreadable, not JSON (with the byte offset),
// a missing or unknown key, a value that is not three finite numbers, a zero mirror normal.
Result<SceneModel> readTruthFile(const std::string& path);

// --exact FILE of stats, convert and render: reads the exact-direction file into *out, or prints
// its one-line error on err and returns false (the command then exits 3).
bool readExactOption(const std::string& path, std::optional<ExactDirections>* out,
                     std::ostream& err);

}  // namespace povcodec::cli
