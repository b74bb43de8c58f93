// Collision geometry fitted to triangle meshes (host tool code; allocates and
// throws std::runtime_error): an Open Inventor text reader for the Kautham SAH
// meshes, a 3-D convex hull (quickhull), exact point-to-polytope distance,
// greedy hull reduction to a vertex budget within a distance tolerance, the
// bounding capsule of a point set, and plane splitting of non-convex meshes.
// Used by tools/fit/fit_geometry.cpp and its tests.
#pragma once

#include <array>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "handplan/geometry/types.hpp"

namespace handplan::mesh_fit {

// ---- Open Inventor ------------------------------------------------------------

// Vertices and triangles of one .iv file, in the file's units. Every
// `vertex [...]` list is appended; `coordIndex` triangle strips (split at -1)
// index the list that precedes them.
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  int vertex_lists = 0;
};

// Reads a mesh file. Transform nodes (which this reader does not apply) and
// Coordinate3 nodes are refused with an error naming the file.
Mesh parse_iv_mesh(std::istream& in, const std::string& name);
Mesh read_iv_mesh(const std::string& path);

// Placement of each `File { name "..." }` node of a scene-graph file (like
// Kautham's arm.iv) in that file's root frame: Rotation and Translation nodes
// accumulate inside Separators as in Inventor (a later node acts first on the
// geometry). Lengths are scaled by `length_scale` (0.001 for mm -> m).
struct FilePlacement {
  std::string file;  // the name as written
  Pose pose;
};
std::vector<FilePlacement> parse_iv_placements(std::istream& in, const std::string& name, double length_scale);
std::vector<FilePlacement> read_iv_placements(const std::string& path, double length_scale);

// Scales and places every vertex: v -> pose.apply(scale * v).
Mesh transformed(const Mesh& mesh, double scale, const Pose& pose);

// ---- convex polytopes ---------------------------------------------------------

// A closed triangulated convex polytope: outward (counter-clockwise seen from
// outside) triangles indexing `vertices`.
struct Polytope {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
};

// Convex hull (quickhull). Points within ~1e-9 of the scale of the input from
// the hull are treated as on it. Throws for fewer than 4 points or a flat set.
Polytope convex_hull(const std::vector<Vec3>& points);

// The same hull, or nullopt (and in `why` the reason) when the points span no
// solid: fewer than 4, coincident, collinear or coplanar.
std::optional<Polytope> solid_hull(const std::vector<Vec3>& points, std::string* why = nullptr);

// Exact Euclidean distance from q to the polytope (0 inside or on it): the
// nearest boundary triangle when q is outside any face plane.
double distance_outside(const Polytope& hull, const Vec3& q);

double volume(const Polytope& hull);

// Largest |n.v - d| violation: how far any of `points` lies above any face
// plane of `hull` (<= 0 up to rounding for a correct hull of those points).
double max_plane_violation(const Polytope& hull, const std::vector<Vec3>& points);

// True when every directed edge has exactly one opposite edge (closed 2-manifold).
bool is_closed(const Polytope& hull);

// ---- hull reduction -----------------------------------------------------------

struct ReducedHull {
  std::vector<Vec3> vertices;  // a subset of the input points (the reduced hull's vertices)
  double max_outside = 0.0;    // largest distance of an input point outside conv(vertices)
  bool within_tolerance = false;
};

// Greedy reduction: starts from the extreme points along the principal axes,
// then repeatedly adds the point farthest outside the current reduced hull
// (exact distance) until every point is within `tolerance` of it, and finally
// drops vertices that are not needed to stay within it; with `exchange`, it
// then drops one vertex at a time and moves single vertices to neighbouring
// points until the tolerance holds again (fewer vertices, evener gaps). Stops
// (within_tolerance false) when more than `max_vertices` would be needed; the
// vertices returned then show how many it took (the growth stops at twice the
// budget).
ReducedHull reduce_hull(const std::vector<Vec3>& points, int max_vertices, double tolerance, bool exchange = true);

// Containing hull: `vertices` (at most as many as the reduced hull's) whose
// hull holds every one of `points`, made by moving each vertex of the reduced
// hull outward along its vertex normal (scaled so that every face at it moves
// out by at least t), t grown from the points' largest plane excess until
// none is outside (exact plane tests, after snapping to `quantum`).
struct ContainedHull {
  std::vector<Vec3> vertices;
  double margin = 0.0;       // m: how far the hull reaches beyond the points' own convex hull (exact, at its vertices)
  double offset = 0.0;       // m: the final t
};
ContainedHull contain_points(const std::vector<Vec3>& points, const std::vector<Vec3>& reduced, double quantum);

