// One error type for the whole library: what failed, in which file, at which byte.
// The CLI prints it as "povcodec: FILE: byte OFFSET: message" and exits 3.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "povcodec/expected.h"

namespace povcodec {

struct Error {
  std::string path;                // file concerned; empty when none
  std::optional<uint64_t> offset;  // byte offset in that file, when the fault has one
  std::string message;             // what is wrong, lower case, no trailing period

  // "FILE: byte OFFSET: message", leaving out what is not known.
  std::string describe() const;
};

template <class T>
using Result = Expected<T, Error>;

inline Unexpected<Error> fail(std::string path, std::string message) {
  return unexpected(Error{std::move(path), std::nullopt, std::move(message)});
}
inline Unexpected<Error> failAt(std::string path, uint64_t offset, std::string message) {
  return unexpected(Error{std::move(path), offset, std::move(message)});
}

}  // namespace povcodec
