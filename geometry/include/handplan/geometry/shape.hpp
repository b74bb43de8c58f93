// Collision shapes. Each lives in its own frame (Shape::local places it in its
// parent: a robot link frame, or the world for obstacles). Capsules and
// cylinders lie along their local z axis; half_length is half the straight part.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/geometry/types.hpp"

namespace handplan {

enum class ShapeType : std::uint8_t { Sphere, Capsule, Cylinder, Box, Convex };

constexpr const char* shape_type_name(ShapeType t) noexcept {
  switch (t) {
    case ShapeType::Sphere: return "sphere";
    case ShapeType::Capsule: return "capsule";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Box: return "box";
    case ShapeType::Convex: return "convex";
  }
  return "unknown";
}

struct Shape {
  ShapeType type = ShapeType::Sphere;
  double radius = 0.0;                 // sphere, capsule, cylinder
  double half_length = 0.0;            // capsule, cylinder
  Vec3 half_extents = Vec3::Zero();    // box
  int vertex_count = 0;                // convex: vertices in the shape frame
  std::array<Vec3, kMaxHullVertices> vertices{};
  Pose local;                          // shape frame in its parent frame
  // A convex hull's vertex centroid and the radius around it, filled by
  // finalize_shape() once the vertices are set (the narrow phase needs both on
  // every call); radius < 0: not computed, derived on each call instead.
  Vec3 hull_center = Vec3::Zero();
  double hull_radius = -1.0;
  // The radius of a ball around hull_center inside the hull, also filled by
  // finalize_shape() (0: none, e.g. a flat hull): the narrow phase's proof of
  // contact (inner_ball).
  double hull_inner_radius = 0.0;
  // The hull's vertices again, one array per coordinate, also filled by
  // finalize_shape(): the separating-axis proof's support loop reads them two
  // at a time (SSE2 / NEON). soa_count != vertex_count: not filled, the loop
  // reads `vertices` instead (same result, bit for bit).
  int soa_count = 0;
  std::array<double, kMaxHullVertices> soa_x{}, soa_y{}, soa_z{};
};

// Precomputes what the narrow phase derives from a shape's vertices. Call it
// after filling a convex shape (the loaders do); harmless for other types.
void finalize_shape(Shape& shape) noexcept;

}  // namespace handplan
