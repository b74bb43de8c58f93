#include "json_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "handplan/config/capacities.hpp"

namespace handplan::io {
namespace {

std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Builds the document from nlohmann's SAX events, as its own DOM parser does,
// and keeps the JSON path of the value being read, so that a duplicate key,
// a number out of range or a document nested too deep is reported by key.
class StrictBuilder {
 public:
  using json = nlohmann::json;
  explicit StrictBuilder(const std::string& name) : name_(name) {}

  json& result() { return root_; }

  bool null() { return add(nullptr); }
  bool boolean(bool v) { return add(v); }
  bool number_integer(json::number_integer_t v) { return add(v); }
  bool number_unsigned(json::number_unsigned_t v) { return add(v); }
  bool number_float(json::number_float_t v, const json::string_t&) { return add(v); }
  bool string(json::string_t& v) { return add(std::move(v)); }
  bool binary(json::binary_t& v) { return add(json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(json::object(), true); }
  bool key(json::string_t& k) {
    Level& top = levels_.back();
    if (top.value->contains(k)) {
      throw LoadError(name_ + ": key '" + path_with(k) + "': given twice in one object (each key at most once: a "
                      "second value must not silently replace the first)");
    }
    top.key = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(json::array(), false); }
  bool end_array() { return close(); }

  bool parse_error(std::size_t, const std::string& last_token, const nlohmann::detail::exception& e) {
    // out_of_range 406: a number literal beyond a double (1e309); the other
    // errors are syntax errors, reported with nlohmann's line and column.
    if (e.id == 406) {
      throw LoadError(name_ + ": key '" + current_path() + "': the number " + last_token +
                      " is beyond the range of a double (about ±1.8e308)");
    }
    throw LoadError(name_ + ": not valid JSON: " + e.what());
  }

 private:
  struct Level {
    json* value;
    bool object;
    std::string key;        // objects: the key being read
    std::size_t index = 0;  // arrays: the index of the next element
  };

  std::string path_with(const std::string& last_key) const {
    std::string p;
    for (const Level& l : levels_) {
      if (&l == &levels_.back()) break;
      append(p, l);
    }
    if (!p.empty()) p += ".";
    return p + last_key;
  }
  static void append(std::string& p, const Level& l) {
    if (l.object) {
      p += (p.empty() ? "" : ".") + l.key;
    } else {
      p += "[" + std::to_string(l.index) + "]";
    }
  }
  std::string current_path() const {
    std::string p;
    for (const Level& l : levels_) append(p, l);
    return p.empty() ? std::string("(the top level)") : p;
  }

  json* place(json&& v) {
    if (levels_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Level& top = levels_.back();
    if (top.object) {
      json& slot = (*top.value)[top.key];
      slot = std::move(v);
      return &slot;
    }
    top.value->push_back(std::move(v));
    ++top.index;
    return &top.value->back();
  }
  template <class T>
  bool add(T&& v) {
    place(json(std::forward<T>(v)));
    return true;
  }
  bool open(json&& container, bool object) {
    if (static_cast<int>(levels_.size()) >= kMaxJsonDepth) {
      throw LoadError(name_ + ": key '" + current_path() + "': nested deeper than " + std::to_string(kMaxJsonDepth) +
                      " levels (no format has more than six)");
    }
    json* v = place(std::move(container));
    // An array's index was advanced by place(); while the element is open the
    // path names it, so step back to its own index.
    if (!levels_.empty() && !levels_.back().object) --levels_.back().index;
    levels_.push_back(Level{v, object, std::string()});
    return true;
  }
  bool close() {
    levels_.pop_back();
    if (!levels_.empty() && !levels_.back().object) ++levels_.back().index;
    return true;
  }

  std::string name_;
  json root_;
  std::vector<Level> levels_;
};

}  // namespace

std::string read_regular_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO without a writer must not wait for one.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw LoadError(path + ": cannot open the file (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string kind = file_kind(st.st_mode);
    ::close(fd);
    throw LoadError(path + ": not a regular file (" + kind + ")");
  }
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw LoadError(path + ": cannot read the file (" + std::strerror(err) + ")");
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

nlohmann::json parse_json_text(const std::string& text, const std::string& name) {
  StrictBuilder builder(name);
  nlohmann::json::sax_parse(text, &builder);
  return std::move(builder.result());
}

nlohmann::json read_json_file(const std::string& path) { return parse_json_text(read_regular_file(path), path); }

std::string printable(const std::string& s) {
  // dump() escapes control characters; invalid UTF-8 (only possible from
  // outside a parsed file) is replaced rather than thrown about.
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string integer_range_text(std::int64_t lo, std::int64_t hi) {
  auto text = [](std::int64_t v) -> std::string {
    if (v == std::numeric_limits<std::int64_t>::max()) return "2^63 - 1";
    if (v == std::numeric_limits<std::int64_t>::min()) return "-2^63";
    if (v == std::numeric_limits<std::int32_t>::max()) return "2^31 - 1";
    return std::to_string(v);
  };
  return text(lo) + " .. " + text(hi);
}

void check_name(const std::string& value, const std::string& file, const std::string& key_path) {
  const std::size_t max_bytes = static_cast<std::size_t>(kNameLength - 1);
  if (value.empty()) throw LoadError(file + ": key '" + key_path + "': expected a name of at least one character");
  for (unsigned char c : value) {
    if (c < 0x20 || c == 0x7f) {
      throw LoadError(file + ": key '" + key_path + "': expected a name without control characters, got " +
                      printable(value));
    }
  }
  if (value.size() > max_bytes) {
    std::size_t characters = 0;
    for (unsigned char c : value) characters += (c & 0xc0) != 0x80 ? 1 : 0;
    throw CapacityError(file + ": key '" + key_path + "': a name of at most " + std::to_string(max_bytes) +
                        " bytes of UTF-8 (kNameLength - 1); " + printable(value) + " has " +
                        std::to_string(value.size()) + " bytes (" + std::to_string(characters) + " characters)");
  }
}

JsonObject::JsonObject(const nlohmann::json& j, std::string file, std::string where)
    : j_(j), file_(std::move(file)), where_(std::move(where)) {
  if (!j_.is_object()) {
    throw LoadError(file_ + ": " + (where_.empty() ? std::string("the top level") : "key '" + where_ + "'") +
                    ": expected a JSON object, got " + j_.type_name());
  }
}

std::string JsonObject::path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

void JsonObject::fail(const std::string& key, const std::string& expected) const {
  throw LoadError(file_ + ": key '" + path(key) + "': expected " + expected);
}

void JsonObject::fail_capacity(const std::string& key, const std::string& expected) const {
  throw CapacityError(file_ + ": key '" + path(key) + "': expected " + expected);
}

bool JsonObject::has(const std::string& key) const { return j_.contains(key); }

const nlohmann::json& JsonObject::at(const std::string& key) {
  used_.insert(key);
  if (!j_.contains(key)) fail(key, "a value (the key is required)");
  return j_.at(key);
}

const nlohmann::json* JsonObject::find(const std::string& key) {
  used_.insert(key);
  auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

JsonObject JsonObject::object(const std::string& key) { return JsonObject(at(key), file_, path(key)); }

double JsonObject::number(const std::string& key) {
  const auto& v = at(key);
  if (!v.is_number()) fail(key, std::string("a number, got ") + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "a finite number");
  return x;
}

double JsonObject::number_or(const std::string& key, double fallback) {
  return find(key) == nullptr ? fallback : number(key);
}

std::int64_t JsonObject::integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
  const auto& v = at(key);
  const std::string expected = "an integer in " + integer_range_text(lo, hi);
  if (!v.is_number_integer()) {
    // A literal beyond 64 bits is read as a double: say so rather than print it as one.
    const bool integral_float = v.is_number_float() && std::isfinite(v.get<double>()) &&
                                std::floor(v.get<double>()) == v.get<double>();
    fail(key, expected + ", got " + (integral_float ? "an integer beyond 64 bits" : v.dump()));
  }
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) ||
        static_cast<std::int64_t>(u) > hi || static_cast<std::int64_t>(u) < lo) {
      fail(key, expected + ", got " + v.dump());
    }
    return static_cast<std::int64_t>(u);
  }
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo || x > hi) fail(key, expected + ", got " + v.dump());
  return x;
}

