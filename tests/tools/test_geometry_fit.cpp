// Collision geometry fitted to the SAH meshes: the fit tool's pieces on
// synthetic input with known answers, and the committed
// config/robots/sah_hand_geometry.json against the real meshes (when the
// read-only reference data is there). "Outside by more than 2 mm" is decided
// by the geometry module's narrow phase (a 2 mm sphere against the hull), not
// by the fitting code.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "handplan/geometry/collision.hpp"
#include "mesh_fit.hpp"
#include "test_support.hpp"

using namespace handplan;
namespace mf = handplan::mesh_fit;

namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-6) v = Vec3(g(rng), g(rng), g(rng));
  return v.normalized();
}

Mat3 random_rotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  return axis_angle(random_unit(rng), angle(rng));
}

// The 8 corners of a box of half extents h, rotated and moved.
std::vector<Vec3> box_corners(const Vec3& h, const Pose& pose) {
  std::vector<Vec3> c;
  for (int i = 0; i < 8; ++i)
    c.push_back(pose.apply(Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z())));
  return c;
}

// Distance from q (box frame) to the box: the closed form, independent of the hull code.
double box_distance(const Vec3& q, const Vec3& h) { return (q.cwiseAbs() - h).cwiseMax(0.0).norm(); }

double segment_distance(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = d.squaredNorm() > 0.0 ? std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * d - q).norm();
}

// A box as 12 triangles (for the splitter).
mf::Mesh box_mesh(const Vec3& h) {
  mf::Mesh m;
  m.vertices = box_corners(h, Pose{});
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  m.vertex_lists = 1;
  return m;
}

Shape convex_shape(const std::vector<Vec3>& vertices) {
  Shape s;
  s.type = ShapeType::Convex;
  REQUIRE(vertices.size() <= static_cast<std::size_t>(kMaxHullVertices));
  s.vertex_count = static_cast<int>(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) s.vertices[i] = vertices[i];
  finalize_shape(s);
  return s;
}

// True when the sphere of radius r at p touches the convex shape (the geometry module decides).
bool within_of(const Shape& hull, const Vec3& p, double r) {
  Shape ball;
  ball.type = ShapeType::Sphere;
  ball.radius = r;
  PlacedShape a{&ball, Pose{Mat3::Identity(), p}, 0.0};
  PlacedShape b{&hull, Pose{}, 0.0};
  return shapes_intersect(a, b);
}

Vec3 to_vec3(const nlohmann::json& j) {
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 3);
  return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

std::string geometry_path() { return test::source_dir() + "/config/robots/sah_hand_geometry.json"; }

}  // namespace

// ---- the Inventor reader ----------------------------------------------------------

TEST_CASE("iv reader: vertex lists, triangle strips per list, DEF/USE, refused transforms") {
  const std::string text =
      "#Inventor V2.1 ascii\n"
      "DEF root Separator {\n"
      "  DEF +0 ShapeHints { vertexOrdering COUNTERCLOCKWISE }\n"
      "  IndexedTriangleStripSet { vertexProperty VertexProperty {\n"
      "      vertex [ 0 0 0, 1 0 0, 0 1 0,\n 1 1 0 ]  # a comment [ 9 9 9 ]\n"
      "      normal [ 0 0 1, 0 0 1, 0 0 1, 0 0 1 ] }\n"
      "    coordIndex [ 0, 1, 2, 3, -1 ] }\n"
      "  USE +0\n"
      "  IndexedTriangleStripSet { vertexProperty VertexProperty { vertex [ 5 5 5, 6 5 5, 5 6 5 ] }\n"
      "    coordIndex [ 0, 1, 2, -1 ] }\n"
      "}\n";
  std::istringstream in(text);
  const mf::Mesh m = mf::parse_iv_mesh(in, "synthetic");
  CHECK(m.vertex_lists == 2);
  REQUIRE(m.vertices.size() == 7);
  CHECK(m.vertices[3] == Vec3(1, 1, 0));
  CHECK(m.vertices[4] == Vec3(5, 5, 5));
  // Strip 0 1 2 3 gives (0 1 2) and, with the orientation flipped, (2 1 3);
  // the second list's strip is offset by the first list's 4 vertices.
  REQUIRE(m.triangles.size() == 3);
  CHECK(m.triangles[0] == std::array<int, 3>{0, 1, 2});
  CHECK(m.triangles[1] == std::array<int, 3>{2, 1, 3});
  CHECK(m.triangles[2] == std::array<int, 3>{4, 5, 6});

  for (const char* bad : {"Separator { Translation { translation 1 0 0 } VertexProperty { vertex [ 0 0 0 ] } }",
                          "Separator { VertexProperty { vertex [ 0 0 0, 1 ] } }",
                          "Separator { VertexProperty { vertex [ 0 0 0 ] } coordIndex [ 0, 1, 2, -1 ] }",
                          "Separator { USE nothing }"}) {
    std::istringstream b(bad);
    CHECK_THROWS_AS(mf::parse_iv_mesh(b, "bad"), std::runtime_error);
  }
}

