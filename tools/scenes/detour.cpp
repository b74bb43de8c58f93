#include "detour.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "clutter.hpp"
#include "contact_text.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"
#include "scenario_io.hpp"
#include "scene_checks.hpp"
#include "validate_path.hpp"

namespace handplan::scenes {
namespace {

const char* const kHandPoints[] = {"thumb_distal", "index_distal", "middle_distal", "ring_distal", "palm"};

double round_places(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

// The world point of a hand frame at q: a fingertip, or the palm's centre.
Vec3 hand_point(const io::ScenarioFile& s, const FramePoses& poses, const char* frame) {
  const int f = find_frame(*s.robot, frame);
  if (f < 0) throw io::LoadError(s.path + ": the robot has no frame '" + frame + "'");
  const Vec3 local = std::string(frame) == "palm" ? Vec3(0.32, 0.0, 0.0) : s.robot_info.fingertip;
  return poses.world[static_cast<std::size_t>(f)].apply(local);
}

// The points of a rigid shape (in its frame) a blocker may be put around: a
// capsule's or cylinder's axis, a hull's vertices, a box's centre, a sphere's centre.
void rigid_points(const Shape& shape, std::vector<Vec3>& out) {
  out.clear();
  if (shape.type == ShapeType::Capsule || shape.type == ShapeType::Cylinder) {
    for (int k = 0; k <= 8; ++k) out.push_back(shape.local.apply(Vec3(0.0, 0.0, shape.half_length * (k / 4.0 - 1.0))));
  } else if (shape.type == ShapeType::Convex) {
    for (int v = 0; v < shape.vertex_count; ++v) out.push_back(shape.local.apply(shape.vertices[static_cast<std::size_t>(v)]));
  } else {
    out.push_back(shape.local.t);
  }
}

struct RigidPoint {
  int shape = -1;
  Vec3 at_mid = Vec3::Zero();
  double clearance = 0.0;  // m: a box side that keeps clear of the shape at start and goal (about)
  double spread = 0.0;     // m: how far the point moves over the tube's box at the layer
};

// The rigid point at q_mid that lies farthest from its own positions at
// q_start and q_goal: a blocker around it can leave start and goal free.
RigidPoint farthest_rigid_point(const RobotModel& robot, const DofVector& q_start, const DofVector& q_mid,
                                const DofVector& q_goal, double rho) {
  FramePoses ps, pm, pg;
  forward_kinematics(robot, q_start, ps);
  forward_kinematics(robot, q_mid, pm);
  forward_kinematics(robot, q_goal, pg);
  // The tube box's corners at the layer (rho normalized around q_mid's arm).
  const int a = robot.arm_dofs;
  std::vector<FramePoses> corners(static_cast<std::size_t>(1) << a);
  for (std::size_t c = 0; c < corners.size(); ++c) {
    DofVector q = q_mid;
    for (int i = 0; i < a; ++i) {
      const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
      const double x = normalize(d, q_mid[i]) + (((c >> i) & 1) ? rho : -rho);
      q[i] = denormalize(d, std::fmin(1.0, std::fmax(0.0, x)));
    }
    forward_kinematics(robot, q, corners[c]);
  }
  RigidPoint best;
  std::vector<Vec3> pts;
  for (int sh = 0; sh < robot.shape_count; ++sh) {
    if (!rigid_shape(robot, sh)) continue;
    const RobotShape& rs = robot.shapes[static_cast<std::size_t>(sh)];
    rigid_points(rs.shape, pts);
    const auto f = static_cast<std::size_t>(rs.frame);
    // About how far the shape reaches beyond its axis: its bound radius and the scene padding.
    const double reach = rs.bound_radius + robot.scene_padding;
    for (const Vec3& local : pts) {
      const Vec3 m = pm.world[f].apply(local);
      const double d = std::fmin((m - ps.world[f].apply(local)).norm(), (m - pg.world[f].apply(local)).norm());
      double spread = 0.0;
      for (const FramePoses& c : corners) spread = std::fmax(spread, (c.world[f].apply(local) - m).norm());
      // The box must hold the point's spread and stay clear of the shape at start and goal.
      if (d - reach - spread > best.clearance - best.spread) {
        best.shape = sh;
        best.at_mid = m;
        best.clearance = d - reach;
        best.spread = spread;
      }
    }
  }
  best.clearance *= 2.0;  // box sides: twice the distances around the point
  best.spread *= 2.0;
  return best;
}

// What one draw is checked with: the robot's checker on a scene being built.
struct Workbench {
  const io::ScenarioFile& s;
  std::unique_ptr<ConfigChecker> checker = std::make_unique<ConfigChecker>();
  std::unique_ptr<Scene> scene = std::make_unique<Scene>();
  std::unique_ptr<RrtConnectPlanner<>> reference = std::make_unique<RrtConnectPlanner<>>();
  std::unique_ptr<PlanResult> result = std::make_unique<PlanResult>();

  explicit Workbench(const io::ScenarioFile& file) : s(file) {
    if (checker->init(s.robot.get(), scene.get()) != Status::Ok ||
        reference->init(s.robot.get(), scene.get()) != Status::Ok) {
      throw io::LoadError(s.path + ": the collision world rejected the robot");
    }
  }
  bool valid(const DofVector& x) { return checker->valid(x); }
  // The checkers keep per-scene data: every change of the scene is bound again.
  void bind() {
    if (checker->set_scene(scene.get()) != Status::Ok || reference->set_scene(scene.get()) != Status::Ok) {
      throw io::LoadError(s.path + ": the collision world rejected the scene");
    }
  }
  void push(const Obstacle& o) {
    scene->obstacles[static_cast<std::size_t>(scene->count++)] = o;
    bind();
  }
  void truncate(int count) {
    scene->count = count;
    bind();
  }
};

// Every reference run solves within the budget, and its path is densely valid.
bool reference_solves(Workbench& w, const DofVector& q_start, const DofVector& q_goal, const DetourOptions& opt,
                      std::vector<std::int64_t>* checks) {
  checks->clear();
  const double resolution = io::default_validate_resolution(w.s.robot_info);
  for (int seed = 1; seed <= opt.reference_runs; ++seed) {
    PlanRequest req;
    req.start = q_start;
    req.goal = q_goal;
    req.params = w.s.params;
    req.params.seed = static_cast<std::uint64_t>(seed);
    req.params.max_checks = opt.reference_checks;
    if (w.reference->plan(req, *w.result) != Status::Ok) return false;
    std::vector<DofVector> path;
    for (const DofVector& x : w.result->path) {
      DofVector q;
      w.checker->space().to_joints(x, q);
      path.push_back(q);
    }
    path.front() = q_start;
    path.back() = q_goal;
    const io::PathCheck pc = io::validate_path(*w.s.robot, *w.scene, path, resolution);
    if (!pc.valid) return false;
    checks->push_back(w.result->collision_checks);
  }
  return true;
}

}  // namespace

DetourResult make_detour(const std::string& base_path, const DetourOptions& opt) {
  if (opt.bars < 0 || opt.reference_runs < 1 || !(opt.blocker_min > 0.0) || opt.blocker_max < opt.blocker_min) {
    throw io::LoadError("make_detour: bad options (bars >= 0, reference_runs >= 1, 0 < blocker_min <= blocker_max)");
  }
  const io::ScenarioFile s = io::load_scenario(base_path);
  std::ifstream in(base_path);
  const nlohmann::ordered_json base = nlohmann::ordered_json::parse(in);
  const double to_rad = io::angle_to_rad(s);
  const int places = to_rad == 1.0 ? 4 : 2;
  const RobotModel& robot = *s.robot;
  const int a = robot.arm_dofs;
  DetourResult out;

  Workbench w(s);
  nlohmann::ordered_json kept = nlohmann::ordered_json::array();
  for (const std::string& name : opt.keep) {
    bool found = false;
    for (int i = 0; i < s.scene->count; ++i) {
      if (name != s.scene->obstacles[static_cast<std::size_t>(i)].name.c_str()) continue;
      w.push(s.scene->obstacles[static_cast<std::size_t>(i)]);
      kept.push_back(base.at("obstacles").at(static_cast<std::size_t>(i)));
      found = true;
    }
    if (!found) throw io::LoadError(base_path + ": --keep: no obstacle named '" + name + "'");
  }
  const int kept_count = w.scene->count;
  if (kept_count + 1 + opt.bars > kMaxObstacles) throw io::LoadError("make_detour: too many obstacles");

  const PlanningSpace& space = w.checker->space();
  DofVector xs_base, xg_base;
  if (space.from_joints(s.start.q, xs_base) != Status::Ok || space.from_joints(s.goal.q, xg_base) != Status::Ok) {
    throw io::LoadError(base_path + ": start or goal outside the planning space");
  }
  Rng rng(opt.seed);
  FramePoses poses;
  long endpoints_hit = 0, unproven = 0, unsolved = 0;  // why draws were refused
  for (;;) {
    // Start and goal: the base's, the arm jittered (rounded as the file will say).
    std::vector<double> arm_start(static_cast<std::size_t>(a)), arm_goal(static_cast<std::size_t>(a));
    DofVector q_start = s.start.q, q_goal = s.goal.q;
    for (int i = 0; i < a; ++i) {
      const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
      for (int end = 0; end < 2; ++end) {
        const double base_x = (end == 0 ? xs_base : xg_base)[i];
        const double x = std::fmin(0.98, std::fmax(0.02, base_x + rng.uniform(-opt.arm_jitter, opt.arm_jitter)));
        const double value = round_places(denormalize(d, x) / to_rad, places);
        (end == 0 ? arm_start : arm_goal)[static_cast<std::size_t>(i)] = value;
        (end == 0 ? q_start : q_goal)[i] = value * to_rad;
      }
    }
    DofVector xs, xg;
    if (space.from_joints(q_start, xs) != Status::Ok || space.from_joints(q_goal, xg) != Status::Ok) continue;
    w.truncate(kept_count);
    if (!w.valid(xs) || !w.valid(xg)) continue;

    // FIND PATH's arm layers (pmd_planner.hpp, step 1), an inner one near the middle.
    const DofVector arm_s = xs.head(a), arm_g = xg.head(a);
    const int k_max = static_cast<int>(std::floor((arm_g - arm_s).norm() / s.params.delta) + 2.0);
    if (k_max < 5 || k_max > kMaxLayers) continue;
    // A few blockers per start and goal before they are drawn again.
    for (int attempt = 0; attempt < 20; ++attempt) {
      if (++out.draws > opt.max_draws) {
        throw io::LoadError("make_detour: no scene after " + std::to_string(opt.max_draws) + " draws (the blocker hit start or goal " +
                            std::to_string(endpoints_hit) + ", the tube not proven blocked " + std::to_string(unproven) +
                            ", the reference did not solve " + std::to_string(unsolved) + ")");
      }
      w.truncate(kept_count);
      const int k = static_cast<int>(std::lround((0.35 + 0.3 * rng.uniform()) * (k_max - 1)));
      const DofVector theta = arm_s + (arm_g - arm_s) * (static_cast<double>(k) / (k_max - 1));
      // The blocker: a box around the point of a rigid shape (an arm link, the
      // palm) at θ_k that lies farthest from where it is at start and goal.
      DofVector q_mid = q_start;
      for (int i = 0; i < a; ++i) q_mid[i] = denormalize(robot.dofs[static_cast<std::size_t>(i)], theta[i]);
      const RigidPoint target = farthest_rigid_point(robot, q_start, q_mid, q_goal, s.params.rho);
      const double smallest = std::fmax(opt.blocker_min, opt.spread_cover * target.spread);
      if (target.shape < 0 || target.clearance < smallest) continue;
      const Vec3 p = target.at_mid;
      Vec3 size;
      const double largest = std::fmin(opt.blocker_max, target.clearance);
      for (int c = 0; c < 3; ++c) size[c] = rng.uniform(smallest, std::fmax(smallest, largest));
      const ObstacleSpec blocker =
          box_obstacle("detour_blocker", p + in_ball(rng, 0.01), random_rotation(rng), size, to_rad);
      w.push(blocker.obstacle);
      if (!w.valid(xs) || !w.valid(xg)) {
        ++endpoints_hit;
        continue;
      }
      const ArmBoxProof proof = prove_tube_layer(robot, *w.scene, theta, s.params.rho);
      if (!proof.proven) {
        ++unproven;
        continue;
      }

      // Bars across the hand's way: through a hand point of the direct motion,
      // across its direction there.
      nlohmann::ordered_json bars = nlohmann::ordered_json::array();
      for (int b = 0; b < opt.bars; ++b) {
        for (int tries = 0; tries < 50; ++tries) {
          const double t = rng.uniform(0.15, 0.85);
          const char* frame = kHandPoints[rng.below(static_cast<std::uint32_t>(std::size(kHandPoints)))];
          DofVector q0, q1;
          space.to_joints(xs + (t - 0.02) * (xg - xs), q0);
          space.to_joints(xs + (t + 0.02) * (xg - xs), q1);
          forward_kinematics(robot, q0, poses);
          const Vec3 p0 = hand_point(s, poses, frame);
          forward_kinematics(robot, q1, poses);
          const Vec3 p1 = hand_point(s, poses, frame);
          Vec3 across = (p1 - p0).cross(in_ball(rng, 1.0));
          if (across.norm() < 1e-9) continue;
          const Mat3 R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), across.normalized()).toRotationMatrix();
          const ObstacleSpec bar = cylinder_obstacle("detour_bar_" + std::to_string(b + 1), 0.5 * (p0 + p1) + in_ball(rng, 0.02),
                                                     R, rng.uniform(0.006, 0.02), rng.uniform(0.25, 0.5), to_rad);
          w.push(bar.obstacle);
          if (w.valid(xs) && w.valid(xg)) {
            bars.push_back(bar.json);
            break;
          }
          w.truncate(w.scene->count - 1);
        }
      }
      if (!reference_solves(w, q_start, q_goal, opt, &out.reference_checks)) {
        ++unsolved;
        continue;
      }

      nlohmann::ordered_json obstacles = kept;
      obstacles.push_back(blocker.json);
      for (const auto& bar : bars) obstacles.push_back(bar);
      out.scenario = base;
      out.scenario["name"] = opt.name.empty() ? "detour-seed" + std::to_string(opt.seed) : opt.name;
      out.scenario["obstacles"] = obstacles;
      out.scenario["start"]["arm"] = arm_start;
      out.scenario["goal"]["arm"] = arm_goal;
      out.blocked_layer = k;
      out.k_max = k_max;
      out.blocker = contact_text(w.checker->world(), Contact{ContactKind::Scene, proof.shape, proof.obstacle});
      out.scenario["description"] =
          s.name + "'s task with the arm's start and goal jittered (seed " + std::to_string(opt.seed) +
          "), a box blocking the arm's straight line (FIND PATH's arm tube is proven blocked at layer " +
          std::to_string(k) + " of " + std::to_string(k_max) + ": " + out.blocker + ") and " +
          std::to_string(bars.size()) + " bars across the hand's way: the arm must detour (docs/SCENARIOS.md). "
          "Generated by: " + (opt.command.empty() ? std::string("make_detour") : opt.command);
      return out;
    }
  }
}

}  // namespace handplan::scenes
