// Strict reading of JSON files for the loaders: every error names the file,
// the key (as a JSON path) and what was expected; keys nobody asked for are an
// error too (a typo must not be silently ignored), and so is a key given twice
// in one object (the second value must not silently replace the first), a
// number literal no double holds (1e309), or an integer outside the range its
// key documents (never wrapped or clamped).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace handplan::io {

// Thrown by the loaders (host only); the programs turn it into exit code 2.
class LoadError : public std::runtime_error {
 public:
  explicit LoadError(const std::string& what) : std::runtime_error(what) {}
};

// An input beyond a compiled capacity (capacities.hpp): more obstacles than
// kMaxObstacles, a name longer than kNameLength - 1 bytes, ... The programs
// turn it into exit code 3, as a planner's capacity_exhausted.
class CapacityError : public LoadError {
 public:
  explicit CapacityError(const std::string& what) : LoadError(what) {}
};

// Objects and arrays nested deeper than this are an error: no format has more
// than six levels, and a bounded depth keeps hostile files cheap.
inline constexpr int kMaxJsonDepth = 64;

// Reads and parses a JSON file. Only regular files are read: a directory, a
// FIFO or a device is refused without blocking (the file is opened with
// O_NONBLOCK and its type checked before any read). LoadError naming the file
// (and the line and column, or the key) on failure.
nlohmann::json read_json_file(const std::string& path);
// The same for text in memory; `name` stands for the file in messages.
nlohmann::json parse_json_text(const std::string& text, const std::string& name);

// Reads a whole regular file (the same refusals as read_json_file).
std::string read_regular_file(const std::string& path);

// A string as it is printed (quoted) in messages: JSON-escaped, so control characters
// in a hostile file cannot reach the terminal raw.
std::string printable(const std::string& s);

// "0 .. 2^63 - 1": an integer range as messages and --help print it (powers
// of two named, so no 19-digit bound is printed).
std::string integer_range_text(std::int64_t lo, std::int64_t hi);

inline constexpr std::size_t kAnySize = std::numeric_limits<std::size_t>::max();

class JsonObject {
 public:
  // `where` is the JSON path of this object, e.g. "obstacles[2]".
  JsonObject(const nlohmann::json& j, std::string file, std::string where);

  bool has(const std::string& key) const;
  const nlohmann::json& at(const std::string& key);              // required
  const nlohmann::json* find(const std::string& key);            // optional
  JsonObject object(const std::string& key);                     // required sub-object
  double number(const std::string& key);                         // finite
  double number_or(const std::string& key, double fallback);
  // An integer literal (no fraction, no exponent) in [lo, hi].
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi);
  std::int64_t integer_or(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  std::vector<double> numbers(const std::string& key, std::size_t expected_size = kAnySize);
  // Throws for keys that were not read by any accessor above.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;
  // The same, as a CapacityError (exit 3): `expected` names the capacity.
  [[noreturn]] void fail_capacity(const std::string& key, const std::string& expected) const;
  std::string path(const std::string& key) const;
  const std::string& file() const { return file_; }
  const nlohmann::json& json() const { return j_; }

 private:
  const nlohmann::json& j_;
  std::string file_;
  std::string where_;
  std::set<std::string> used_;
};

// Elements of a JSON array as finite numbers; `where` names it in errors.
// expected_size kAnySize: any length.
std::vector<double> as_numbers(const nlohmann::json& j, const std::string& file, const std::string& where,
                               std::size_t expected_size = kAnySize);

// A name for the core's FixedName<kNameLength>: 1 to kNameLength - 1 bytes of
// UTF-8 (more is a CapacityError), no control characters.
void check_name(const std::string& value, const std::string& file, const std::string& key_path);

}  // namespace handplan::io
