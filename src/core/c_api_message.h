#pragma once
// How the C interface (c_api.cpp, c_api_output.cpp) reports a failure: a message copied into the
// caller's buffer and -1, never an exception across the C boundary. Private to the library.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <exception>
#include <string>

namespace povcodec::capi {

// Copies text into message (at most size - 1 bytes and a NUL); nothing when there is no buffer.
inline void copyMessage(const std::string& text, char* message, size_t size) {
  if (message == nullptr || size == 0) return;
  const size_t n = std::min(text.size(), size - 1);
  std::memcpy(message, text.data(), n);
  message[n] = '\0';
}

// Runs f, turning an exception into -1 with a message about `path`.
template <class F>
int guarded(const char* path, char* message, size_t message_size, F f) {
  try {
    return f();
  } catch (const std::exception& e) {
    copyMessage(std::string(path ? path : "(no path)") + ": " + e.what(), message, message_size);
  } catch (...) {
    copyMessage(std::string(path ? path : "(no path)") + ": unexpected failure", message,
                message_size);
  }
  return -1;
}

}  // namespace povcodec::capi
