#include "truth_file.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "json_file.h"

namespace povcodec::cli {

using nlohmann::json;

Result<SceneModel> readTruthFile(const std::string& path) {
  auto parsed = readJsonFile(path, "truth file");
  if (!parsed) return povcodec::unexpected(parsed.error());
  const json& j = *parsed;
  if (!j.is_object()) return fail(path, "a truth file is a JSON object with \"light\"");
  if (auto ok = jsonOnlyKeys(path, j, "", {"light", "mirror"}); !ok)
    return povcodec::unexpected(ok.error());
  if (!j.contains("light")) return fail(path, "missing \"light\"");

  SceneModel model;
  auto light = jsonVector3(path, j["light"], "light");
  if (!light) return povcodec::unexpected(light.error());
  model.light = *light;

  if (j.contains("mirror")) {
    const json& m = j["mirror"];
    if (!m.is_object())
      return fail(path, "\"mirror\" must be an object with \"point\" and \"normal\"");
    if (auto ok = jsonOnlyKeys(path, m, " in \"mirror\"", {"point", "normal"}); !ok)
      return povcodec::unexpected(ok.error());
    if (!m.contains("point") || !m.contains("normal"))
      return fail(path, "\"mirror\" must have \"point\" and \"normal\"");
    auto point = jsonVector3(path, m["point"], "mirror.point");
    if (!point) return povcodec::unexpected(point.error());
    auto normal = jsonVector3(path, m["normal"], "mirror.normal");
    if (!normal) return povcodec::unexpected(normal.error());
    if (normal->x == 0 && normal->y == 0 && normal->z == 0)
      return fail(path, "\"mirror.normal\" is zero");
    model.mirror = Plane{*point, *normal};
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
