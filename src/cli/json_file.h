// The small JSON input files of the CLI (scene truth, receiver): reading, and the checks both
// make, with one-line errors naming the file. The core library stays free of JSON.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "povcodec/error.h"
#include "povcodec/vec3.h"

namespace povcodec::cli {

// The largest JSON input file read. A truth or receiver file is a few hundred bytes (the bundled
// ones 87 to 431); 1 MiB leaves room for any hand-written one, and bounds what a hostile one
// costs: at most 1 MiB + 1 byte is read (/dev/zero is refused at once), a larger regular file is
// refused from its size without a read, and nlohmann's tree of 1 MiB of JSON stays in the tens
// of megabytes.
inline constexpr size_t kJsonFileLimit = size_t{1} << 20;

// Reads and parses PATH; `what` names the kind of file in messages ("truth file"). Refuses, one
// line naming the file: a folder, a file over kJsonFileLimit, text that is not JSON (with the
// byte offset), a number beyond a double's range (with the field, e.g. "light[0]").
Result<nlohmann::json> readJsonFile(const std::string& path, const std::string& what);

// j, which is the value of `key`, as three finite numbers.
Result<Vec3> jsonVector3(const std::string& path, const nlohmann::json& j, const std::string& key);

// Refuses keys outside `allowed` (a misspelt key would otherwise be silently ignored); `where`
// follows the key in the message, e.g. " in \"mirror\"".
Result<void> jsonOnlyKeys(const std::string& path, const nlohmann::json& j,
                          const std::string& where, std::initializer_list<const char*> allowed);

}  // namespace povcodec::cli
