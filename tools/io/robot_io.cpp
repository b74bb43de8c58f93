#include "robot_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sys/stat.h>

#include "handplan/hal/sah_hand.hpp"

#include "handplan/geometry/collision_world.hpp"
#include "planner_params_io.hpp"
#include "pmd_io.hpp"

namespace handplan::io {
namespace {

bool file_exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

Vec3 vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

void set_name(Name& name, const std::string& value, JsonObject& obj, const std::string& key) {
  check_name(value, obj.file(), obj.path(key));
  name.assign(value.c_str());
}

// An array of 1 to `capacity` entries; more is a CapacityError naming it.
void check_count(JsonObject& top, const std::string& key, const nlohmann::json& v, std::size_t capacity,
                 const std::string& what, const std::string& capacity_name) {
  if (!v.is_array() || v.empty()) top.fail(key, "a non-empty array of " + what);
  if (v.size() > capacity) {
    top.fail_capacity(key, "at most " + std::to_string(capacity) + " " + what + " (" + capacity_name + "), got " +
                               std::to_string(v.size()));
  }
}

// A capsule bound must hold its piece: the broad phase skips a pair whose
// capsules are apart, so a vertex outside would hide real collisions.
void check_bound_holds(const RobotShape& rs, const std::string& file, const std::string& where,
                       const char* key = "capsule") {
  const Vec3 d = rs.bound_p1 - rs.bound_p0;
  for (int v = 0; v < rs.shape.vertex_count; ++v) {
    const Vec3& p = rs.shape.vertices[static_cast<std::size_t>(v)];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - rs.bound_p0).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (p - (rs.bound_p0 + t * d)).norm();
    if (dist > rs.bound_radius + 1e-9) {
      throw LoadError(file + ": key '" + where + "." + key + "': expected a capsule that holds every vertex; vertex " +
                      std::to_string(v) + " lies " + std::to_string((dist - rs.bound_radius) * 1e3) + " mm outside");
    }
  }
}

// A capsule (segment + radius) that holds the shape, in the shape's parent frame.
void primitive_bound(const Shape& s, RobotShape& out) {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  double r = 0.0;
  switch (s.type) {
    case ShapeType::Sphere: r = s.radius; break;
    case ShapeType::Capsule:
    case ShapeType::Cylinder:
      a = Vec3(0, 0, -s.half_length);
      b = Vec3(0, 0, s.half_length);
      r = s.radius;
      break;
    case ShapeType::Box: r = s.half_extents.norm(); break;
    case ShapeType::Convex:
      for (int i = 0; i < s.vertex_count; ++i) r = std::max(r, s.vertices[static_cast<std::size_t>(i)].norm());
      break;
  }
  out.bound_p0 = s.local.apply(a);
  out.bound_p1 = s.local.apply(b);
  out.bound_radius = r;
}

void add_shape(RobotModel& robot, RobotShape&& s, JsonObject& where, const std::string& key) {
  if (robot.shape_count == kMaxRobotShapes) {
    where.fail_capacity(key, "at most " + std::to_string(kMaxRobotShapes) + " robot shapes in all (kMaxRobotShapes)");
  }
  for (int k = 0; k < robot.shape_count; ++k) {
    if (std::string(robot.shapes[static_cast<std::size_t>(k)].name.c_str()) == s.name.c_str()) {
      where.fail(key, std::string("shape names no other shape has; ") + printable(s.name.c_str()) + " is taken");
    }
  }
  robot.shapes[static_cast<std::size_t>(robot.shape_count++)] = s;
}

}  // namespace

std::vector<std::string> robot_search_dirs() {
  return {std::string(HANDPLAN_SOURCE_CONFIG_DIR) + "/robots", std::string(HANDPLAN_INSTALL_DATA_DIR) + "/robots"};
}

std::string resolve_robot_path(const std::string& robot, const std::string& relative_to_dir) {
  const bool is_path = robot.find('/') != std::string::npos ||
                       (robot.size() > 5 && robot.compare(robot.size() - 5, 5, ".json") == 0);
  if (is_path) return robot[0] == '/' ? robot : relative_to_dir + "/" + robot;
  for (const auto& dir : robot_search_dirs()) {
    const std::string p = dir + "/" + robot + ".json";
    if (file_exists(p)) return p;
  }
  return std::string();
}