std::int64_t JsonObject::integer_or(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) {
  return find(key) == nullptr ? fallback : integer(key, lo, hi);
}

bool JsonObject::boolean_or(const std::string& key, bool fallback) {
  const auto* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) fail(key, std::string("true or false, got ") + v->dump());
  return v->get<bool>();
}

std::string JsonObject::string(const std::string& key) {
  const auto& v = at(key);
  if (!v.is_string()) fail(key, std::string("a string, got ") + v.type_name());
  return v.get<std::string>();
}

std::string JsonObject::string_or(const std::string& key, const std::string& fallback) {
  return find(key) == nullptr ? fallback : string(key);
}

std::vector<double> as_numbers(const nlohmann::json& j, const std::string& file, const std::string& where,
                               std::size_t expected_size) {
  auto fail = [&](const std::string& expected) -> void {
    throw LoadError(file + ": key '" + where + "': expected " + expected);
  };
  if (!j.is_array()) fail(std::string("an array of numbers, got ") + j.type_name());
  if (expected_size != kAnySize && j.size() != expected_size) {
    fail("an array of " + std::to_string(expected_size) + " numbers, got " + std::to_string(j.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) fail("numbers only; element " + std::to_string(i) + " is " + j[i].type_name());
    const double x = j[i].get<double>();
    if (!std::isfinite(x)) fail("finite numbers; element " + std::to_string(i) + " is not");
    out.push_back(x);
  }
  return out;
}

std::vector<double> JsonObject::numbers(const std::string& key, std::size_t expected_size) {
  return as_numbers(at(key), file_, path(key), expected_size);
}

void JsonObject::reject_unknown_keys() const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (used_.count(it.key()) == 0) {
      const std::string key = printable(it.key());  // a hostile key may hold control characters
      throw LoadError(file_ + ": key '" + path(key.substr(1, key.size() - 2)) +
                      "': unknown key (a typo? it is not part of the format)");
    }
  }
}

}  // namespace handplan::io
