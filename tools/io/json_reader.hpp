// Strict reading of JSON objects for the loaders: every error names the file,
// the key (as a JSON path) and what was expected; keys nobody asked for are an
// error too (a typo must not be silently ignored).
#pragma once

#include <nlohmann/json.hpp>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace handplan::io {

// Thrown by the loaders (host only); the CLI turns it into exit code 2.
class LoadError : public std::runtime_error {
 public:
  explicit LoadError(const std::string& what) : std::runtime_error(what) {}
};

// Parse a JSON file; LoadError naming the file (and line/column) on failure.
nlohmann::json read_json_file(const std::string& path);

class JsonObject {
 public:
  // `where` is the JSON path of this object, e.g. "obstacles[2]".
  JsonObject(const nlohmann::json& j, std::string file, std::string where);

  bool has(const std::string& key) const;
  const nlohmann::json& at(const std::string& key);              // required
  const nlohmann::json* find(const std::string& key);            // optional
  JsonObject object(const std::string& key);                     // required sub-object
  double number(const std::string& key);
  double number_or(const std::string& key, double fallback);
  long integer(const std::string& key);
  long integer_or(const std::string& key, long fallback);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  std::vector<double> numbers(const std::string& key, std::size_t expected_size = 0);
  // Throws for keys that were not read by any accessor above.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;
  std::string path(const std::string& key) const;
  const std::string& file() const { return file_; }
  const nlohmann::json& json() const { return j_; }

 private:
  const nlohmann::json& j_;
  std::string file_;
  std::string where_;
  std::set<std::string> used_;
};

// Elements of a JSON array as numbers; `what` names it in errors.
std::vector<double> as_numbers(const nlohmann::json& j, const std::string& file, const std::string& where,
                               std::size_t expected_size = 0);

}  // namespace handplan::io