void add_hand_geometry(const nlohmann::json& geometry, const std::string& geometry_path, JsonObject& links,
                       RobotModel& robot) {
  JsonObject gtop(geometry, geometry_path, "");
  if (gtop.string("format") != "handplan-geometry/1") gtop.fail("format", "\"handplan-geometry/1\"");
  // The fit's own record (docs/GEOMETRY_FIT.md): read as what it is, not used.
  for (const char* key : {"generated_by", "source", "note"}) gtop.string_or(key, "");
  gtop.number_or("tolerance_mm", 0.0);
  if (const auto* l = gtop.find("links"); l != nullptr && !l->is_object()) gtop.fail("links", "an object");
  const auto& meshes = gtop.at("meshes");
  if (!meshes.is_object()) gtop.fail("meshes", "an object: mesh name -> list of convex pieces");
  gtop.reject_unknown_keys();
  for (auto it = links.json().begin(); it != links.json().end(); ++it) {
    const std::string link = it.key();
    const int frame = find_frame(robot, link.c_str());
    if (frame < 0) links.fail(link, "a frame name as key; " + printable(link) + " is not a frame");
    const std::string mesh = links.string(link);
    if (!meshes.contains(mesh)) {
      links.fail(link, "a mesh named in " + geometry_path + "; " + printable(mesh) + " is not there");
    }
    const auto& pieces = meshes.at(mesh);
    if (!pieces.is_array() || pieces.empty()) {
      throw LoadError(geometry_path + ": key 'meshes." + printable(mesh) + "': expected a non-empty array of pieces");
    }
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const std::string where = "meshes." + mesh + "[" + std::to_string(k) + "]";
      JsonObject piece(pieces[k], geometry_path, where);
      RobotShape rs;
      const std::string name = pieces.size() == 1 ? link : link + "#" + std::to_string(k);
      set_name(rs.name, name, links, link);
      rs.frame = frame;
      rs.shape.type = ShapeType::Convex;
      const auto& verts = piece.at("vertices");
      if (!verts.is_array() || verts.size() < 4) piece.fail("vertices", "an array of at least 4 [x, y, z] vertices");
      if (verts.size() > static_cast<std::size_t>(kMaxHullVertices)) {
        piece.fail_capacity("vertices", "at most " + std::to_string(kMaxHullVertices) +
                                            " vertices (kMaxHullVertices), got " + std::to_string(verts.size()));
      }
      rs.shape.vertex_count = static_cast<int>(verts.size());
      for (std::size_t v = 0; v < verts.size(); ++v) {
        rs.shape.vertices[v] = vec3(as_numbers(verts[v], geometry_path, where + ".vertices[" + std::to_string(v) + "]", 3));
      }
      finalize_shape(rs.shape);
      JsonObject cap = piece.object("capsule");
      rs.bound_p0 = vec3(cap.numbers("p0", 3));
      rs.bound_p1 = vec3(cap.numbers("p1", 3));
      rs.bound_radius = cap.number("radius");
      if (!(rs.bound_radius >= 0.0)) cap.fail("radius", "a non-negative radius in metres");
      cap.reject_unknown_keys();
      check_bound_holds(rs, geometry_path, where);
      piece.integer_or("input_vertices", 0, std::numeric_limits<std::int64_t>::max(), 0);
      piece.number_or("max_outside_mm", 0.0);
      piece.reject_unknown_keys();
      add_shape(robot, std::move(rs), links, link);
    }
  }
}

std::unique_ptr<RobotModel> load_robot(const std::string& path, RobotInfo* info_out) {
  return robot_from_json(read_json_file(path), path, info_out);
}

