#include "povcodec/error.h"

namespace povcodec {

std::string Error::describe() const {
  std::string s;
  if (!path.empty()) s += path + ": ";
  if (offset) s += "byte " + std::to_string(*offset) + ": ";
  s += message;
  return s;
}

}  // namespace povcodec