// ---- capsules -----------------------------------------------------------------

struct Capsule {
  Vec3 p0 = Vec3::Zero();
  Vec3 p1 = Vec3::Zero();
  double radius = 0.0;
};

double point_segment_distance(const Vec3& q, const Vec3& a, const Vec3& b);
double capsule_volume(const Capsule& c);

// Smallest capsule along a given axis direction that holds the points: the
// minimum enclosing circle of their projection, then the shortest segment.
Capsule bounding_capsule_along(const std::vector<Vec3>& points, const Vec3& axis);

// Capsule of least volume over the axis directions reached by a local search
// from the principal axes of the points and the `hint_axes`.
Capsule bounding_capsule(const std::vector<Vec3>& points, const std::vector<Vec3>& hint_axes = {});

// ---- splitting ----------------------------------------------------------------

// Cuts the mesh by the plane n.x = offset into the part below (n.x <= offset)
// and the part above. Triangles that cross the plane are clipped, so the two
// parts share the crossing points and the union of their hulls holds the whole
// surface; both parts are meshes again (they can be cut further).
struct Split {
  Vec3 normal = Vec3::UnitX();
  double offset = 0.0;
  Mesh below;
  Mesh above;
};
Split split_by_plane(const Mesh& mesh, const Vec3& normal, double offset);

// Candidate cuts: normals along the principal and coordinate axes; offsets at
// 5 %..95 % of the extent along them.
struct SplitChoice {
  Split split;
  double hull_volume_whole = 0.0;
  double hull_volume_parts = 0.0;
  int vertices_needed = 0;  // best_budget_split: the larger part's reduced-hull vertex count
  double gain() const { return 1.0 - hull_volume_parts / hull_volume_whole; }
};
// The cut that minimizes the total hull volume of the two parts (for loose hulls).
SplitChoice best_split(const Mesh& mesh);
// For a piece over the vertex budget: among the balanced cuts (30 %..70 %),
// the one with the fewest parts still over the budget, then the fewest
// reduced-hull vertices in its larger part (greedy reduction), then the least
// hull volume.
SplitChoice best_budget_split(const Mesh& mesh, int max_vertices, double tolerance);

// ---- the fit of one mesh ------------------------------------------------------

struct FitOptions {
  int max_vertices = 40;
  double tolerance = 1.5e-3;      // m
  int max_pieces = 1;             // convex pieces allowed per mesh
  double min_split_gain = 0.25;   // split a piece when that saves this fraction of its hull volume
  double quantum = 1e-6;          // output grid (m): vertices snapped, radii rounded up
  std::vector<Vec3> axis_hints;   // extra candidate capsule axes (e.g. the link's axis)
  // false: the reduced hull is inscribed (a subset of the mesh's hull
  // vertices; mesh points up to `tolerance` outside it). true: it is then
  // grown to contain every mesh point (contain_points), by a margin reported
  // per piece.
  bool contain = false;
};

struct FittedPiece {
  std::vector<Vec3> vertices;  // reduced hull, snapped to the quantum
  Capsule capsule;             // holds `vertices` (checked after rounding)
  double max_outside = 0.0;    // m, exact, over this piece's input points (0 with FitOptions::contain)
  double margin = 0.0;         // m, FitOptions::contain: how far the hull reaches beyond the points' hull
  int input_vertices = 0;      // mesh vertices (plus clipping points) of the piece
  int hull_vertices = 0;       // vertices of the piece's full convex hull
  double hull_volume = 0.0;    // m^3, full hull
  double reduced_volume = 0.0; // m^3, reduced hull
};

struct MeshFit {
  std::vector<FittedPiece> pieces;
  double unsplit_hull_volume = 0.0;  // m^3
  std::vector<std::string> notes;    // the split decisions, one line each
};

// Fits `mesh` (metres, link frame). A piece is cut in two (best_split) when
// that saves min_split_gain of its hull volume, or when its hull cannot be
// reduced to max_vertices within the tolerance, as long as max_pieces allows.
// Throws when the tolerance cannot be met.
MeshFit fit_mesh(const Mesh& mesh, const FitOptions& options);

}  // namespace handplan::mesh_fit