std::unique_ptr<RobotModel> robot_from_json(const nlohmann::json& doc, const std::string& path, RobotInfo* info_out) {
  auto robot = std::make_unique<RobotModel>();
  RobotInfo info;
  info.path = path;
  JsonObject top(doc, path, "");

  if (top.string("format") != "handplan-robot/1") top.fail("format", "\"handplan-robot/1\"");
  set_name(robot->name, top.string("name"), top, "name");
  top.string_or("description", "");
  top.string_or("provenance", "");
  if (const auto* visual = top.find("visual_meshes")) info.visual_meshes = *visual;
  top.string_or("convention", "");
  if (top.string("length_unit") != "m") top.fail("length_unit", "\"m\" (lengths in metres)");
  info.angle_unit = top.string("angle_unit");
  if (info.angle_unit != "deg" && info.angle_unit != "rad") top.fail("angle_unit", "\"deg\" or \"rad\"");
  const double to_rad = info.angle_unit == "deg" ? M_PI / 180.0 : 1.0;

  // ---- DOF ---------------------------------------------------------------------
  const auto& dofs = top.at("dofs");
  check_count(top, "dofs", dofs, static_cast<std::size_t>(kMaxDofs), "DOF objects", "kMaxDofs");
  robot->dof_count = static_cast<int>(dofs.size());
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    JsonObject d(dofs[i], path, "dofs[" + std::to_string(i) + "]");
    DofModel& m = robot->dofs[i];
    set_name(m.name, d.string("name"), d, "name");
    if (find_dof(*robot, m.name.c_str()) != static_cast<int>(i)) d.fail("name", "a name no other DOF has");
    const auto range = d.numbers("range", 2);
    if (!(range[0] < range[1])) d.fail("range", "[lower, upper] with lower < upper");
    m.lower = range[0] * to_rad;
    m.upper = range[1] * to_rad;
    // The joint's URDF name, where the robot was imported and it had to be shortened.
    const std::string urdf = d.string_or("urdf", "");
    info.dof_urdf_names.push_back(urdf.empty() ? std::string(m.name.c_str()) : urdf);
    d.reject_unknown_keys();
  }
  const std::int64_t arm_dofs = top.integer("arm_dofs", 0, std::numeric_limits<std::int64_t>::max());
  if (arm_dofs > kMaxArmJoints) {
    top.fail_capacity("arm_dofs", "at most " + std::to_string(kMaxArmJoints) + " arm DOF (kMaxArmJoints), got " +
                                      std::to_string(arm_dofs));
  }
  robot->arm_dofs = static_cast<int>(arm_dofs);
  // The SAH's 13 DOF, or none (an arm-only robot, its gripper fixed).
  const std::int64_t hand_dofs = top.integer_or("hand_dofs", 0, kHandDofs, kHandDofs);
  if (hand_dofs != 0 && hand_dofs != kHandDofs) {
    top.fail("hand_dofs", std::to_string(kHandDofs) + " (the SAH, the default) or 0 (an arm-only robot)");
  }
  robot->hand_dofs = static_cast<int>(hand_dofs);
  if (robot->dof_count - robot->arm_dofs != robot->hand_dofs) {
    top.fail("arm_dofs", "the number of leading arm DOF, followed by exactly " + std::to_string(robot->hand_dofs) +
                             " hand DOF (hand_dofs; " + std::to_string(robot->dof_count) + " DOF in 'dofs')");
  }
  // Every tool reads the last 13 DOF as the SAH's, in docs/FORMATS.md's order.
  for (int i = 0; i < robot->hand_dofs; ++i) {
    const char* expected = hal::hand_dof_name(i);
    if (std::string(robot->dofs[static_cast<std::size_t>(robot->arm_dofs + i)].name.c_str()) != expected) {
      top.fail("dofs[" + std::to_string(robot->arm_dofs + i) + "].name",
               std::string("\"") + expected + "\" (hand DOF " + std::to_string(i) + " in the SAH's order), got " +
                   printable(robot->dofs[static_cast<std::size_t>(robot->arm_dofs + i)].name.c_str()));
    }
  }

  // ---- frames --------------------------------------------------------------------
  const auto& frames = top.at("frames");
  check_count(top, "frames", frames, static_cast<std::size_t>(kMaxFrames), "frame objects", "kMaxFrames");
  robot->frame_count = static_cast<int>(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = "frames[" + std::to_string(i) + "]";
    JsonObject f(frames[i], path, where);
    FrameModel& m = robot->frames[i];
    set_name(m.name, f.string("name"), f, "name");
    if (find_frame(*robot, m.name.c_str()) != static_cast<int>(i)) f.fail("name", "a name no other frame has");
    info.kautham_frame_names.push_back(f.string_or("kautham", ""));
    const std::string urdf = f.string_or("urdf", "");
    info.frame_urdf_names.push_back(urdf.empty() ? std::string(m.name.c_str()) : urdf);
    if (const auto* parent = f.find("parent"); parent != nullptr && !parent->is_null()) {
      if (!parent->is_string()) f.fail("parent", "the name of an earlier frame");
      m.parent = find_frame(*robot, parent->get<std::string>().c_str());
      if (m.parent < 0 || m.parent >= static_cast<int>(i)) {
        f.fail("parent", "the name of an earlier frame (parents come first); '" + parent->get<std::string>() +
                             "' is not one");
      }
    }
    if (f.has("joint") && (f.has("pre") || f.has("dh"))) {
      f.fail("joint", "either a general joint (\"joint\") or a DH frame (\"pre\", \"dh\"), not both");
    }
    if (f.has("joint")) {
      // A general joint (URDF's): origin = Trans(xyz) * Rot(rpy), then the
      // motion along `axis` (frame_local_pose in geometry/kinematics).
      JsonObject joint = f.object("joint");
      m.kind = FrameKind::Joint;
      const std::string type = joint.string("type");
      if (type != "revolute" && type != "prismatic" && type != "fixed") {
        joint.fail("type", "\"revolute\", \"prismatic\" or \"fixed\"; got \"" + type + "\"");
      }
      m.joint = type == "prismatic" ? JointType::Prismatic : JointType::Revolute;
      const Vec3 xyz = joint.has("xyz") ? vec3(joint.numbers("xyz", 3)) : Vec3::Zero();
      const auto r = joint.has("rpy") ? joint.numbers("rpy", 3) : std::vector<double>{0, 0, 0};
      m.origin = Pose{rpy(r[0] * to_rad, r[1] * to_rad, r[2] * to_rad), xyz};
      if (type == "fixed") {
        if (f.has("dof")) f.fail("dof", "no DOF on a fixed joint");
      } else {
        if (!f.has("dof")) f.fail("dof", "the name of the DOF that drives this " + type + " joint");
        const Vec3 axis = vec3(joint.numbers("axis", 3));
        if (!(axis.norm() > 1e-9)) joint.fail("axis", "a non-zero axis");
        m.axis = axis.normalized();
        if (type == "prismatic" && info.angle_unit != "rad") {
          joint.fail("type", "a prismatic joint only in a robot file with \"angle_unit\": \"rad\" (its DOF is in metres)");
        }
        m.theta = joint.number_or("offset", 0.0) * (type == "prismatic" ? 1.0 : to_rad);
      }
      joint.reject_unknown_keys();
    }
    if (f.has("pre")) {
      JsonObject pre = f.object("pre");
      const Vec3 axis = vec3(pre.numbers("axis", 3));
      if (axis.norm() < 1e-9) pre.fail("axis", "a non-zero rotation axis");
      m.pre.R = axis_angle(axis, pre.number("angle") * to_rad);
      m.pre.t = vec3(pre.numbers("xyz", 3));
      pre.reject_unknown_keys();
    }
    if (f.has("dh")) {
      JsonObject dh = f.object("dh");
      m.alpha = dh.number_or("alpha", 0.0) * to_rad;
      m.a = dh.number_or("a", 0.0);
      m.theta = dh.number_or("theta", 0.0) * to_rad;
      m.d = dh.number_or("d", 0.0);
      dh.reject_unknown_keys();
    }
    if (const auto* dof = f.find("dof"); dof != nullptr) {
      if (!dof->is_string()) f.fail("dof", "the name of a DOF in 'dofs'");
      m.dof = find_dof(*robot, dof->get<std::string>().c_str());
      if (m.dof < 0) f.fail("dof", "the name of a DOF in 'dofs'; '" + dof->get<std::string>() + "' is not one");
    }
    m.sign = f.number_or("sign", 1.0);
    if (m.sign != 1.0 && m.sign != -1.0) f.fail("sign", "1 or -1");
    m.ratio = f.number_or("ratio", 1.0);
    if (m.ratio == 0.0) f.fail("ratio", "a non-zero ratio (a frame with ratio 0 is a fixed frame: leave out 'dof')");
    f.reject_unknown_keys();
  }
  // Every DOF drives at least one frame; a prismatic joint's DOF is in metres
  // (the file is in radians then: no angle conversion was applied to it).
  for (int i = 0; i < robot->frame_count; ++i) {
    const FrameModel& m = robot->frames[static_cast<std::size_t>(i)];
    if (m.kind == FrameKind::Joint && m.joint == JointType::Prismatic && m.dof >= 0) {
      info.prismatic_dofs.push_back(m.dof);
    }
  }
  for (int d = 0; d < robot->dof_count; ++d) {
    bool used = false;
    for (int i = 0; i < robot->frame_count; ++i) used = used || robot->frames[static_cast<std::size_t>(i)].dof == d;
    if (!used) {
      top.fail("frames", std::string("a frame driven by every DOF; none is driven by '") +
                             robot->dofs[static_cast<std::size_t>(d)].name.c_str() + "'");
    }
  }
  if (const auto* tip = top.find("fingertip")) {
    JsonObject t(*tip, path, "fingertip");
    info.fingertip = vec3(t.numbers("xyz", 3));
    t.reject_unknown_keys();
  }

  // ---- shapes ----------------------------------------------------------------------
  if (const auto* shapes = top.find("shapes")) {
    if (!shapes->is_array()) top.fail("shapes", "an array of shape objects");
    for (std::size_t i = 0; i < shapes->size(); ++i) {
      JsonObject s(shapes->at(i), path, "shapes[" + std::to_string(i) + "]");
      RobotShape rs;
      set_name(rs.name, s.string("name"), s, "name");
      const std::string frame = s.string("frame");
      rs.frame = find_frame(*robot, frame.c_str());
      if (rs.frame < 0) s.fail("frame", "the name of a frame; '" + frame + "' is not one");
      const std::string type = s.string("type");
      Shape& sh = rs.shape;
      auto size = [&](const std::string& key) {
        const double v = s.number(key);
        if (!(v >= 0.0)) s.fail(key, "a non-negative size in metres");
        return v;
      };
      if (type == "capsule" || type == "cylinder") {
        sh.type = type == "capsule" ? ShapeType::Capsule : ShapeType::Cylinder;
        sh.radius = size("radius");
        sh.half_length = 0.5 * size("length");
      } else if (type == "sphere") {
        sh.type = ShapeType::Sphere;
        sh.radius = size("radius");
      } else if (type == "box") {
        sh.type = ShapeType::Box;
        const auto extents = s.numbers("size", 3);
        for (double v : extents) {
          if (!(v >= 0.0)) s.fail("size", "three non-negative full extents in metres");
        }
        sh.half_extents = 0.5 * vec3(extents);
      } else if (type == "convex") {
        // A hull fitted to a link mesh (handplan import-urdf): its vertices and
        // the capsule that holds them (the broad phase's bound).
        sh.type = ShapeType::Convex;
        const auto& verts = s.at("vertices");
        if (!verts.is_array() || verts.size() < 4) s.fail("vertices", "an array of at least 4 [x, y, z] vertices");
        if (verts.size() > static_cast<std::size_t>(kMaxHullVertices)) {
          s.fail_capacity("vertices", "at most " + std::to_string(kMaxHullVertices) + " vertices (kMaxHullVertices), got " +
                                          std::to_string(verts.size()));
        }
        sh.vertex_count = static_cast<int>(verts.size());
        for (std::size_t v = 0; v < verts.size(); ++v) {
          sh.vertices[v] = vec3(as_numbers(verts[v], path, s.path("vertices[" + std::to_string(v) + "]"), 3));
        }
        finalize_shape(sh);
      } else {
        s.fail("type", "\"capsule\", \"cylinder\", \"sphere\", \"box\" or \"convex\" (the hand's hulls come from hand_geometry), got " +
                           printable(type));
      }
      const Vec3 xyz = s.has("xyz") ? vec3(s.numbers("xyz", 3)) : Vec3::Zero();
      const auto r = s.has("rpy") ? s.numbers("rpy", 3) : std::vector<double>{0, 0, 0};
      sh.local = Pose{rpy(r[0] * to_rad, r[1] * to_rad, r[2] * to_rad), xyz};
      if (sh.type == ShapeType::Convex) {
        JsonObject bound = s.object("bound");
        rs.bound_p0 = vec3(bound.numbers("p0", 3));
        rs.bound_p1 = vec3(bound.numbers("p1", 3));
        rs.bound_radius = bound.number("radius");
        if (!(rs.bound_radius >= 0.0)) bound.fail("radius", "a non-negative radius in metres");
        bound.reject_unknown_keys();
        check_bound_holds(rs, path, s.path("").substr(0, s.path("").size() - 1), "bound");  // in the shape's frame
        rs.bound_p0 = sh.local.apply(rs.bound_p0);
        rs.bound_p1 = sh.local.apply(rs.bound_p1);
        s.number_or("margin", 0.0);
      } else {
        primitive_bound(sh, rs);
      }
      s.string_or("source", "");
      s.reject_unknown_keys();
      add_shape(*robot, std::move(rs), top, "shapes");
    }
  }

  // ---- the hand's hulls, from the fitted geometry file ---------------------------
  if (top.has("hand_geometry")) {
    JsonObject hg = top.object("hand_geometry");
    info.geometry_path = dir_of(path) + "/" + hg.string("file");
    JsonObject links = hg.object("links");
    add_hand_geometry(read_json_file(info.geometry_path), info.geometry_path, links, *robot);
    hg.reject_unknown_keys();
  }

  // ---- self-collision exemptions -----------------------------------------------------
  auto allow = [&](int a, int b, JsonObject& where, const std::string& key) {
    if (frames_allowed(*robot, a, b)) return;
    if (robot->allowed_count == kMaxAllowedPairs) {
      where.fail_capacity(key, "at most " + std::to_string(kMaxAllowedPairs) + " allowed pairs (kMaxAllowedPairs)");
    }
    robot->allowed[static_cast<std::size_t>(robot->allowed_count++)] = FramePair{a, b};
  };
  if (const auto* mode = top.find("allowed_collisions")) {
    if (!mode->is_string() || mode->get<std::string>() != "adjacent") {
      top.fail("allowed_collisions", "\"adjacent\" (parent-child frame pairs)");
    }
    for (int i = 0; i < robot->frame_count; ++i) {
      const int p = robot->frames[static_cast<std::size_t>(i)].parent;
      if (p >= 0) allow(i, p, top, "allowed_collisions");
    }
  }
  top.string_or("extra_allowed_collisions_rationale", "");
  if (const auto* extra = top.find("extra_allowed_collisions")) {
    if (!extra->is_array()) top.fail("extra_allowed_collisions", "an array of [frame, frame] pairs");
    for (std::size_t i = 0; i < extra->size(); ++i) {
      const auto& pair = extra->at(i);
      const std::string key = "extra_allowed_collisions[" + std::to_string(i) + "]";
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string()) {
        top.fail(key, "a [frame, frame] pair of names");
      }
      const int a = find_frame(*robot, pair[0].get<std::string>().c_str());
      const int b = find_frame(*robot, pair[1].get<std::string>().c_str());
      if (a < 0 || b < 0) top.fail(key, "two frame names");
      allow(a, b, top, key);
    }
  }
  robot->scene_padding = top.number_or("scene_padding", 0.0);
  if (robot->scene_padding < 0.0) top.fail("scene_padding", "a non-negative padding in metres");
  top.string_or("self_padding_rationale", "");
  robot->self_padding = top.number_or("self_padding", 0.0);
  if (robot->self_padding < 0.0) top.fail("self_padding", "a non-negative clearance in metres");

  // Shapes on the hand: their frames hang below the hand root.
  int hand_root = -1;
  for (int i = 0; i < robot->frame_count && hand_root < 0; ++i) {
    if (robot->frames[static_cast<std::size_t>(i)].dof >= robot->arm_dofs) hand_root = robot->frames[static_cast<std::size_t>(i)].parent;
  }
  for (int s = 0; s < robot->shape_count; ++s) {
    RobotShape& rs = robot->shapes[static_cast<std::size_t>(s)];
    rs.hand = hand_root >= 0 && frame_in_subtree(*robot, rs.frame, hand_root);
  }

  // ---- the PMD model -------------------------------------------------------------------
  // The PMD model: the hand's; an arm-only robot has none.
  if (robot->hand_dofs > 0) {
    JsonObject pmd = top.object("pmd");
    load_pmd(pmd, *robot);
  } else if (top.has("pmd")) {
    top.fail("pmd", "no PMD block on a robot without hand DOF (hand_dofs 0)");
  }

  // ---- planner defaults (optional): a robot with wide joint ranges wants finer
  // steps in normalized units; a scenario's planner block overrides them --------------
  top.string_or("planner_rationale", "");
  if (top.has("planner")) {
    JsonObject planner = top.object("planner");
    read_planner_block(planner, info.planner, nullptr, PlannerBlockLimits{robot->pmd.dims, 0.0, robot->name.c_str()});
    info.has_planner_defaults = true;
  }
  // The paddings are sized for the robot's default edge resolution: the
  // planners refuse a coarser one (docs/PLANNER.md).
  robot->max_edge_resolution = info.planner.edge_resolution;
  top.reject_unknown_keys();

  if (info_out != nullptr) *info_out = std::move(info);
  return robot;
}

}  // namespace handplan::io
