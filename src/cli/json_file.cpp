#include "json_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace povcodec::cli {

using nlohmann::json;

Result<json> readJsonFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path, "cannot open " + what);
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return fail(path, "cannot read " + what);
  try {
    return json::parse(buffer.str());
  } catch (const json::parse_error& e) {
    // nlohmann's messages start with "[json.exception.parse_error.101] parse error at line 1,
    // column 5: "; keep what follows, on one line.
    std::string m = e.what();
    if (auto p = m.find("] "); p != std::string::npos) m = m.substr(p + 2);
    for (char& c : m)
      if (c == '\n' || c == '\r') c = ' ';
    return failAt(path, e.byte, "not valid JSON: " + m);
  }
}

Result<Vec3> jsonVector3(const std::string& path, const json& j, const std::string& key) {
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

Result<void> jsonOnlyKeys(const std::string& path, const json& j, const std::string& where,
                          std::initializer_list<const char*> allowed) {
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) return fail(path, "unknown key \"" + key + "\"" + where);
  }
  return {};
}

}  // namespace povcodec::cli
