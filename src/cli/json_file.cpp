#include "json_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

namespace povcodec::cli {

using nlohmann::json;

namespace {

const std::string kLimitText = "1 MiB (" + std::to_string(kJsonFileLimit) + " bytes)";

// The bytes of PATH, at most kJsonFileLimit + 1 of them read: a larger file is refused, from its
// size when it has one, else (a pipe, a device) once one byte past the limit has arrived.
Result<std::string> readBounded(const std::string& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(path, "cannot open " + what + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail(path, "is a directory, not a " + what);
    if (S_ISREG(st.st_mode) && static_cast<uint64_t>(st.st_size) > kJsonFileLimit)
      return fail(path,
                  std::to_string(st.st_size) + " bytes; a " + what + " is at most " + kLimitText);
  }
  std::string text;
  char buffer[1 << 16];
  while (text.size() <= kJsonFileLimit) {
    const size_t want = std::min(sizeof buffer, kJsonFileLimit + 1 - text.size());
    const ssize_t k = ::read(fd, buffer, want);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      if (errno == EISDIR) return fail(path, "is a directory, not a " + what);
      return fail(path, "cannot read " + what + ": " + std::strerror(errno));
    }
    if (k == 0) return text;
    text.append(buffer, static_cast<size_t>(k));
  }
  return fail(path, "more than " + kLimitText + "; a " + what + " is at most that");
}

// Where a number out of range is, as a field name for messages ("light[0]", "bump.amplitude")
// and a byte offset: a second pass over text that failed so, through nlohmann's SAX interface,
// which builds nothing. (Its parse callback could track the same, but its parser then searches
// the parent container for a discarded element at the end of every object: quadratic, 270 s
// for 1 MiB of "[{},{},...]".) An element's index in an array is the count finished before it.
class NumberLocator : public nlohmann::json_sax<json> {
 public:
  std::string field;
  uint64_t offset = 0;  // of the number's first byte

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    if (!frames_.empty()) frames_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string& token,
                   const json::exception&) override {
    offset = position >= token.size() ? position - token.size() : 0;  // where the number starts
    for (const Frame& f : frames_) {
      if (f.array)
        field += "[" + std::to_string(f.done) + "]";
      else
        field += (field.empty() ? "" : ".") + f.key;
    }
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::string key;  // in an object: the key whose value is being parsed
    size_t done;      // in an array: elements parsed
  };
  bool element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().done;
    return true;
  }
  bool open(bool array) {
    frames_.push_back({array, {}, 0});
    return true;
  }
  bool close() {
    if (!frames_.empty()) frames_.pop_back();
    return element();
  }
  std::vector<Frame> frames_;
};

// nlohmann's message without its "[json.exception.parse_error.101] " prefix, on one line.
std::string plainMessage(const json::exception& e) {
  std::string m = e.what();
  if (auto p = m.find("] "); p != std::string::npos) m = m.substr(p + 2);
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  return m;
}

}  // namespace

Result<json> readJsonFile(const std::string& path, const std::string& what) {
  POVCODEC_ASSIGN_OR_RETURN(auto text, readBounded(path, what));
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // "parse error at line 1, column 5: ..." after the prefix.
    return failAt(path, e.byte, "not valid JSON: " + plainMessage(e));
  } catch (const json::out_of_range& e) {
    if (e.id != 406) return fail(path, "not valid JSON: " + plainMessage(e));
    // A number beyond a double's range (nlohmann: "number overflow parsing '1e400'").
    const std::string m = plainMessage(e);
    const auto open = m.find('\''), close = m.rfind('\'');
    const std::string number =
        open != std::string::npos && close > open ? m.substr(open + 1, close - open - 1) : "";
    NumberLocator where;
    (void)json::sax_parse(text, &where);
    return failAt(path, where.offset,
                  (where.field.empty() ? std::string("the number ") : "\"" + where.field + "\": ") +
                      number + " is out of range (a number's magnitude must be below 1.8e308, " +
                      "a double's largest)");
  } catch (const json::exception& e) {
    return fail(path, "not valid JSON: " + plainMessage(e));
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
