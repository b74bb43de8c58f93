#include "scenario_io.hpp"

#include <cmath>
#include <sstream>

#include "planner_params_io.hpp"

namespace handplan::io {
namespace {

std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

Vec3 vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

void read_obstacle(JsonObject& o, std::size_t index, double to_rad, Obstacle& out) {
  const std::string fallback = "obstacle[" + std::to_string(index) + "]";
  const std::string name = o.string_or("name", fallback);
  check_name(name, o.file(), o.path("name"));
  out.name.assign(name.c_str());
  const std::string type = o.string("type");
  Shape& s = out.shape;
  auto positive = [&](const std::string& key) {
    const double v = o.number(key);
    if (!(v > 0.0)) o.fail(key, "a positive length in metres");
    return v;
  };
  if (type == "box") {
    s.type = ShapeType::Box;
    const auto size = o.numbers("size", 3);
    for (double v : size) {
      if (!(v > 0.0)) o.fail("size", "three positive full extents in metres");
    }
    s.half_extents = 0.5 * vec3(size);
  } else if (type == "cylinder" || type == "capsule") {
    s.type = type == "cylinder" ? ShapeType::Cylinder : ShapeType::Capsule;
    s.radius = positive("radius");
    s.half_length = 0.5 * o.number("length");
    if (type == "cylinder" && !(s.half_length > 0.0)) o.fail("length", "a positive length in metres");
    if (s.half_length < 0.0) o.fail("length", "a non-negative length in metres");
  } else if (type == "sphere") {
    s.type = ShapeType::Sphere;
    s.radius = positive("radius");
  } else if (type == "convex") {
    s.type = ShapeType::Convex;
    const auto& verts = o.at("vertices");
    if (!verts.is_array() || verts.size() < 4) o.fail("vertices", "an array of at least 4 [x, y, z] vertices");
    if (verts.size() > static_cast<std::size_t>(kMaxHullVertices)) {
      o.fail_capacity("vertices", "at most " + std::to_string(kMaxHullVertices) + " vertices (kMaxHullVertices), got " +
                                      std::to_string(verts.size()));
    }
    s.vertex_count = static_cast<int>(verts.size());
    for (std::size_t v = 0; v < verts.size(); ++v) {
      s.vertices[v] = vec3(as_numbers(verts[v], o.file(), o.path("vertices[" + std::to_string(v) + "]"), 3));
    }
  } else {
    o.fail("type", "one of \"box\", \"cylinder\", \"capsule\", \"sphere\", \"convex\"; got " + printable(type));
  }
  const Vec3 xyz = vec3(o.numbers("xyz", 3));
  Mat3 R = Mat3::Identity();
  if (type != "sphere" || o.has("rpy")) {
    const auto r = o.has("rpy") ? o.numbers("rpy", 3) : std::vector<double>{0, 0, 0};
    R = rpy(r[0] * to_rad, r[1] * to_rad, r[2] * to_rad);
  }
  s.local = Pose{R, xyz};
  finalize_shape(s);
  o.reject_unknown_keys();
}

GivenConfig read_config(JsonObject& c, const RobotModel& robot, double to_rad) {
  GivenConfig g;
  g.arm = c.numbers("arm", static_cast<std::size_t>(robot.arm_dofs));
  // An arm-only robot's configurations have no hand (or an empty one).
  if (robot.hand_dofs > 0) {
    g.hand = c.numbers("hand", static_cast<std::size_t>(robot.hand_dofs));
  } else if (c.has("hand") && !(c.at("hand").is_array() && c.at("hand").empty())) {
    c.fail("hand", "no hand values: the robot has no hand DOF (leave \"hand\" out, or give [])");
  }
  g.q.resize(robot.dof_count);
  for (int i = 0; i < robot.arm_dofs; ++i) g.q[i] = g.arm[static_cast<std::size_t>(i)] * to_rad;
  for (int i = 0; i < robot.hand_dofs; ++i) g.q[robot.arm_dofs + i] = g.hand[static_cast<std::size_t>(i)] * to_rad;
  c.reject_unknown_keys();
  return g;
}

// The scenario's block on top of the robot file's defaults (s.params starts
// as those, see load_scenario).
void read_planner(JsonObject& p, ScenarioFile& s) {
  const PlannerBlockLimits limits{s.robot->pmd.dims, s.robot->max_edge_resolution, s.robot->name.c_str()};
  read_planner_block(p, s.params, &s.seed_given, limits);
}

}  // namespace

double angle_to_rad(const ScenarioFile& s) { return s.angle_unit == "deg" ? M_PI / 180.0 : 1.0; }

namespace {
std::unique_ptr<RobotModel> load_robot_file(const std::string& robot_path, RobotInfo* info) {
  return load_robot(robot_path, info);
}
}  // namespace

ScenarioFile load_scenario(const std::string& path) {
  return scenario_from_json(read_json_file(path), path, load_robot_file, dir_of(path));
}

ScenarioFile load_scenario_json(const nlohmann::json& doc, const std::string& path, const std::string& base_dir) {
  return scenario_from_json(doc, path, load_robot_file, base_dir);
}

ScenarioFile scenario_from_json(const nlohmann::json& doc, const std::string& path, const RobotLoader& load) {
  return scenario_from_json(doc, path, load, dir_of(path));
}

ScenarioFile scenario_from_json(const nlohmann::json& doc, const std::string& path, const RobotLoader& load,
                                const std::string& base_dir) {
  ScenarioFile s;
  s.path = path;
  JsonObject top(doc, path, "");
  const std::string format = top.string("format");
  if (format != "handplan-scenario/1") top.fail("format", "\"handplan-scenario/1\", got " + printable(format));
  s.name = top.string("name");
  for (unsigned char c : s.name) {
    if (c < 0x20 || c == 0x7f) top.fail("name", "a name without control characters, got " + printable(s.name));
  }
  s.robot_ref = top.string("robot");
  s.angle_unit = top.string("angles");
  if (s.angle_unit != "deg" && s.angle_unit != "rad") top.fail("angles", "\"deg\" or \"rad\"");
  const double to_rad = angle_to_rad(s);
  top.string_or("description", "");

  const std::string robot_path = resolve_robot_path(s.robot_ref, base_dir);
  if (robot_path.empty()) {
    std::string dirs;
    for (const auto& d : robot_search_dirs()) dirs += " " + d;
    top.fail("robot", "a robot name found in" + dirs + ", or a path to a robot file; " + printable(s.robot_ref) + " is neither");
  }
  try {
    s.robot = load(robot_path, &s.robot_info);
  } catch (const CapacityError& e) {
    throw CapacityError(path + ": key 'robot': the robot file failed to load: " + e.what());
  } catch (const LoadError& e) {
    throw LoadError(path + ": key 'robot': the robot file failed to load: " + e.what());
  }
  if (!s.robot_info.prismatic_dofs.empty() && s.angle_unit != "rad") {
    top.fail("angles", "\"rad\": the robot has a prismatic DOF (in metres), which an angle unit cannot scale");
  }

  s.scene = std::make_unique<Scene>();
  const auto& obstacles = top.at("obstacles");
  if (!obstacles.is_array()) top.fail("obstacles", "an array of obstacle objects");
  if (obstacles.size() > static_cast<std::size_t>(kMaxObstacles)) {
    top.fail_capacity("obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles (kMaxObstacles), got " +
                                       std::to_string(obstacles.size()));
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    JsonObject o(obstacles[i], path, "obstacles[" + std::to_string(i) + "]");
    read_obstacle(o, i, to_rad, s.scene->obstacles[i]);
    // Contacts name obstacles: two of one name could not be told apart.
    for (std::size_t k = 0; k < i; ++k) {
      if (std::string(s.scene->obstacles[k].name.c_str()) == s.scene->obstacles[i].name.c_str()) {
        o.fail("name", "a name no other obstacle has; " + printable(s.scene->obstacles[i].name.c_str()) +
                           " is the name of obstacles[" + std::to_string(k) + "]");
      }
    }
    s.scene->count = static_cast<int>(i + 1);
  }

  // The robot's planner defaults first; the scenario's block overrides them.
  s.params = s.robot_info.planner;

  JsonObject start = top.object("start");
  s.start = read_config(start, *s.robot, to_rad);
  JsonObject goal = top.object("goal");
  s.goal = read_config(goal, *s.robot, to_rad);
  if (top.has("planner")) {
    JsonObject planner = top.object("planner");
    read_planner(planner, s);
  }
  top.reject_unknown_keys();
  return s;
}

std::string range_violation(const ScenarioFile& s, const GivenConfig& c, const std::string& which) {
  const RobotModel& r = *s.robot;
  for (int i = 0; i < r.dof_count; ++i) {
    const DofModel& d = r.dofs[static_cast<std::size_t>(i)];
    const double q = c.q[i];
    // A hair of slack for values written at the limit in degrees.
    const double slack = 1e-9;
    if (!(q >= d.lower - slack && q <= d.upper + slack)) {
      const bool arm = i < r.arm_dofs;
      const double f = 1.0 / angle_to_rad(s);
      std::ostringstream m;
      m << which << "." << (arm ? "arm" : "hand") << "[" << (arm ? i : i - r.arm_dofs) << "] ("
        << d.name.c_str() << ") = " << q * f << " " << s.angle_unit << ": outside its range " << d.lower * f
        << " .. " << d.upper * f << " " << s.angle_unit;
      return m.str();
    }
  }
  return std::string();
}

std::string pmd_map_violation(const ScenarioFile& s, const GivenConfig& c, const std::string& which) {
  const RobotModel& r = *s.robot;
  if (r.hand_dofs == 0) return std::string();  // no hand, no PMD map
  HandVector hand;
  for (int i = 0; i < kHandDofs; ++i) {
    hand[i] = normalize(r.dofs[static_cast<std::size_t>(r.arm_dofs + i)], c.q[r.arm_dofs + i]);
  }
  PmdVector glove;
  int broken = -1;
  const Status st = glove_from_hand(r.pmd, hand, glove, &broken);
  if (st == Status::Ok) return std::string();
  std::ostringstream m;
  m << which << ".hand: the posture is not reachable by the PMD map (" << status_name(st) << ")";
  if (broken >= 0) {
    const DofModel& d = r.dofs[static_cast<std::size_t>(r.arm_dofs + broken)];
    HandVector back;
    hand_from_glove(r.pmd, glove, back);
    const double f = 1.0 / angle_to_rad(s);
    m << ": " << d.name.c_str() << " = " << c.q[r.arm_dofs + broken] * f << " " << s.angle_unit
      << " but the map gives " << denormalize(d, back[broken]) * f << " " << s.angle_unit;
    const int coord = r.pmd.coordinate[static_cast<std::size_t>(broken)];
    if (coord < 0) {
      m << " (the DOF is held at its map value)";
    } else {
      m << " (it shares glove coordinate " << coord << " with another DOF)";
    }
  }
  return m.str();
}

}  // namespace handplan::io
