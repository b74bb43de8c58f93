#include "view_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/trajectory.hpp"
#include "limits_io.hpp"
#include "mesh_fit.hpp"
#include "validate_path.hpp"
#include "visual_meshes.hpp"

namespace handplan::view {
namespace {

// Six decimals: a micrometre, a millionth of a quaternion component; keeps the
// page small without a visible difference.
double rounded(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::json vec_json(const Vec3& v) { return {rounded(v.x()), rounded(v.y()), rounded(v.z())}; }

void append_pose(const Pose& p, nlohmann::json& out) {
  const Eigen::Quaterniond q(p.R);
  for (double v : {p.t.x(), p.t.y(), p.t.z(), q.x(), q.y(), q.z(), q.w()}) out.push_back(rounded(v));
}

nlohmann::json pose_json(const Pose& p) {
  nlohmann::json out = nlohmann::json::array();
  append_pose(p, out);
  return out;
}

// A shape in its own frame: primitives by their sizes, a convex shape as the
// triangles of its vertices' hull (the hull the narrow phase tests).
nlohmann::json shape_json(const Shape& s) {
  nlohmann::json out{{"type", shape_type_name(s.type)}};
  switch (s.type) {
    case ShapeType::Sphere: out["radius"] = rounded(s.radius); break;
    case ShapeType::Capsule:
    case ShapeType::Cylinder:
      out["radius"] = rounded(s.radius);
      out["half_length"] = rounded(s.half_length);
      break;
    case ShapeType::Box: out["half_extents"] = vec_json(s.half_extents); break;
    case ShapeType::Convex: {
      std::vector<Vec3> pts(s.vertices.begin(), s.vertices.begin() + s.vertex_count);
      nlohmann::json verts = nlohmann::json::array(), faces = nlohmann::json::array();
      try {
        const mesh_fit::Polytope hull = mesh_fit::convex_hull(pts);
        for (const Vec3& v : hull.vertices) verts.push_back(vec_json(v));
        for (const auto& f : hull.faces) faces.push_back({f[0], f[1], f[2]});
      } catch (const std::exception&) {
        // A flat or degenerate vertex set has no solid hull: drawn as points.
        for (const Vec3& v : pts) verts.push_back(vec_json(v));
      }
      out["vertices"] = verts;
      out["faces"] = faces;
      break;
    }
  }
  return out;
}

// Points whose hull holds the shape, in its own frame (for the camera's reach
// and the test's projected boxes).
std::vector<Vec3> hull_points(const Shape& s) {
  Vec3 h = Vec3::Zero();
  switch (s.type) {
    case ShapeType::Sphere: h = Vec3::Constant(s.radius); break;
    case ShapeType::Capsule: h = Vec3(s.radius, s.radius, s.half_length + s.radius); break;
    case ShapeType::Cylinder: h = Vec3(s.radius, s.radius, s.half_length); break;
    case ShapeType::Box: h = s.half_extents; break;
    case ShapeType::Convex: return {s.vertices.begin(), s.vertices.begin() + s.vertex_count};
  }
  std::vector<Vec3> out;
  for (int k = 0; k < 8; ++k) out.emplace_back(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z());
  return out;
}

// Obstacles' colours: none of them red (a contact) or orange (the robot).
const char* obstacle_colour(int i) {
  static const char* const palette[] = {"#3b7dd8", "#3fae5a", "#9b59d0", "#1fb5b5", "#d6c72e", "#d04fa0"};
  return palette[i % 6];
}
constexpr const char* kRobotColour = "#e8892b";
constexpr const char* kContactColour = "#ff1a1a";

// Where the path is at time t: a sample of the timed trajectory, or, without
// limits, one second per segment at constant speed along it.
struct Timing {
  std::unique_ptr<DefaultTrajectory> traj;  // null: nominal timing
  const std::vector<DofVector>* path = nullptr;
  double duration() const {
    if (traj) return traj->duration();
    return path->size() > 1 ? static_cast<double>(path->size() - 1) : 0.0;
  }
  double waypoint_time(int i) const { return traj ? traj->waypoint_time(i) : static_cast<double>(i); }
  // q at time t; `segment` and `u` say where on the path it is.
  DofVector at(double t, int* segment, double* u) const {
    const auto& p = *path;
    if (p.size() == 1) {
      *segment = 0;
      *u = 0.0;
      return p.front();
    }
    if (traj) {
      TrajectorySample s;
      traj->evaluate(t, &s);
      *segment = s.segment;
      *u = s.u;
      return s.position;
    }
    const double tc = std::clamp(t, 0.0, duration());
    const int seg = std::min(static_cast<int>(std::floor(tc)), static_cast<int>(p.size()) - 2);
    *segment = seg;
    *u = tc - seg;
    const auto i = static_cast<std::size_t>(seg);
    return p[i] + *u * (p[i + 1] - p[i]);
  }
  // The time at which segment `seg` reaches path parameter u.
  double time_of(int seg, double u) const {
    if (!traj) return seg + u;
    const SegmentProfile& prof = traj->segment(seg);
    double lo = 0.0, hi = prof.duration;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (evaluate_profile(prof, mid).u < u ? lo : hi) = mid;
    }
    return prof.start + 0.5 * (lo + hi);
  }
};

}  // namespace

ViewRequest request_for_run(const io::ScenarioFile& s, const PlanResult& result, RunInfo run) {
  ViewRequest req;
  req.scenario = &s;
  req.has_run = true;
  run.status = status_name(result.status);
  run.solved = result.solved;
  if (!result.solved) run.dimension = -1;
  req.run = std::move(run);
  const PlanningSpace space(s.robot.get());
  for (std::size_t i = 0; i < result.path.size(); ++i) {
    DofVector q;
    space.to_joints(result.path[i], q);
    if (i == 0) q = s.start.q;
    if (i + 1 == result.path.size()) q = s.goal.q;
    req.path.push_back(q);
  }
  return req;
}

RunInfo run_info_from_result(const std::string& result_file) {
  const nlohmann::json doc = io::read_json_file(result_file);
  RunInfo r;
  r.source = result_file;
  auto text = [&](const char* key) { return doc.contains(key) && doc[key].is_string() ? doc[key].get<std::string>() : ""; };
  r.planner = text("planner");
  r.mode = text("mode");
  r.status = text("status");
  if (doc.contains("seed") && doc["seed"].is_number_integer()) r.seed = doc["seed"].get<long long>();
  if (doc.contains("dimension") && doc["dimension"].is_number_integer()) r.dimension = doc["dimension"].get<int>();
  if (doc.contains("solved") && doc["solved"].is_boolean()) r.solved = doc["solved"].get<bool>();
  return r;
}

nlohmann::json view_data(const ViewRequest& req) {
  const io::ScenarioFile& s = *req.scenario;
  const RobotModel& robot = *s.robot;
  const Scene& scene = *s.scene;
  for (std::size_t i = 0; i < req.path.size(); ++i) {
    if (req.path[i].size() != robot.dof_count) {
      throw ViewError("waypoint " + std::to_string(i) + " has " + std::to_string(req.path[i].size()) +
                      " values, the robot " + robot.name.c_str() + " has " + std::to_string(robot.dof_count) + " DOF");
    }
  }
  const std::vector<DofVector> path = req.path.empty() ? std::vector<DofVector>{s.start.q} : req.path;

  Timing timing;
  timing.path = &path;
  std::string timing_kind = "nominal";
  const std::string limits_file = io::limits_path_for_robot_file(s.robot_info.path);
  if (path.size() > 1 && std::filesystem::exists(limits_file)) {
    const MotionLimits limits = io::load_limits(limits_file, robot);
    timing.traj = std::make_unique<DefaultTrajectory>();
    const Status st = timing.traj->compute(path.data(), path.size(), limits);
    if (st != Status::Ok) {
      throw ViewError(std::string("the path's trajectory: ") + status_name(st) + " (" + std::to_string(path.size()) +
                      " waypoints, at most " + std::to_string(kPathCapacity) + ")");
    }
    timing_kind = "limits";
  }

  nlohmann::json out;
  out["format"] = "handplan-view/1";
  out["scenario"] = {{"name", s.name}, {"file", s.path}, {"robot", robot.name.c_str()}};
  if (req.has_run) {
    const RunInfo& r = req.run;
    out["run"] = {{"planner", r.planner},
                  {"mode", r.mode},
                  {"seed", r.seed >= 0 ? nlohmann::json(r.seed) : nlohmann::json(nullptr)},
                  {"dimension", r.dimension >= 0 ? nlohmann::json(r.dimension) : nlohmann::json(nullptr)},
                  {"status", r.status},
                  {"solved", r.solved},
                  {"source", r.source}};
  } else {
    out["run"] = nullptr;
  }
  out["timing"] = timing_kind;
  out["duration"] = rounded(timing.duration());
  out["colours"] = {{"robot", kRobotColour}, {"contact", kContactColour}};

  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  auto reach = [&](const Pose& p, const Shape& sh) {
    for (const Vec3& v : hull_points(sh)) {
      lo = lo.cwiseMin(p.apply(v));
      hi = hi.cwiseMax(p.apply(v));
    }
  };

  nlohmann::json obstacles = nlohmann::json::array();
  for (int i = 0; i < scene.count; ++i) {
    const Obstacle& o = scene.obstacles[static_cast<std::size_t>(i)];
    obstacles.push_back({{"name", o.name.c_str()}, {"colour", obstacle_colour(i)}, {"shape", shape_json(o.shape)},
                         {"pose", pose_json(o.shape.local)}});
    reach(o.shape.local, o.shape);
  }
  out["obstacles"] = obstacles;

  nlohmann::json shapes = nlohmann::json::array();
  for (int i = 0; i < robot.shape_count; ++i) {
    const RobotShape& rs = robot.shapes[static_cast<std::size_t>(i)];
    shapes.push_back({{"name", rs.name.c_str()},
                      {"frame", robot.frames[static_cast<std::size_t>(rs.frame)].name.c_str()},
                      {"hand", rs.hand},
                      {"shape", shape_json(rs.shape)}});
  }
  out["robot"] = {{"name", robot.name.c_str()}, {"shapes", shapes}};

  // Visual meshes, where the robot file names ones that exist; their poses
  // are their frames' (frames.visual_poses, one 7-number pose per instance).
  const VisualMeshes visual = load_visual_meshes(robot, s.robot_info);
  if (visual.available) {
    nlohmann::json meshes = nlohmann::json::array(), instances = nlohmann::json::array();
    for (const auto& m : visual.meshes) {
      nlohmann::json verts = nlohmann::json::array();
      for (double x : m.vertices) verts.push_back(std::round(x * 1e5) / 1e5);  // 10 micrometres
      meshes.push_back({{"file", m.file}, {"vertices", verts}, {"triangles", m.triangles}});
    }
    for (const auto& in : visual.instances) {
      instances.push_back({{"frame", robot.frames[static_cast<std::size_t>(in.frame)].name.c_str()}, {"mesh", in.mesh}});
    }
    out["visual"] = {{"available", true}, {"dir", visual.dir}, {"meshes", meshes}, {"instances", instances}};
  } else if (visual.declared) {
    out["visual"] = {{"available", false}, {"reason", visual.missing_reason}};
  } else {
    out["visual"] = {{"available", false}, {"reason", "the robot file names no visual meshes"}};
  }

  // The frames: fixed steps in time, every waypoint and the first contact.
  std::vector<double> times;
  const double duration = timing.duration();
  int steps = static_cast<int>(std::ceil(duration * req.frames_per_second));
  steps = std::clamp(steps, 0, std::max(1, req.max_frames));
  for (int k = 0; k <= steps; ++k) times.push_back(steps == 0 ? 0.0 : duration * k / steps);
  nlohmann::json waypoints = nlohmann::json::array();
  if (!req.path.empty()) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      const double t = timing.waypoint_time(static_cast<int>(i));
      times.push_back(t);
      waypoints.push_back({{"index", i}, {"t", rounded(t)}});
    }
  }

  out["validation"] = nullptr;
  if (req.path.size() >= 2) {
    const io::PathCheck check =
        io::validate_path(robot, scene, req.path, io::default_validate_resolution(s.robot_info));
    nlohmann::json v{{"valid", check.valid}, {"samples", check.samples}};
    if (!check.valid) {
      const double t = timing.time_of(check.bad_segment, check.bad_t);
      times.push_back(t);
      v["reason"] = check.reason;
      v["segment"] = check.bad_segment;
      v["u"] = rounded(check.bad_t);
      v["t"] = t;
      const Contact& c = check.contact;
      if (c.kind != ContactKind::None) {
        const bool scene_contact = c.kind == ContactKind::Scene;
        v["contact"] = {{"kind", scene_contact ? "scene" : "self"},
                        {"a", c.a},
                        {"b", c.b},
                        {"a_name", robot.shapes[static_cast<std::size_t>(c.a)].name.c_str()},
                        {"b_name", scene_contact ? scene.obstacles[static_cast<std::size_t>(c.b)].name.c_str()
                                                 : robot.shapes[static_cast<std::size_t>(c.b)].name.c_str()}};
      } else {
        v["contact"] = nullptr;
      }
    }
    out["validation"] = v;
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return std::fabs(a - b) < 1e-9; }),
              times.end());

  auto poses = std::make_unique<FramePoses>();
  auto visual_poses = [&](nlohmann::json& row) {
    for (const auto& in : visual.instances) append_pose(poses->world[static_cast<std::size_t>(in.frame)], row);
  };
  auto shape_poses = [&](const DofVector& q, nlohmann::json& row) {
    forward_kinematics(robot, q, *poses);
    for (int i = 0; i < robot.shape_count; ++i) {
      const RobotShape& rs = robot.shapes[static_cast<std::size_t>(i)];
      const Pose w = poses->world[static_cast<std::size_t>(rs.frame)] * rs.shape.local;
      append_pose(w, row);
      reach(w, rs.shape);
    }
  };
  nlohmann::json t_json = nlohmann::json::array(), seg_json = nlohmann::json::array(), u_json = nlohmann::json::array(),
                 pose_rows = nlohmann::json::array(), visual_rows = nlohmann::json::array();
  for (double t : times) {
    int seg = 0;
    double u = 0.0;
    const DofVector q = timing.at(t, &seg, &u);
    nlohmann::json row = nlohmann::json::array();
    shape_poses(q, row);
    nlohmann::json vrow = nlohmann::json::array();
    visual_poses(vrow);
    visual_rows.push_back(vrow);
    t_json.push_back(t);
    seg_json.push_back(seg);
    u_json.push_back(rounded(u));
    pose_rows.push_back(row);
  }
  out["frames"] = {{"t", t_json}, {"segment", seg_json}, {"u", u_json}, {"poses", pose_rows}, {"visual_poses", visual_rows}};
  out["waypoints"] = waypoints;
  nlohmann::json goal = nlohmann::json::array(), goal_visual = nlohmann::json::array();
  shape_poses(s.goal.q, goal);
  visual_poses(goal_visual);
  out["goal_poses"] = goal;
  out["goal_visual_poses"] = goal_visual;

  // A fixed camera that sees everything: above and in front of the robot's
  // base, aimed at the centre of the box that holds the scene and every pose.
  const double fov_deg = 40.0;
  const Vec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-3);
  const Vec3 dir = Vec3(-0.55, -1.0, 0.6).normalized();
  const double dist = radius / std::sin(0.5 * fov_deg * M_PI / 180.0);
  out["camera"] = {{"position", vec_json(centre + dist * dir)},
                   {"target", vec_json(centre)},
                   {"up", {0, 0, 1}},
                   {"fov_deg", fov_deg},
                   {"near", rounded(std::max(dist - 2 * radius, 1e-3) * 0.5)},
                   {"far", rounded((dist + 2 * radius) * 2)}};
  return out;
}

}  // namespace handplan::view
