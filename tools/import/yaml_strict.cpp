#include "yaml_strict.hpp"

#include <fstream>
#include <map>
#include <sstream>

namespace handplan::import {
namespace {

void check_duplicates(const YAML::Node& n, const std::string& path, const std::string& where) {
  if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
      const int line = it->first.Mark().line + 1;
      const std::string child = where.empty() ? key : where + "." + key;
      if (const auto s = seen.find(key); s != seen.end()) {
        throw ImportError(path + ": line " + std::to_string(line) + ": duplicate key '" + child + "' (first at line " +
                          std::to_string(s->second) + ")");
      }
      seen.emplace(key, line);
      check_duplicates(it->second, path, child);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) check_duplicates(n[i], path, where + "[" + std::to_string(i) + "]");
  }
}

}  // namespace

std::string yaml_line(const YAML::Node& n) { return "line " + std::to_string(n.Mark().line + 1); }

YAML::Node load_yaml_strict(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ImportError(path + ": cannot read the YAML file");
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ImportError(path + ": malformed YAML: line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ImportError(path + ": expected a YAML mapping at the top");
  check_duplicates(root, path, "");
  return root;
}

}  // namespace handplan::import
