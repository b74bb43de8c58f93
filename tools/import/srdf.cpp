#include "srdf.hpp"

#include <tinyxml2.h>

namespace handplan::import {
namespace {

std::string where(const std::string& path, const tinyxml2::XMLElement* e) {
  return path + ": line " + std::to_string(e->GetLineNum()) + ": <" + e->Name() + ">";
}

std::string required(const std::string& path, const tinyxml2::XMLElement* e, const char* attribute) {
  const char* v = e->Attribute(attribute);
  if (v == nullptr || *v == '\0') throw ImportError(where(path, e) + ": attribute '" + attribute + "' missing");
  return v;
}

}  // namespace

Srdf read_srdf(const std::string& path) {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLError err = doc.LoadFile(path.c_str());
  if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND || err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
    throw ImportError(path + ": cannot read the SRDF file");
  }
  if (err != tinyxml2::XML_SUCCESS) {
    throw ImportError(path + ": malformed SRDF (XML): line " + std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw ImportError(path + ": not an SRDF file: no <robot> element at the top");
  Srdf out;
  out.path = path;
  out.robot_name = robot->Attribute("name") != nullptr ? robot->Attribute("name") : "";
  for (const auto* g = robot->FirstChildElement("group"); g != nullptr; g = g->NextSiblingElement("group")) {
    SrdfGroup group;
    group.name = required(path, g, "name");
    group.line = g->GetLineNum();
    int chains = 0;
    for (const auto* c = g->FirstChildElement("chain"); c != nullptr; c = c->NextSiblingElement("chain")) {
      group.chain_base = required(path, c, "base_link");
      group.chain_tip = required(path, c, "tip_link");
      ++chains;
    }
    if (chains > 1) throw ImportError(where(path, g) + " '" + group.name + "': more than one <chain> in one group");
    group.has_chain = chains == 1;
    out.groups.push_back(group);
  }
  for (const auto* d = robot->FirstChildElement("disable_collisions"); d != nullptr;
       d = d->NextSiblingElement("disable_collisions")) {
    SrdfPair pair;
    pair.link1 = required(path, d, "link1");
    pair.link2 = required(path, d, "link2");
    pair.reason = d->Attribute("reason") != nullptr ? d->Attribute("reason") : "";
    pair.line = d->GetLineNum();
    out.disabled.push_back(pair);
  }
  return out;
}

}  // namespace handplan::import
