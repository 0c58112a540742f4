#include "povcodec/format/scheme.h"

#include <algorithm>

namespace povcodec {

std::string_view schemeName(DirectionScheme s) {
  const SchemeInfo* row = findScheme(static_cast<uint32_t>(s));
  return row ? row->name : "unknown";
}

const SchemeInfo* findScheme(std::string_view name) {
  // The table's names are lower-case ASCII; the locale plays no part.
  const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
  for (const SchemeInfo& s : kSchemes)
    if (std::ranges::equal(name, s.name, {}, lower)) return &s;
  return nullptr;
}

bool parseScheme(std::string_view name, DirectionScheme* out) {
  const SchemeInfo* row = findScheme(name);
  if (row) *out = row->id;
  return row != nullptr;
}

std::vector<std::string> schemeNames(std::vector<std::string> first) {
  for (const SchemeInfo& s : kSchemes) first.emplace_back(s.name);
  return first;
}

}  // namespace povcodec