TEST_CASE("iv placements: Inventor transform order, Separator scoping, mm to m") {
  const std::string text =
      "#Inventor V2.1 ascii\n"
      "DEF root Separator {\n"
      "  Material { diffuseColor 1 0 1 }\n"
      "  Separator {\n"
      "    Rotation { rotation 0 1 0  1.5707963267948966 }\n"
      "    Translation { translation 0 0 250 }\n"
      "    Rotation { rotation -0 -0 -1  1.5707963267948966 }\n"
      "    File { name \"inner.iv\" }\n"
      "  }\n"
      "  Translation { translation 0 125 0 }\n"
      "  File { name \"outer.iv\" }\n"
      "}\n";
  std::istringstream in(text);
  const std::vector<mf::FilePlacement> p = mf::parse_iv_placements(in, "synthetic", 1e-3);
  REQUIRE(p.size() == 2);
  CHECK(p[0].file == "inner.iv");
  CHECK(p[1].file == "outer.iv");
  // v -> R_y(90) (T(0,0,250) (R_-z(90) v)), worked by hand: (x, y, z) -> (z + 250, -x, -y) mm.
  const Vec3 v(0.010, 0.020, 0.030);
  const Vec3 expect(0.030 + 0.250, -0.010, -0.020);
  CHECK((p[0].pose.apply(v) - expect).norm() < 1e-12);
  // The Separator's transforms do not leak out of it.
  CHECK((p[1].pose.apply(v) - (v + Vec3(0, 0.125, 0))).norm() < 1e-12);
}

// ---- hulls and distances -------------------------------------------------------------

TEST_CASE("convex hull of a box with points inside and on its faces is its 8 corners") {
  std::mt19937_64 rng(test::sweep_seed(11));
  const int n = test::sweep_count(20);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.005, 0.2);
  for (int c = 0; c < n; ++c) {
    const Vec3 h(size(rng), size(rng), size(rng));
    const Pose pose{random_rotation(rng), Vec3(unit(rng), unit(rng), unit(rng)) * 0.5};
    std::vector<Vec3> pts = box_corners(h, pose);
    const std::vector<Vec3> corners = pts;
    for (int i = 0; i < 300; ++i) {
      Vec3 q(unit(rng) * h.x(), unit(rng) * h.y(), unit(rng) * h.z());
      if (i % 2 == 0) q[i % 3] = (i % 4 == 0 ? 1.0 : -1.0) * h[i % 3];  // on a face
      pts.push_back(pose.apply(q));
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    const mf::Polytope hull = mf::convex_hull(pts);
    CHECK(mf::is_closed(hull));
    CHECK(mf::max_plane_violation(hull, pts) <= 1e-9 * (1.0 + h.maxCoeff()));
    CHECK(std::abs(mf::volume(hull) - 8.0 * h.x() * h.y() * h.z()) <= 1e-9 * 8.0 * h.prod() + 1e-15);
    REQUIRE(hull.vertices.size() == 8);
    for (const Vec3& v : hull.vertices) {
      double nearest = 1e9;
      for (const Vec3& k : corners) nearest = std::min(nearest, (v - k).norm());
      CHECK(nearest < 1e-12);
    }
  }
}

