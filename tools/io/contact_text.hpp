// Naming what a collision check hit, for messages and JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "handplan/geometry/collision_world.hpp"

namespace handplan {

// "index_distal vs bar (scene)", "thumb_distal vs index_medial (self)".
std::string contact_text(const CollisionWorld& world, const Contact& c);
// {"kind": "scene"|"self", "a": name, "b": name}, or null for no contact.
nlohmann::json contact_json(const CollisionWorld& world, const Contact& c);

}  // namespace handplan
