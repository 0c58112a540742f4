#include "povcodec/format/scheme.h"

namespace povcodec {

std::string_view schemeName(DirectionScheme s) {
  const SchemeInfo* row = findScheme(static_cast<uint32_t>(s));
  return row ? row->name : "unknown";
}

bool parseScheme(std::string_view name, DirectionScheme* out) {
  const SchemeInfo* row = findScheme(name);
  if (row) *out = row->id;
  return row != nullptr;
}

std::vector<std::string> schemeNames(std::vector<std::string> first) {
  for (bool current : {true, false})
    for (const SchemeInfo& s : kSchemes)
      if (s.current == current) first.emplace_back(s.name);
  return first;
}

}  // namespace povcodec
