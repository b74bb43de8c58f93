#include "moveit_import.hpp"

#include <climits>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "handplan/config/capacities.hpp"
#include "handplan/geometry/types.hpp"
#include "robot_io.hpp"
#include "urdf_import.hpp"
#include "yaml_strict.hpp"

namespace handplan::import {
namespace {

std::string stem(const std::string& path) {
  std::string base = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  const auto dot = base.rfind('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// `path` relative to the folder `from` (both made absolute first).
std::string relative_path(const std::string& path, const std::string& from) {
  char a[PATH_MAX], b[PATH_MAX];
  if (realpath(path.c_str(), a) == nullptr || realpath(from.c_str(), b) == nullptr) return path;
  const std::string p = a, f = std::string(b) + "/";
  std::size_t common = 0;
  for (std::size_t i = 0; i < p.size() && i < f.size() && p[i] == f[i]; ++i) {
    if (p[i] == '/') common = i + 1;
  }
  std::string rel;
  for (std::size_t i = common; i < f.size(); ++i) {
    if (f[i] == '/') rel += "../";
  }
  return rel + p.substr(common);
}

class Reader {
 public:
  Reader(std::string file, std::vector<std::string>& notes) : file_(std::move(file)), notes_(notes) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    throw ImportError(file_ + ": " + yaml_line(n) + ": '" + key + "': " + what);
  }
  void note(const std::string& key, const std::string& what) { notes_.push_back(file_ + ": '" + key + "': " + what); }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, key, "expected a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + n.Scalar() + "'");
    }
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a string");
    return n.Scalar();
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t size) const {
    if (!n.IsSequence() || (size != 0 && n.size() != size)) {
      fail(n, key, size != 0 ? "expected a list of " + std::to_string(size) + " numbers" : "expected a list of numbers");
    }
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }
  // A list field that must be empty (or absent) because nothing here can represent it.
  void must_be_empty(const YAML::Node& parent, const std::string& field, const std::string& key, const std::string& why) const {
    const YAML::Node n = parent[field];
    if (!n || n.IsNull()) return;
    if ((n.IsSequence() || n.IsMap()) && n.size() == 0) return;
    fail(n, key, why);
  }
  // Every key of a mapping must be one of `used` or `ignored` (those get a note when present).
  void keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& used,
            const std::map<std::string, std::string>& ignored) {
    if (!map.IsMap()) fail(map, where, "expected a mapping");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.Scalar();
      const std::string key = where.empty() ? k : where + "." + k;
      if (used.count(k) != 0) continue;
      if (const auto i = ignored.find(k); i != ignored.end()) {
        if (!i->second.empty()) note(key, "ignored: " + i->second);
        continue;
      }
      fail(it->first, key, "unknown key (not part of a MoveIt " + std::string(where.empty() ? "message" : "entry") + " read here)");
    }
  }
  // geometry_msgs/Pose: position [x y z] (or {x, y, z}), orientation [x y z w] (or {x, y, z, w}).
  Pose pose(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) fail(n, key, "expected a pose {position, orientation}");
    auto triple = [&](const YAML::Node& v, const std::string& k, const std::vector<const char*>& names) {
      std::vector<double> out;
      if (v.IsSequence()) return numbers(v, k, names.size());
      if (!v.IsMap()) fail(v, k, "expected a list or a mapping");
      for (const char* c : names) {
        if (!v[c]) fail(v, k, std::string("missing '") + c + "'");
        out.push_back(number(v[c], k + "." + c));
      }
      return out;
    };
    Pose p;
    if (n["position"]) {
      const auto t = triple(n["position"], key + ".position", {"x", "y", "z"});
      p.t = Vec3(t[0], t[1], t[2]);
    }
    if (n["orientation"]) {
      const auto q = triple(n["orientation"], key + ".orientation", {"x", "y", "z", "w"});
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (!(quat.norm() > 1e-9)) fail(n["orientation"], key + ".orientation", "a zero quaternion");
      p.R = quat.normalized().toRotationMatrix();
    }
    return p;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string>& notes_;
};