TEST_CASE("convex hull of random clouds: closed, convex, holds every point, Euler's formula") {
  std::mt19937_64 rng(test::sweep_seed(12));
  const int n = test::sweep_count(20);
  std::uniform_int_distribution<int> count(4, 3000);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int c = 0; c < n; ++c) {
    std::vector<Vec3> pts;
    const int m = count(rng);
    const bool on_sphere = c % 2 == 0;  // many hull vertices, or few
    for (int i = 0; i < m; ++i) pts.push_back(random_unit(rng) * (on_sphere ? 0.05 : 0.05 * std::cbrt(unit(rng))));
    if (m < 4) continue;
    const mf::Polytope hull = mf::convex_hull(pts);
    CHECK(mf::is_closed(hull));
    CHECK(mf::max_plane_violation(hull, pts) <= 1e-10);
    // V - E + F = 2 for a closed triangulated sphere: E = 3F/2.
    const long long v = static_cast<long long>(hull.vertices.size());
    const long long f = static_cast<long long>(hull.faces.size());
    CHECK(2 * v - f == 4);
    CHECK(mf::volume(hull) > 0.0);
    CHECK(mf::volume(hull) <= 4.0 / 3.0 * M_PI * 0.05 * 0.05 * 0.05);
  }
}

TEST_CASE("distance_outside is the Euclidean distance to a box (faces, edges, corners, inside)") {
  std::mt19937_64 rng(test::sweep_seed(13));
  const int n = test::sweep_count(20);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.01, 0.1);
  for (int c = 0; c < n; ++c) {
    const Vec3 h(size(rng), size(rng), size(rng));
    const Pose pose{random_rotation(rng), Vec3(unit(rng), unit(rng), unit(rng)) * 0.1};
    const mf::Polytope hull = mf::convex_hull(box_corners(h, pose));
    for (int i = 0; i < 200; ++i) {
      const Vec3 q(unit(rng) * 2.0 * h.x(), unit(rng) * 2.0 * h.y(), unit(rng) * 2.0 * h.z());
      CHECK(mf::distance_outside(hull, pose.apply(q)) == doctest::Approx(box_distance(q, h)).epsilon(1e-9));
    }
  }
}

TEST_CASE("solid_hull: a flat set is a value with its reason, a solid one is convex_hull's hull") {
  std::mt19937_64 rng(test::sweep_seed(16));
  const int n = test::sweep_count(20);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < n; ++c) {
    const Pose pose{random_rotation(rng), Vec3(unit(rng), unit(rng), unit(rng)) * 0.1};
    std::vector<Vec3> plane, line, point;
    for (int i = 0; i < 50; ++i) {
      plane.push_back(pose.apply(Vec3(unit(rng), unit(rng), 0.0) * 0.05));
      line.push_back(pose.apply(Vec3(unit(rng), 0.0, 0.0) * 0.05));
      point.push_back(pose.t);
    }
    const std::vector<std::pair<std::vector<Vec3>, std::string>> flat{
        {std::vector<Vec3>(plane.begin(), plane.begin() + 3), "fewer than 4"},
        {plane, "coplanar"},
        {line, "collinear"},
        {point, "coincide"}};
    for (const auto& [pts, reason] : flat) {
      std::string why;
      CHECK_FALSE(mf::solid_hull(pts, &why).has_value());
      CHECK_MESSAGE(why.find(reason) != std::string::npos, why);
      CHECK_THROWS_AS(mf::convex_hull(pts), std::runtime_error);
    }
    std::vector<Vec3> solid = plane;
    solid.push_back(pose.apply(Vec3(unit(rng), unit(rng), 0.02 + 0.02 * std::abs(unit(rng)))));
    std::string why;
    const std::optional<mf::Polytope> h = mf::solid_hull(solid, &why);
    REQUIRE(h.has_value());
    CHECK(why.empty());
    const mf::Polytope expect = mf::convex_hull(solid);
    CHECK(h->vertices == expect.vertices);
    CHECK(h->faces == expect.faces);
    CHECK(mf::is_closed(*h));
  }
}

// ---- reduction ----------------------------------------------------------------------

