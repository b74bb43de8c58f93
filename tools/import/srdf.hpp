// The few SRDF elements the URDF import uses (parsed with tinyxml2): the
// groups (and whether each is a single <chain>) and the <disable_collisions>
// pairs. Everything else in the file (group states, end effectors, virtual
// joints, passive joints) is not needed and is left alone.
#pragma once

#include <string>
#include <vector>

#include "import_error.hpp"

namespace handplan::import {

struct SrdfGroup {
  std::string name;
  int line = 0;
  bool has_chain = false;
  std::string chain_base, chain_tip;
};

struct SrdfPair {
  std::string link1, link2, reason;
  int line = 0;
};

struct Srdf {
  std::string path;
  std::string robot_name;
  std::vector<SrdfGroup> groups;
  std::vector<SrdfPair> disabled;
};

// ImportError (exit 2) for malformed XML or an element without the attributes
// it needs, naming the file, the line and the element.
Srdf read_srdf(const std::string& path);

}  // namespace handplan::import
