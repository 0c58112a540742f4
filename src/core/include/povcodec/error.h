// One error type for the whole library: what failed, in which file, at which byte.
// The CLI prints it as "povcodec: FILE: byte OFFSET: message" and exits 3.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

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

// Error propagation in a function that returns a Result, as Draco's DRACO_RETURN_IF_ERROR and
// DRACO_ASSIGN_OR_RETURN: the caller's error goes up unchanged, so no call site spells out
// `if (!x) return unexpected(x.error());`. EXPR is evaluated once. ASSIGN_OR_RETURN is several
// statements: as the body of an if or a loop, brace it.
//
//   POVCODEC_RETURN_IF_ERROR(writer.finish(to));                 // any Result<T>, T discarded
//   POVCODEC_ASSIGN_OR_RETURN(auto reader, MapReader::open(in));  // declares or assigns LHS
#define POVCODEC_RETURN_IF_ERROR(expr)                         \
  do {                                                         \
    if (auto povcodec_result_ = (expr); !povcodec_result_)     \
      return ::povcodec::unexpected(povcodec_result_.error()); \
  } while (false)

#define POVCODEC_ASSIGN_OR_RETURN(lhs, expr) \
  POVCODEC_ASSIGN_OR_RETURN_IMPL_(POVCODEC_CONCAT_(povcodec_result_, __LINE__), lhs, expr)

#define POVCODEC_CONCAT_INNER_(a, b) a##b
#define POVCODEC_CONCAT_(a, b) POVCODEC_CONCAT_INNER_(a, b)
#define POVCODEC_ASSIGN_OR_RETURN_IMPL_(result, lhs, expr)    \
  auto result = (expr);                                       \
  if (!result) return ::povcodec::unexpected(result.error()); \
  lhs = std::move(*result)
