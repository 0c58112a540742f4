#include "truth_file.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "json_file.h"

namespace povcodec::cli {

using nlohmann::json;

Result<SceneModel> readTruthFile(const std::string& path) {
  POVCODEC_ASSIGN_OR_RETURN(const json j, readJsonFile(path, "truth file"));
  if (!j.is_object()) return fail(path, "a truth file is a JSON object with \"light\"");
  POVCODEC_RETURN_IF_ERROR(jsonOnlyKeys(path, j, "", {"light", "mirror"}));
  if (!j.contains("light")) return fail(path, "missing \"light\"");

  SceneModel model;
  POVCODEC_ASSIGN_OR_RETURN(model.light, jsonVector3(path, j["light"], "light"));

  if (j.contains("mirror")) {
    const json& m = j["mirror"];
    if (!m.is_object())
      return fail(path, "\"mirror\" must be an object with \"point\" and \"normal\"");
    POVCODEC_RETURN_IF_ERROR(jsonOnlyKeys(path, m, " in \"mirror\"", {"point", "normal"}));
    if (!m.contains("point") || !m.contains("normal"))
      return fail(path, "\"mirror\" must have \"point\" and \"normal\"");
    POVCODEC_ASSIGN_OR_RETURN(const Vec3 point, jsonVector3(path, m["point"], "mirror.point"));
    POVCODEC_ASSIGN_OR_RETURN(const Vec3 normal, jsonVector3(path, m["normal"], "mirror.normal"));
    if (normal.x == 0 && normal.y == 0 && normal.z == 0)
      return fail(path, "\"mirror.normal\" is zero");
    model.mirror = Plane{point, normal};
  }
  return model;
}

bool readExactOption(const std::string& path, std::optional<ExactDirections>* out,
                     std::ostream& err) {
  auto read = readExactFile(path);
  if (!read) {
    err << "povcodec: " << read.error().describe() << "\n";
    return false;
  }
  *out = std::move(*read);
  return true;
}

}  // namespace povcodec::cli
