#include "robot_io.hpp"

#include <cmath>
#include <map>
#include <sys/stat.h>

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
  if (value.empty() || value.size() > Name::capacity()) {
    obj.fail(key, "a name of 1 to " + std::to_string(Name::capacity()) + " characters");
  }
  name.assign(value.c_str());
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

std::unique_ptr<RobotModel> load_robot(const std::string& path, RobotInfo* info_out) {
  auto robot = std::make_unique<RobotModel>();
  RobotInfo info;
  info.path = path;
  const nlohmann::json doc = read_json_file(path);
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
  if (!dofs.is_array() || dofs.empty() || dofs.size() > static_cast<std::size_t>(kMaxDofs)) {
    top.fail("dofs", "an array of 1 to " + std::to_string(kMaxDofs) + " DOF objects");
  }
  robot->dof_count = static_cast<int>(dofs.size());
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    JsonObject d(dofs[i], path, "dofs[" + std::to_string(i) + "]");
    DofModel& m = robot->dofs[i];
    set_name(m.name, d.string("name"), d, "name");
    const auto range = d.numbers("range", 2);
    if (!(range[0] < range[1])) d.fail("range", "[lower, upper] with lower < upper");
    m.lower = range[0] * to_rad;
    m.upper = range[1] * to_rad;
    d.reject_unknown_keys();
  }
  robot->arm_dofs = static_cast<int>(top.integer("arm_dofs"));
  if (robot->arm_dofs < 0 || robot->arm_dofs > kMaxArmJoints || robot->dof_count - robot->arm_dofs != kHandDofs) {
    top.fail("arm_dofs", "the number of leading arm DOF (at most " + std::to_string(kMaxArmJoints) +
                             "), followed by exactly " + std::to_string(kHandDofs) + " hand DOF");
  }

  // ---- frames --------------------------------------------------------------------
  const auto& frames = top.at("frames");
  if (!frames.is_array() || frames.empty() || frames.size() > static_cast<std::size_t>(kMaxFrames)) {
    top.fail("frames", "an array of 1 to " + std::to_string(kMaxFrames) + " frame objects");
  }
  robot->frame_count = static_cast<int>(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = "frames[" + std::to_string(i) + "]";
    JsonObject f(frames[i], path, where);
    FrameModel& m = robot->frames[i];
    set_name(m.name, f.string("name"), f, "name");
    info.kautham_frame_names.push_back(f.string_or("kautham", ""));
    if (const auto* parent = f.find("parent"); parent != nullptr && !parent->is_null()) {
      if (!parent->is_string()) f.fail("parent", "the name of an earlier frame");
      m.parent = find_frame(*robot, parent->get<std::string>().c_str());
      if (m.parent < 0 || m.parent >= static_cast<int>(i)) {
        f.fail("parent", "the name of an earlier frame (parents come first); '" + parent->get<std::string>() +
                             "' is not one");
      }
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
    f.reject_unknown_keys();
  }
  // Every DOF drives at least one frame.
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
  auto add_shape = [&](RobotShape&& s, JsonObject& where, const std::string& key) {
    if (robot->shape_count == kMaxRobotShapes) {
      where.fail(key, "at most " + std::to_string(kMaxRobotShapes) + " robot shapes in all (kMaxRobotShapes)");
    }
    robot->shapes[static_cast<std::size_t>(robot->shape_count++)] = s;
  };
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
      if (type == "capsule" || type == "cylinder") {
        sh.type = type == "capsule" ? ShapeType::Capsule : ShapeType::Cylinder;
        sh.radius = s.number("radius");
        sh.half_length = 0.5 * s.number("length");
      } else if (type == "sphere") {
        sh.type = ShapeType::Sphere;
        sh.radius = s.number("radius");
      } else if (type == "box") {
        sh.type = ShapeType::Box;
        sh.half_extents = 0.5 * vec3(s.numbers("size", 3));
      } else {
        s.fail("type", "\"capsule\", \"cylinder\", \"sphere\" or \"box\" (hand hulls come from hand_geometry)");
      }
      if (sh.radius < 0.0 || sh.half_length < 0.0 || sh.half_extents.minCoeff() < 0.0) {
        s.fail("type", "non-negative sizes");
      }
      const Vec3 xyz = s.has("xyz") ? vec3(s.numbers("xyz", 3)) : Vec3::Zero();
      const auto r = s.has("rpy") ? s.numbers("rpy", 3) : std::vector<double>{0, 0, 0};
      sh.local = Pose{rpy(r[0] * to_rad, r[1] * to_rad, r[2] * to_rad), xyz};
      primitive_bound(sh, rs);
      s.reject_unknown_keys();
      add_shape(std::move(rs), top, "shapes");
    }
  }

  // ---- the hand's hulls, from the fitted geometry file ---------------------------
  if (top.has("hand_geometry")) {
    JsonObject hg = top.object("hand_geometry");
    info.geometry_path = dir_of(path) + "/" + hg.string("file");
    const nlohmann::json geo = read_json_file(info.geometry_path);
    JsonObject gtop(geo, info.geometry_path, "");
    if (gtop.string("format") != "handplan-geometry/1") gtop.fail("format", "\"handplan-geometry/1\"");
    const auto& meshes = gtop.at("meshes");
    if (!meshes.is_object()) gtop.fail("meshes", "an object: mesh name -> list of convex pieces");
    JsonObject links = hg.object("links");
    for (auto it = links.json().begin(); it != links.json().end(); ++it) {
      const std::string link = it.key();
      const int frame = find_frame(*robot, link.c_str());
      if (frame < 0) links.fail(link, "a frame name as key; '" + link + "' is not a frame");
      const std::string mesh = links.string(link);
      if (!meshes.contains(mesh)) {
        links.fail(link, "a mesh named in " + info.geometry_path + "; '" + mesh + "' is not there");
      }
      const auto& pieces = meshes.at(mesh);
      if (!pieces.is_array() || pieces.empty()) {
        throw LoadError(info.geometry_path + ": key 'meshes." + mesh + "': expected a non-empty array of pieces");
      }
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const std::string where = "meshes." + mesh + "[" + std::to_string(k) + "]";
        const auto& piece = pieces[k];
        if (!piece.is_object() || !piece.contains("vertices") || !piece.contains("capsule")) {
          throw LoadError(info.geometry_path + ": key '" + where + "': expected {\"vertices\": [...], \"capsule\": {...}}");
        }
        RobotShape rs;
        const std::string name = pieces.size() == 1 ? link : link + "#" + std::to_string(k);
        set_name(rs.name, name, links, link);
        rs.frame = frame;
        rs.shape.type = ShapeType::Convex;
        const auto& verts = piece.at("vertices");
        if (!verts.is_array() || verts.size() < 4 || verts.size() > static_cast<std::size_t>(kMaxHullVertices)) {
          throw LoadError(info.geometry_path + ": key '" + where + ".vertices': expected 4 to " +
                          std::to_string(kMaxHullVertices) + " vertices (kMaxHullVertices)");
        }
        rs.shape.vertex_count = static_cast<int>(verts.size());
        for (std::size_t v = 0; v < verts.size(); ++v) {
          rs.shape.vertices[v] = vec3(as_numbers(verts[v], info.geometry_path, where + ".vertices[" + std::to_string(v) + "]", 3));
        }
        finalize_shape(rs.shape);
        JsonObject cap(piece.at("capsule"), info.geometry_path, where + ".capsule");
        rs.bound_p0 = vec3(cap.numbers("p0", 3));
        rs.bound_p1 = vec3(cap.numbers("p1", 3));
        rs.bound_radius = cap.number("radius");
        add_shape(std::move(rs), hg, "links");
      }
    }
    hg.reject_unknown_keys();
  }

  // ---- self-collision exemptions -----------------------------------------------------
  auto allow = [&](int a, int b, JsonObject& where, const std::string& key) {
    if (frames_allowed(*robot, a, b)) return;
    if (robot->allowed_count == kMaxAllowedPairs) {
      where.fail(key, "at most " + std::to_string(kMaxAllowedPairs) + " allowed pairs (kMaxAllowedPairs)");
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

  // ---- planner defaults (optional): a robot with wide joint ranges wants finer
  // steps in normalized units; a scenario's planner block overrides them --------------
  top.string_or("planner_rationale", "");
  if (top.has("planner")) {
    JsonObject planner = top.object("planner");
    read_planner_block(planner, info.planner, nullptr);
    info.has_planner_defaults = true;
  }

  // ---- the PMD model -------------------------------------------------------------------
  JsonObject pmd = top.object("pmd");
  load_pmd(pmd, *robot);
  top.reject_unknown_keys();

  if (info_out != nullptr) *info_out = std::move(info);
  return robot;
}

}  // namespace handplan::io