bool is_identity(const Pose& p) { return (p.R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-12 && p.t.norm() < 1e-12; }

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

MoveitImport import_moveit(const MoveitImportOptions& opt) {
  MoveitImport out;
  std::unique_ptr<RobotModel> robot;
  io::RobotInfo info;
  try {
    robot = io::load_robot(opt.robot, &info);
  } catch (const io::LoadError& e) {
    throw ImportError(std::string("--robot: the robot file failed to load: ") + e.what());
  }
  if (robot->hand_dofs > 0) {
    throw ImportError(opt.robot + ": the robot has hand DOF, which a MotionPlanRequest does not give: import the scene for "
                      "the arm-only robot and add the hand postures by hand");
  }
  // The robot's DOF by their URDF joint names.
  std::map<std::string, int> dof_by_joint;
  for (int d = 0; d < robot->dof_count; ++d) dof_by_joint[info.dof_urdf_names[static_cast<std::size_t>(d)]] = d;

  // ---- the scene ----------------------------------------------------------------
  const YAML::Node scene = load_yaml_strict(opt.scene);
  Reader sr(opt.scene, out.report);
  sr.keys(scene, "", {"world", "fixed_frame_transforms", "link_padding", "link_scale", "robot_model_name"},
          {{"name", ""},
           {"robot_state", "the start comes from the request's start_state"},
           {"allowed_collision_matrix", "the robot file's allowed pairs (from the SRDF) apply"},
           {"object_colors", ""},
           {"is_diff", ""}});
  if (scene["robot_model_name"] && sr.text(scene["robot_model_name"], "robot_model_name") != std::string(robot->name.c_str())) {
    sr.note("robot_model_name", "'" + scene["robot_model_name"].Scalar() + "', the robot file is '" + robot->name.c_str() + "'");
  }
  sr.must_be_empty(scene, "link_padding", "link_padding", "link paddings are not supported (the robot file's scene_padding applies)");
  sr.must_be_empty(scene, "link_scale", "link_scale", "link scales are not supported");
  if (const YAML::Node ff = scene["fixed_frame_transforms"]; ff && !ff.IsNull()) {
    if (!ff.IsSequence()) sr.fail(ff, "fixed_frame_transforms", "expected a list");
    for (std::size_t i = 0; i < ff.size(); ++i) {
      const std::string key = "fixed_frame_transforms[" + std::to_string(i) + "]";
      const YAML::Node t = ff[i]["transform"];
      if (!t) sr.fail(ff[i], key, "missing 'transform'");
      Pose p;
      if (t["translation"]) {
        const auto v = sr.numbers(t["translation"], key + ".transform.translation", 3);
        p.t = Vec3(v[0], v[1], v[2]);
      }
      if (t["rotation"]) {
        const auto q = sr.numbers(t["rotation"], key + ".transform.rotation", 4);
        p.R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
      }
      if (!is_identity(p)) sr.fail(t, key, "a fixed frame away from the robot's base frame is not supported");
    }
    sr.note("fixed_frame_transforms", "identity: the scene is in the robot's base frame");
  }
  nlohmann::json obstacles = nlohmann::json::array();
  std::set<std::string> names;
  const YAML::Node world = scene["world"];
  if (world) {
    sr.keys(world, "world", {"collision_objects", "octomap"}, {});
    if (const YAML::Node oc = world["octomap"]; oc && !oc.IsNull()) {
      const YAML::Node data = oc["octomap"]["data"];
      if (data && data.IsSequence() && data.size() > 0) sr.fail(oc, "world.octomap", "an octomap is not supported");
    }
    const YAML::Node objects = world["collision_objects"];
    if (objects && !objects.IsSequence()) sr.fail(objects, "world.collision_objects", "expected a list");
    for (std::size_t i = 0; objects && i < objects.size(); ++i) {
      const YAML::Node o = objects[i];
      const std::string key = "world.collision_objects[" + std::to_string(i) + "]";
      sr.keys(o, key, {"id", "pose", "primitives", "primitive_poses", "meshes", "mesh_poses", "planes", "plane_poses", "operation", "header"},
              {{"type", ""}, {"subframe_names", ""}, {"subframe_poses", ""}});
      const std::string id = o["id"] ? sr.text(o["id"], key + ".id") : "object" + std::to_string(i);
      if (const YAML::Node op = o["operation"]) {
        const std::string v = sr.text(op, key + ".operation");
        if (v != "0" && v != "ADD" && v != "add") sr.fail(op, key + ".operation", "only ADD (0) is supported, got '" + v + "'");
      }
      if (const YAML::Node h = o["header"]; h && h["frame_id"]) {
        const std::string f = sr.text(h["frame_id"], key + ".header.frame_id");
        if (!f.empty() && f != "world" && f != info.frame_urdf_names.front()) {
          sr.fail(h["frame_id"], key + ".header.frame_id", "the frame '" + f + "' is not the robot's base frame");
        }
      }
      sr.must_be_empty(o, "planes", key + ".planes", "planes are not supported (a plane is unbounded)");
      sr.must_be_empty(o, "meshes", key + ".meshes", "mesh objects are not supported by the scene import; give them as primitives");
      const Pose object_pose = o["pose"] ? sr.pose(o["pose"], key + ".pose") : Pose{};
      const YAML::Node prims = o["primitives"];
      const YAML::Node poses = o["primitive_poses"];
      if (!prims || prims.size() == 0) {
        out.report.push_back(opt.scene + ": '" + key + "' (" + id + "): no primitives, nothing to add");
        continue;
      }
      if (!prims.IsSequence() || !poses || !poses.IsSequence() || poses.size() != prims.size()) {
        sr.fail(o, key, "expected as many primitive_poses as primitives");
      }
      for (std::size_t k = 0; k < prims.size(); ++k) {
        const std::string pk = key + ".primitives[" + std::to_string(k) + "]";
        const YAML::Node p = prims[k];
        sr.keys(p, pk, {"type", "dimensions"}, {});
        std::string type = sr.text(p["type"], pk + ".type");
        static const std::map<std::string, std::string> numeric{{"1", "box"}, {"2", "sphere"}, {"3", "cylinder"}, {"4", "cone"}};
        if (const auto it = numeric.find(type); it != numeric.end()) type = it->second;
        for (auto& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        nlohmann::json obs;
        std::string name = prims.size() == 1 ? id : id + "#" + std::to_string(k);
        if (name.size() > static_cast<std::size_t>(kNameLength - 1)) name = name.substr(0, static_cast<std::size_t>(kNameLength - 1));
        if (!names.insert(name).second) out.report.push_back(opt.scene + ": '" + pk + "': the name '" + name + "' repeats");
        obs["name"] = name;
        if (type == "box") {
          const auto d = sr.numbers(p["dimensions"], pk + ".dimensions", 3);
          for (double v : d) {
            if (!(v > 0.0)) sr.fail(p["dimensions"], pk + ".dimensions", "box sizes must be positive");
          }
          obs["type"] = "box";
          obs["size"] = d;
        } else if (type == "cylinder") {
          // shape_msgs/SolidPrimitive: CYLINDER_HEIGHT = 0, CYLINDER_RADIUS = 1.
          const auto d = sr.numbers(p["dimensions"], pk + ".dimensions", 2);
          if (!(d[0] > 0.0 && d[1] > 0.0)) sr.fail(p["dimensions"], pk + ".dimensions", "height and radius must be positive");
          obs["type"] = "cylinder";
          obs["length"] = d[0];
          obs["radius"] = d[1];
        } else if (type == "sphere") {
          const auto d = sr.numbers(p["dimensions"], pk + ".dimensions", 1);
          if (!(d[0] > 0.0)) sr.fail(p["dimensions"], pk + ".dimensions", "the radius must be positive");
          obs["type"] = "sphere";
          obs["radius"] = d[0];
        } else {
          sr.fail(p["type"], pk + ".type", "the checker represents box, cylinder and sphere primitives, not '" + type + "'");
        }
        const Pose w = object_pose * sr.pose(poses[k], key + ".primitive_poses[" + std::to_string(k) + "]");
        obs["xyz"] = vec_json(w.t);
        obs["rpy"] = vec_json(rpy_of(w.R));
        obstacles.push_back(obs);
      }
    }
  }
  if (static_cast<int>(obstacles.size()) > kMaxObstacles) {
    throw ImportError(opt.scene + ": " + std::to_string(obstacles.size()) + " obstacles, more than kMaxObstacles (" +
                          std::to_string(kMaxObstacles) + ")",
                      kExitCapacity);
  }

  // ---- the request ----------------------------------------------------------------
  const YAML::Node req = load_yaml_strict(opt.request);
  Reader rr(opt.request, out.report);
  rr.keys(req, "", {"start_state", "goal_constraints", "path_constraints", "trajectory_constraints", "group_name"},
          {{"workspace_parameters", "handplan plans in joint space"},
           {"planner_id", "the planner is chosen by handplan plan --planner"},
           {"num_planning_attempts", ""},
           {"allowed_planning_time", ""},
           {"max_velocity_scaling_factor", "execution limits are the robot's limits file"},
           {"max_acceleration_scaling_factor", ""},
           {"pipeline_id", ""},
           {"reference_trajectories", ""},
           {"max_cartesian_speed", ""},
           {"cartesian_speed_end_effector_link", ""}});
  rr.must_be_empty(req, "path_constraints", "path_constraints", "path constraints are not supported");
  rr.must_be_empty(req, "trajectory_constraints", "trajectory_constraints", "trajectory constraints are not supported");
  if (req["group_name"]) rr.note("group_name", "'" + req["group_name"].Scalar() + "': the robot file's arm DOF are planned");
  std::vector<double> start(static_cast<std::size_t>(robot->arm_dofs), std::nan(""));
  const YAML::Node ss = req["start_state"];
  if (!ss) rr.fail(req, "start_state", "missing: the start configuration");
  rr.keys(ss, "start_state", {"joint_state", "multi_dof_joint_state"}, {{"attached_collision_objects", ""}, {"is_diff", ""}});
  rr.must_be_empty(ss, "attached_collision_objects", "start_state.attached_collision_objects", "attached objects are not supported");
  const YAML::Node js = ss["joint_state"];
  if (!js) rr.fail(ss, "start_state.joint_state", "missing");
  rr.keys(js, "start_state.joint_state", {"name", "position"}, {{"velocity", ""}, {"effort", ""}, {"header", ""}});
  const YAML::Node jn = js["name"], jp = js["position"];
  if (!jn || !jn.IsSequence() || !jp || !jp.IsSequence() || jn.size() != jp.size()) {
    rr.fail(js, "start_state.joint_state", "expected lists 'name' and 'position' of one length");
  }
  std::vector<std::string> ignored;
  for (std::size_t i = 0; i < jn.size(); ++i) {
    const std::string j = rr.text(jn[i], "start_state.joint_state.name[" + std::to_string(i) + "]");
    const double v = rr.number(jp[i], "start_state.joint_state.position[" + std::to_string(i) + "]");
    const auto it = dof_by_joint.find(j);
    if (it == dof_by_joint.end()) {
      ignored.push_back(j);
      continue;
    }
    start[static_cast<std::size_t>(it->second)] = v;
  }
  if (!ignored.empty()) {
    std::string list;
    for (const auto& j : ignored) list += (list.empty() ? "" : ", ") + j;
    rr.note("start_state.joint_state", "not DOF of the robot (fixed there), ignored: " + list);
  }
  for (int d = 0; d < robot->arm_dofs; ++d) {
    if (std::isnan(start[static_cast<std::size_t>(d)])) {
      rr.fail(js, "start_state.joint_state", "no value for the robot's DOF '" + info.dof_urdf_names[static_cast<std::size_t>(d)] + "'");
    }
  }
  if (const YAML::Node md = ss["multi_dof_joint_state"]) {
    rr.keys(md, "start_state.multi_dof_joint_state", {"joint_names", "transforms"}, {{"twist", ""}, {"wrench", ""}, {"header", ""}});
    const YAML::Node tr = md["transforms"];
    for (std::size_t i = 0; tr && i < tr.size(); ++i) {
      const std::string key = "start_state.multi_dof_joint_state.transforms[" + std::to_string(i) + "]";
      Pose p;
      if (tr[i]["translation"]) {
        const auto v = rr.numbers(tr[i]["translation"], key + ".translation", 3);
        p.t = Vec3(v[0], v[1], v[2]);
      }
      if (tr[i]["rotation"]) {
        const auto q = rr.numbers(tr[i]["rotation"], key + ".rotation", 4);
        p.R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
      }
      if (!is_identity(p)) rr.fail(tr[i], key, "a virtual joint away from the identity moves the robot: not supported");
    }
    if (md["joint_names"] && md["joint_names"].size() > 0) {
      rr.note("start_state.multi_dof_joint_state", "'" + md["joint_names"][0].Scalar() + "' at the identity: the robot's base stays put");
    }
  }
  const YAML::Node gc = req["goal_constraints"];
  if (!gc || !gc.IsSequence() || gc.size() != 1) {
    rr.fail(gc ? gc : req, "goal_constraints", "expected exactly one goal (a full joint goal)");
  }
  const YAML::Node g = gc[0];
  rr.keys(g, "goal_constraints[0]", {"joint_constraints", "position_constraints", "orientation_constraints", "visibility_constraints"},
          {{"name", ""}});
  for (const char* k : {"position_constraints", "orientation_constraints", "visibility_constraints"}) {
    rr.must_be_empty(g, k, std::string("goal_constraints[0].") + k, "not a joint goal: only joint_constraints are supported");
  }
  std::vector<double> goal(static_cast<std::size_t>(robot->arm_dofs), std::nan(""));
  const YAML::Node jc = g["joint_constraints"];
  if (!jc || !jc.IsSequence()) rr.fail(g, "goal_constraints[0].joint_constraints", "expected a list of joint constraints");
  for (std::size_t i = 0; i < jc.size(); ++i) {
    const std::string key = "goal_constraints[0].joint_constraints[" + std::to_string(i) + "]";
    rr.keys(jc[i], key, {"joint_name", "position"}, {{"tolerance_above", ""}, {"tolerance_below", ""}, {"weight", ""}});
    const std::string j = rr.text(jc[i]["joint_name"], key + ".joint_name");
    const auto it = dof_by_joint.find(j);
    if (it == dof_by_joint.end()) rr.fail(jc[i]["joint_name"], key + ".joint_name", "the robot has no DOF '" + j + "'");
    if (!jc[i]["position"]) rr.fail(jc[i], key, "missing 'position'");
    goal[static_cast<std::size_t>(it->second)] = rr.number(jc[i]["position"], key + ".position");
  }
  for (int d = 0; d < robot->arm_dofs; ++d) {
    if (std::isnan(goal[static_cast<std::size_t>(d)])) {
      rr.fail(jc, "goal_constraints[0].joint_constraints",
              "not a full joint goal: no value for the robot's DOF '" + info.dof_urdf_names[static_cast<std::size_t>(d)] + "'");
    }
  }

  // ---- the scenario ---------------------------------------------------------------
  nlohmann::json doc;
  doc["format"] = "handplan-scenario/1";
  doc["name"] = opt.name.empty() ? stem(opt.scene) : opt.name;
  doc["description"] = "Imported by handplan import-moveit from " + opt.scene + " and " + opt.request;
  const std::string out_dir = opt.output.empty() ? std::string(".") : dir_of(opt.output);
  doc["robot"] = relative_path(opt.robot, out_dir);
  if (doc["robot"].get<std::string>().find('/') == std::string::npos) doc["robot"] = "./" + doc["robot"].get<std::string>();
  doc["angles"] = "rad";
  doc["obstacles"] = obstacles;
  doc["start"] = {{"arm", start}};
  doc["goal"] = {{"arm", goal}};
  out.scenario = doc;
  return out;
}

}  // namespace handplan::import
