#include "truth_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace povcodec::cli {

namespace {

using nlohmann::json;

// nlohmann's messages start with "[json.exception.parse_error.101] parse error at line 1,
// column 5: "; keep what follows, on one line.
std::string parseMessage(const std::string& what) {
  std::string m = what;
  if (auto p = m.find("] "); p != std::string::npos) m = m.substr(p + 2);
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  return m;
}

Result<Vec3> readVector(const std::string& path, const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3)
    return fail(path, "\"" + key + "\" must be an array of three numbers");
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) return fail(path, "\"" + key + "\" must be an array of three numbers");
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i])) return fail(path, "\"" + key + "\" has a non-finite component");
  }
  return Vec3{v[0], v[1], v[2]};
}

// Unknown keys are refused: a misspelt "mirror" would otherwise silently give a scene without one.
Result<void> onlyKeys(const std::string& path, const json& j, const std::string& where,
                      std::initializer_list<const char*> allowed) {
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) return fail(path, "unknown key \"" + key + "\"" + where);
  }
  return {};
}

}  // namespace

Result<SceneModel> readTruthFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path, "cannot open truth file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return fail(path, "cannot read truth file");

  json j;
  try {
    j = json::parse(buffer.str());
  } catch (const json::parse_error& e) {
    return failAt(path, e.byte, "not valid JSON: " + parseMessage(e.what()));
  }
  if (!j.is_object()) return fail(path, "a truth file is a JSON object with \"light\"");
  if (auto ok = onlyKeys(path, j, "", {"light", "mirror"}); !ok)
    return povcodec::unexpected(ok.error());
  if (!j.contains("light")) return fail(path, "missing \"light\"");

  SceneModel model;
  auto light = readVector(path, j["light"], "light");
  if (!light) return povcodec::unexpected(light.error());
  model.light = *light;

  if (j.contains("mirror")) {
    const json& m = j["mirror"];
    if (!m.is_object())
      return fail(path, "\"mirror\" must be an object with \"point\" and \"normal\"");
    if (auto ok = onlyKeys(path, m, " in \"mirror\"", {"point", "normal"}); !ok)
      return povcodec::unexpected(ok.error());
    if (!m.contains("point") || !m.contains("normal"))
      return fail(path, "\"mirror\" must have \"point\" and \"normal\"");
    auto point = readVector(path, m["point"], "mirror.point");
    if (!point) return povcodec::unexpected(point.error());
    auto normal = readVector(path, m["normal"], "mirror.normal");
    if (!normal) return povcodec::unexpected(normal.error());
    if (normal->x == 0 && normal->y == 0 && normal->z == 0)
      return fail(path, "\"mirror.normal\" is zero");
    model.mirror = Plane{*point, *normal};
  }
  return model;
}

}  // namespace povcodec::cli
