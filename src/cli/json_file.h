// The small JSON input files of the CLI (scene truth, receiver): reading, and the checks both
// make, with one-line errors naming the file. The core library stays free of JSON.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "povcodec/error.h"
#include "povcodec/vec3.h"

namespace povcodec::cli {

// Reads and parses PATH; `what` names the kind of file in messages ("truth file").
Result<nlohmann::json> readJsonFile(const std::string& path, const std::string& what);

// j, which is the value of `key`, as three finite numbers.
Result<Vec3> jsonVector3(const std::string& path, const nlohmann::json& j, const std::string& key);

// Refuses keys outside `allowed` (a misspelt key would otherwise be silently ignored); `where`
// follows the key in the message, e.g. " in \"mirror\"".
Result<void> jsonOnlyKeys(const std::string& path, const nlohmann::json& j,
                          const std::string& where, std::initializer_list<const char*> allowed);

}  // namespace povcodec::cli
