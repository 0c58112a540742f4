#include "receiver_file.h"

#include <nlohmann/json.hpp>

#include "json_file.h"

namespace povcodec::cli {

namespace {

using nlohmann::json;

Result<Vec3> vectorAt(const std::string& path, const json& j, const std::string& key) {
  if (!j.contains(key)) return fail(path, "missing \"" + key + "\"");
  return jsonVector3(path, j.at(key), key);
}

Result<double> numberAt(const std::string& path, const json& j, const std::string& key) {
  if (!j.contains(key)) return fail(path, "missing \"bump." + key + "\"");
  if (!j.at(key).is_number()) return fail(path, "\"bump." + key + "\" must be a number");
  return j.at(key).get<double>();
}

}  // namespace

Result<Receiver> readReceiverFile(const std::string& path) {
  POVCODEC_ASSIGN_OR_RETURN(auto parsed, readJsonFile(path, "receiver file"));
  const json& j = parsed;
  if (!j.is_object())
    return fail(path, "a receiver file is a JSON object with \"corner\", \"u\", \"v\", \"normal\"");
  POVCODEC_RETURN_IF_ERROR(
      jsonOnlyKeys(path, j, "", {"corner", "u", "v", "normal", "bump", "description"}));
  Receiver r;
  const std::pair<const char*, Vec3*> vectors[] = {
      {"corner", &r.corner}, {"u", &r.u}, {"v", &r.v}, {"normal", &r.normal}};
  for (const auto& [key, target] : vectors) {
    POVCODEC_ASSIGN_OR_RETURN(auto v, vectorAt(path, j, key));
    *target = v;
  }
  if (j.contains("bump")) {
    const json& b = j["bump"];
    if (!b.is_object())
      return fail(path, "\"bump\" must be an object with \"amplitude\" and \"frequency\"");
    POVCODEC_RETURN_IF_ERROR(jsonOnlyKeys(path, b, " in \"bump\"", {"amplitude", "frequency"}));
    POVCODEC_ASSIGN_OR_RETURN(auto a, numberAt(path, b, "amplitude"));
    POVCODEC_ASSIGN_OR_RETURN(auto f, numberAt(path, b, "frequency"));
    r.bump = BumpField{a, f};
  }
  if (j.contains("description") && !j["description"].is_string())
    return fail(path, "\"description\" must be a string");
  if (auto ok = checkReceiver(r); !ok) return fail(path, ok.error().message);
  return r;
}

}  // namespace povcodec::cli
