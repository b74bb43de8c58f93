#include "contact_text.hpp"

namespace handplan {

namespace {
std::string name_b(const CollisionWorld& world, const Contact& c) {
  if (c.kind == ContactKind::Scene) return world.scene().obstacles[static_cast<std::size_t>(c.b)].name.c_str();
  return world.robot().shapes[static_cast<std::size_t>(c.b)].name.c_str();
}
}  // namespace

std::string contact_text(const CollisionWorld& world, const Contact& c) {
  if (c.kind == ContactKind::None) return "no contact";
  return std::string(world.robot().shapes[static_cast<std::size_t>(c.a)].name.c_str()) + " vs " + name_b(world, c) +
         (c.kind == ContactKind::Scene ? " (scene)" : " (self)");
}

nlohmann::json contact_json(const CollisionWorld& world, const Contact& c) {
  if (c.kind == ContactKind::None) return nullptr;
  return {{"kind", c.kind == ContactKind::Scene ? "scene" : "self"},
          {"a", world.robot().shapes[static_cast<std::size_t>(c.a)].name.c_str()},
          {"b", name_b(world, c)}};
}

}  // namespace handplan