TEST_CASE("reduce_hull: a densely sampled box reduces to its 8 corners") {
  std::mt19937_64 rng(test::sweep_seed(14));
  const Vec3 h(0.03, 0.02, 0.01);
  std::vector<Vec3> pts = box_corners(h, Pose{});
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Vec3 q(unit(rng) * h.x(), unit(rng) * h.y(), unit(rng) * h.z());
    q[i % 3] = (i % 2 ? 1.0 : -1.0) * h[i % 3];
    pts.push_back(q);
  }
  const mf::ReducedHull r = mf::reduce_hull(pts, 40, 1e-3);
  CHECK(r.within_tolerance);
  CHECK(r.max_outside <= 1e-12);
  CHECK(r.vertices.size() == 8);
  for (const Vec3& v : r.vertices) CHECK(box_distance(v, h) < 1e-12);
}

TEST_CASE("reduce_hull: a cylinder needs about the polygon the tolerance allows, and holds it") {
  std::mt19937_64 rng(test::sweep_seed(15));
  const int n = test::sweep_count(6);
  std::uniform_real_distribution<double> radius(0.01, 0.03), tol(0.0005, 0.0018);
  for (int c = 0; c < n; ++c) {
    const double r = radius(rng), t = tol(rng), half = 0.02;
    const Pose pose{random_rotation(rng), Vec3(0.01, -0.02, 0.03)};
    std::vector<Vec3> pts;
    const int around = 180;
    for (int k = 0; k < around; ++k)
      for (double z : {-half, 0.0, half}) {
        const double a = 2.0 * M_PI * k / around;
        pts.push_back(pose.apply(Vec3(r * std::cos(a), r * std::sin(a), z)));
      }
    const mf::ReducedHull red = mf::reduce_hull(pts, 48, t);
    REQUIRE(red.within_tolerance);
    // Independent check: a ring point's distance to the reduced hull is at
    // least its distance to the hull's projection on the ring plane, a polygon
    // inscribed in the circle: every sampled angle must be within t of it.
    std::vector<double> angles;
    for (const Vec3& v : red.vertices) {
      const Vec3 l = pose.inverse().apply(v);
      CHECK(std::abs(std::hypot(l.x(), l.y()) - r) < 1e-12);  // kept vertices are input points
      angles.push_back(std::atan2(l.y(), l.x()));
    }
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
                 angles.end());
    // A polygon inscribed in the circle with max sagitta t needs at least pi / acos(1 - t / r) vertices.
    const double min_sides = M_PI / std::acos(1.0 - t / r);
    CHECK(static_cast<double>(angles.size()) >= std::floor(min_sides));
    for (std::size_t i = 0; i < angles.size(); ++i) {
      const double gap = (i + 1 < angles.size() ? angles[i + 1] : angles[0] + 2.0 * M_PI) - angles[i];
      CHECK(r * (1.0 - std::cos(gap / 2.0)) <= t + 1e-12);  // the sagitta of each side
    }
    // Two rings of the minimal polygon would do. The reduction is a heuristic
    // (greedy, pruning, relocation; at most 1.56 times that in 500 random
    // cases, pure farthest-point insertion up to 1.72): allow it 1.7 times.
    const double ratio = static_cast<double>(red.vertices.size()) / (2.0 * std::ceil(min_sides));
    INFO("vertices " << red.vertices.size() << ", minimal polygon " << min_sides);
    CHECK(ratio <= 1.7);
  }
}

// ---- capsules -----------------------------------------------------------------------

TEST_CASE("bounding capsule: a sampled cylinder's capsule has its radius and axis and holds it") {
  std::mt19937_64 rng(test::sweep_seed(16));
  const int n = test::sweep_count(10);
  std::uniform_real_distribution<double> radius(0.005, 0.03), length(0.0, 0.08);
  for (int c = 0; c < n; ++c) {
    const double r = radius(rng), len = length(rng);
    const Pose pose{random_rotation(rng), Vec3(0.1, 0.2, -0.1)};
    std::vector<Vec3> pts;
    for (int k = 0; k < 64; ++k)
      for (double z : {-len / 2.0, len / 2.0}) {
        const double a = 2.0 * M_PI * k / 64.0;
        pts.push_back(pose.apply(Vec3(r * std::cos(a), r * std::sin(a), z)));
      }
    const mf::Capsule cap = mf::bounding_capsule(pts);
    for (const Vec3& p : pts) CHECK(segment_distance(p, cap.p0, cap.p1) <= cap.radius * (1.0 + 1e-12));
    // No capsule thinner than the rims holds them; the one along the axis is optimal.
    CHECK(cap.radius >= r * (1.0 - 1e-9));
    const double best = M_PI * r * r * len + 4.0 / 3.0 * M_PI * r * r * r;
    CHECK(mf::capsule_volume(cap) <= best * (1.0 + 1e-3));
  }
}

