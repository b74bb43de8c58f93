#include "json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace handplan::io {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LoadError(path + ": cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw LoadError(path + ": not valid JSON: " + e.what());
  }
}

JsonObject::JsonObject(const nlohmann::json& j, std::string file, std::string where)
    : j_(j), file_(std::move(file)), where_(std::move(where)) {
  if (!j_.is_object()) {
    throw LoadError(file_ + ": " + (where_.empty() ? std::string("the top level") : where_) +
                    ": expected a JSON object, got " + j_.type_name());
  }
}

std::string JsonObject::path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

void JsonObject::fail(const std::string& key, const std::string& expected) const {
  throw LoadError(file_ + ": key '" + path(key) + "': expected " + expected);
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

long JsonObject::integer(const std::string& key) {
  const auto& v = at(key);
  if (!v.is_number_integer()) fail(key, std::string("an integer, got ") + v.dump());
  return v.get<long>();
}

long JsonObject::integer_or(const std::string& key, long fallback) {
  return find(key) == nullptr ? fallback : integer(key);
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
  if (expected_size != 0 && j.size() != expected_size) {
    fail("an array of " + std::to_string(expected_size) + " numbers, got " + std::to_string(j.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) fail("numbers only; element " + std::to_string(i) + " is " + j[i].dump());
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
      throw LoadError(file_ + ": key '" + path(it.key()) + "': unknown key (a typo? it is not part of the format)");
    }
  }
}

}  // namespace handplan::io
