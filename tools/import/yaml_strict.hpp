// YAML files read strictly: yaml-cpp parses (its syntax errors become
// ImportError with the line), then every mapping is checked for duplicate
// keys, which yaml-cpp keeps silently (a lookup finds the first).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "import_error.hpp"

namespace handplan::import {

YAML::Node load_yaml_strict(const std::string& path);

// "line N" of a node (1-based), for messages.
std::string yaml_line(const YAML::Node& n);

}  // namespace handplan::import