TEST_CASE("bounding capsule holds random clouds") {
  std::mt19937_64 rng(test::sweep_seed(17));
  const int n = test::sweep_count(20);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < n; ++c) {
    const Vec3 scale(0.08 * std::abs(unit(rng)) + 0.001, 0.03 * std::abs(unit(rng)) + 0.001, 0.01);
    std::vector<Vec3> pts;
    for (int i = 0; i < 40; ++i) pts.push_back(Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(scale));
    const mf::Capsule cap = mf::bounding_capsule(pts);
    for (const Vec3& p : pts) CHECK(segment_distance(p, cap.p0, cap.p1) <= cap.radius * (1.0 + 1e-12));
  }
}

// ---- splitting ----------------------------------------------------------------------

TEST_CASE("split_by_plane: parts of a box are boxes whose hulls cover every triangle") {
  std::mt19937_64 rng(test::sweep_seed(18));
  const Vec3 h(0.04, 0.02, 0.01);
  const mf::Mesh box = box_mesh(h);
  const int n = test::sweep_count(10);
  std::uniform_real_distribution<double> unit(0.0, 1.0), cut(-0.8, 0.8);
  for (int c = 0; c < n; ++c) {
    const Vec3 normal = random_unit(rng);
    const double offset = cut(rng) * (normal.cwiseAbs().dot(h));
    const mf::Split s = mf::split_by_plane(box, normal, offset);
    const mf::Polytope below = mf::convex_hull(s.below.vertices), above = mf::convex_hull(s.above.vertices);
    CHECK(mf::volume(below) + mf::volume(above) == doctest::Approx(8.0 * h.prod()).epsilon(1e-9));
    for (const Vec3& v : s.below.vertices) CHECK(normal.dot(v) - offset <= 1e-12);
    for (const Vec3& v : s.above.vertices) CHECK(normal.dot(v) - offset >= -1e-12);
    for (int i = 0; i < 500; ++i) {  // random surface points
      const auto& tri = box.triangles[static_cast<std::size_t>(i) % box.triangles.size()];
      double a = unit(rng), b = unit(rng);
      if (a + b > 1.0) {
        a = 1.0 - a;
        b = 1.0 - b;
      }
      const Vec3 p = box.vertices[static_cast<std::size_t>(tri[0])] +
                     a * (box.vertices[static_cast<std::size_t>(tri[1])] - box.vertices[static_cast<std::size_t>(tri[0])]) +
                     b * (box.vertices[static_cast<std::size_t>(tri[2])] - box.vertices[static_cast<std::size_t>(tri[0])]);
      CHECK(std::min(mf::distance_outside(below, p), mf::distance_outside(above, p)) <= 1e-12);
    }
  }
}

// ---- the committed geometry against the real meshes -------------------------------------

TEST_CASE("sah_hand_geometry.json: format, budgets, capsules hold their hulls") {
  std::ifstream in(geometry_path());
  REQUIRE_MESSAGE(in.good(), geometry_path());
  const nlohmann::json geo = nlohmann::json::parse(in);
  CHECK(geo.at("format") == "handplan-geometry/1");
  const double tol_mm = geo.at("tolerance_mm").get<double>();
  CHECK(tol_mm < 2.0);
  const std::set<std::string> expected = {"SAH-finger-base", "SAH-finger-phaprox", "SAH-finger-phamed",
                                          "SAH-finger-phadist", "SAH-palm-right",    "SAH-thumb-base-right"};
  std::set<std::string> found;
  for (const auto& [name, pieces] : geo.at("meshes").items()) {
    found.insert(name);
    REQUIRE(pieces.is_array());
    REQUIRE(!pieces.empty());
    for (const auto& piece : pieces) {
      const auto& verts = piece.at("vertices");
      CHECK(verts.size() >= 4);
      CHECK(verts.size() <= static_cast<std::size_t>(kMaxHullVertices));
      CHECK(piece.at("max_outside_mm").get<double>() <= tol_mm);
      const Vec3 p0 = to_vec3(piece.at("capsule").at("p0")), p1 = to_vec3(piece.at("capsule").at("p1"));
      const double radius = piece.at("capsule").at("radius").get<double>();
      CHECK(radius > 0.0);
      CHECK(radius < 0.1);  // metres, not millimetres
      for (const auto& v : verts) CHECK_MESSAGE(segment_distance(to_vec3(v), p0, p1) <= radius, name);
    }
  }
  CHECK(found == expected);
}

