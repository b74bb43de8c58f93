// An independent reading of a URDF for the import tests: tinyxml2 (not
// urdfdom) and 4x4 homogeneous matrices composed by hand (not the core's
// kinematics), so that the importer's frames are checked against the URDF
// itself.
#pragma once

#include <tinyxml2.h>

#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace handplan::test {

using M4 = std::array<std::array<double, 4>, 4>;

inline M4 m4_identity() {
  M4 m{};
  for (int i = 0; i < 4; ++i) m[i][i] = 1.0;
  return m;
}
inline M4 m4_mul(const M4& a, const M4& b) {
  M4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
// URDF's origin: Trans(xyz) * Rz(yaw) * Ry(pitch) * Rx(roll), written out.
inline M4 m4_origin(const std::array<double, 3>& xyz, const std::array<double, 3>& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]), cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  M4 m = m4_identity();
  m[0][0] = cy * cp;
  m[0][1] = cy * sp * sr - sy * cr;
  m[0][2] = cy * sp * cr + sy * sr;
  m[1][0] = sy * cp;
  m[1][1] = sy * sp * sr + cy * cr;
  m[1][2] = sy * sp * cr - cy * sr;
  m[2][0] = -sp;
  m[2][1] = cp * sr;
  m[2][2] = cp * cr;
  for (int i = 0; i < 3; ++i) m[i][3] = xyz[static_cast<std::size_t>(i)];
  return m;
}
// Rodrigues' rotation about the unit axis u by angle a.
inline M4 m4_rotation(std::array<double, 3> u, double a) {
  const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (auto& x : u) x /= n;
  const double c = std::cos(a), s = std::sin(a), t = 1.0 - c;
  M4 m = m4_identity();
  m[0][0] = t * u[0] * u[0] + c;
  m[0][1] = t * u[0] * u[1] - s * u[2];
  m[0][2] = t * u[0] * u[2] + s * u[1];
  m[1][0] = t * u[0] * u[1] + s * u[2];
  m[1][1] = t * u[1] * u[1] + c;
  m[1][2] = t * u[1] * u[2] - s * u[0];
  m[2][0] = t * u[0] * u[2] - s * u[1];
  m[2][1] = t * u[1] * u[2] + s * u[0];
  m[2][2] = t * u[2] * u[2] + c;
  return m;
}
inline M4 m4_translation(std::array<double, 3> u, double x) {
  const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  M4 m = m4_identity();
  for (int i = 0; i < 3; ++i) m[i][3] = u[static_cast<std::size_t>(i)] / n * x;
  return m;
}

struct RefJoint {
  std::string name, type, parent, child;
  std::array<double, 3> xyz{}, rpy{}, axis{1, 0, 0};
  double lower = 0.0, upper = 0.0;
  bool has_limit = false;
};
struct RefCollision {
  std::array<double, 3> xyz{}, rpy{}, scale{1, 1, 1};
  std::string mesh;  // empty for primitives
};

struct RefUrdf {
  std::map<std::string, RefJoint> joint_of_child;  // child link -> its joint
  std::map<std::string, std::vector<RefCollision>> collisions;
  std::string root;

  // The world pose of `link` with joint values by joint name (missing: 0).
  M4 pose(const std::string& link, const std::map<std::string, double>& q) const {
    const auto it = joint_of_child.find(link);
    if (it == joint_of_child.end()) return m4_identity();
    const RefJoint& j = it->second;
    M4 t = m4_mul(pose(j.parent, q), m4_origin(j.xyz, j.rpy));
    const auto v = q.find(j.name);
    const double x = v == q.end() ? 0.0 : v->second;
    if (j.type == "revolute" || j.type == "continuous") t = m4_mul(t, m4_rotation(j.axis, x));
    if (j.type == "prismatic") t = m4_mul(t, m4_translation(j.axis, x));
    return t;
  }
};

inline std::array<double, 3> ref_triple(const tinyxml2::XMLElement* e, const char* attr, std::array<double, 3> fallback) {
  if (e == nullptr || e->Attribute(attr) == nullptr) return fallback;
  std::istringstream s(e->Attribute(attr));
  std::array<double, 3> v{};
  s >> v[0] >> v[1] >> v[2];
  return v;
}

inline RefUrdf read_ref_urdf(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) throw std::runtime_error("cannot parse " + path);
  RefUrdf u;
  const auto* robot = doc.FirstChildElement("robot");
  std::vector<std::string> links;
  for (const auto* l = robot->FirstChildElement("link"); l != nullptr; l = l->NextSiblingElement("link")) {
    const std::string name = l->Attribute("name");
    links.push_back(name);
    for (const auto* c = l->FirstChildElement("collision"); c != nullptr; c = c->NextSiblingElement("collision")) {
      RefCollision rc;
      rc.xyz = ref_triple(c->FirstChildElement("origin"), "xyz", {0, 0, 0});
      rc.rpy = ref_triple(c->FirstChildElement("origin"), "rpy", {0, 0, 0});
      if (const auto* m = c->FirstChildElement("geometry")->FirstChildElement("mesh")) {
        rc.mesh = m->Attribute("filename");
        rc.scale = ref_triple(m, "scale", {1, 1, 1});
      }
      u.collisions[name].push_back(rc);
    }
  }
  for (const auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    RefJoint r;
    r.name = j->Attribute("name");
    r.type = j->Attribute("type");
    r.parent = j->FirstChildElement("parent")->Attribute("link");
    r.child = j->FirstChildElement("child")->Attribute("link");
    r.xyz = ref_triple(j->FirstChildElement("origin"), "xyz", {0, 0, 0});
    r.rpy = ref_triple(j->FirstChildElement("origin"), "rpy", {0, 0, 0});
    r.axis = ref_triple(j->FirstChildElement("axis"), "xyz", {1, 0, 0});
    if (const auto* lim = j->FirstChildElement("limit")) {
      r.has_limit = true;
      r.lower = lim->DoubleAttribute("lower");
      r.upper = lim->DoubleAttribute("upper");
    }
    u.joint_of_child[r.child] = r;
  }
  for (const auto& l : links) {
    if (u.joint_of_child.count(l) == 0) u.root = l;
  }
  return u;
}

}  // namespace handplan::test