TEST_CASE("sah_hand_geometry.json: no mesh vertex lies more than 2 mm outside its link's hulls") {
  const std::string shared = test::shared_dir();
  if (shared.empty()) {
    MESSAGE("skipped: the reference meshes (../shared/data/kautham-sah) are not there");
    return;
  }
  const std::string data = shared + "/data/kautham-sah";
  std::ifstream in(geometry_path());
  REQUIRE(in.good());
  const nlohmann::json geo = nlohmann::json::parse(in);

  // The palm mesh sits in the Palm link frame through arm.iv; check the parsed
  // placement against the transform worked by hand: (x, y, z) -> (z + 250, -x, -y) mm.
  std::map<std::string, Pose> placement;
  for (const mf::FilePlacement& p : mf::read_iv_placements(data + "/arm.iv", 1e-3)) placement[p.file] = p.pose;
  REQUIRE(placement.count("SAH-palm-right.iv") == 1);
  const Pose palm = placement["SAH-palm-right.iv"];
  const Vec3 probe(0.01, 0.02, 0.03);
  CHECK((palm.apply(probe) - Vec3(0.28, -0.01, -0.02)).norm() < 1e-5);  // arm.iv's first angle is 1.5707999 rad

  for (const auto& [name, pieces] : geo.at("meshes").items()) {
    CAPTURE(name);
    const std::string file = name + ".iv";
    const mf::Mesh raw = mf::read_iv_mesh(data + "/meshes/" + file);
    const Pose pose = placement.count(file) != 0 ? placement[file] : Pose{};
    std::vector<Shape> hulls;
    std::vector<double> recorded;  // max_outside_mm per piece
    for (const auto& piece : pieces) {
      std::vector<Vec3> verts;
      for (const auto& v : piece.at("vertices")) verts.push_back(to_vec3(v));
      hulls.push_back(convex_shape(verts));
      recorded.push_back(piece.at("max_outside_mm").get<double>());
    }
    if (name == "SAH-palm-right") {
      // Finger bases sit at X ~ 395..400 mm in the palm frame: the palm reaches just past them.
      double max_x = -1.0;
      for (const Vec3& v : raw.vertices) max_x = std::max(max_x, pose.apply(1e-3 * v).x());
      CHECK(max_x > 0.400);
      CHECK(max_x < 0.415);
    }
    int outside = 0;
    for (const Vec3& v_mm : raw.vertices) {
      const Vec3 v = pose.apply(1e-3 * v_mm);
      bool covered = false;
      for (const Shape& h : hulls) covered = covered || within_of(h, v, 0.002);
      if (!covered) ++outside;
    }
    CHECK(outside == 0);
    // A single piece covers its mesh within its recorded max_outside_mm (plus the printing's 0.5 um).
    if (hulls.size() == 1) {
      const double r = (recorded[0] + 0.002) * 1e-3;
      int beyond = 0;
      for (const Vec3& v_mm : raw.vertices) beyond += within_of(hulls[0], pose.apply(1e-3 * v_mm), r) ? 0 : 1;
      CHECK(beyond == 0);
    }
    // The check can fail: a point 2.1 mm beyond the hull's extreme vertex along any direction is not covered.
    std::mt19937_64 rng(test::sweep_seed(19));
    for (int i = 0; i < 20; ++i) {
      const Vec3 u = random_unit(rng);
      for (const Shape& h : hulls) {
        Vec3 far = h.vertices[0];
        for (int k = 1; k < h.vertex_count; ++k)
          if (u.dot(h.vertices[static_cast<std::size_t>(k)]) > u.dot(far)) far = h.vertices[static_cast<std::size_t>(k)];
        CHECK_FALSE(within_of(h, far + 0.0021 * u, 0.002));
      }
    }
  }
}
