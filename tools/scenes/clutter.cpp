#include "clutter.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>

#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "scene_checks.hpp"

namespace handplan::scenes {
namespace {

// The palm's centre in the palm frame (sah_arm3's and sah_tx90's palm frame
// alike: the hand sits at x 0.25 .. 0.40 there).
const Vec3 kPalmCentre(0.32, 0.0, 0.0);
const char* const kFingers[] = {"thumb_distal", "index_distal", "middle_distal", "ring_distal"};
const char* const kAnchors[] = {"index_distal", "middle_distal", "ring_distal", "thumb_distal",
                                "index_medial", "middle_medial", "ring_medial", "palm"};

// An obstacle's name as the loader reports it ("obstacle[i]" when unnamed).
std::string obstacle_name(const nlohmann::ordered_json& o, std::size_t index) {
  const auto it = o.find("name");
  if (it != o.end() && it->is_string()) return it->get_ref<const std::string&>();
  return "obstacle[" + std::to_string(index) + "]";
}

// Rounded to `decimals` places (the nearest double to the decimal, so it prints short).
double round_places(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

struct Hand {
  const io::ScenarioFile* s;
  FramePoses poses;
  // World point of a frame (the palm: its centre, a distal frame: its fingertip).
  Vec3 point(const char* frame) const {
    const int f = find_frame(*s->robot, frame);
    if (f < 0) throw io::LoadError(s->path + ": the robot has no frame '" + frame + "'");
    const Vec3 local = std::string(frame) == "palm" ? kPalmCentre
                       : std::string(frame).find("_distal") != std::string::npos ? s->robot_info.fingertip
                                                                                 : Vec3::Zero();
    return poses.world[static_cast<std::size_t>(f)].apply(local);
  }
  void at(const DofVector& q) { forward_kinematics(*s->robot, q, poses); }
};

Vec3 target_of(const io::ScenarioFile& s) {
  Hand hand{&s, {}};
  hand.at(s.goal.q);
  Vec3 sum = hand.point("palm");
  for (const char* f : kFingers) sum += hand.point(f);
  return sum / 5.0;
}

// Centre and orientation, rounded (0.1 mm, 0.01 deg or 1e-4 rad), into both
// the JSON and the shape: the checks see exactly what the file will say.
void place(ObstacleSpec& o, const Vec3& centre, const Mat3& R, double to_rad) {
  // rpy with R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const int places = to_rad == 1.0 ? 4 : 2;
  const double r0 = round_places(roll / to_rad, places), r1 = round_places(pitch / to_rad, places),
               r2 = round_places(yaw / to_rad, places);
  Vec3 c;
  for (int k = 0; k < 3; ++k) c[k] = round_places(centre[k], 4);
  o.json["xyz"] = {c.x(), c.y(), c.z()};
  o.json["rpy"] = {r0, r1, r2};
  o.obstacle.shape.local = Pose{rpy(r0 * to_rad, r1 * to_rad, r2 * to_rad), c};
  finalize_shape(o.obstacle.shape);
}

}  // namespace

Mat3 random_rotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(b * std::cos(2 * M_PI * u3), a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2),
                             b * std::sin(2 * M_PI * u3));
  return q.normalized().toRotationMatrix();
}

Vec3 in_ball(Rng& rng, double radius) {
  for (;;) {
    const Vec3 v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (v.squaredNorm() <= 1.0) return radius * v;
  }
}

ObstacleSpec cylinder_obstacle(const std::string& name, const Vec3& centre, const Mat3& R, double radius, double length,
                               double to_rad) {
  ObstacleSpec o;
  o.json["name"] = name;
  o.json["type"] = "cylinder";
  o.obstacle.shape.type = ShapeType::Cylinder;
  o.obstacle.shape.radius = round_places(radius, 4);
  o.obstacle.shape.half_length = 0.5 * round_places(length, 4);
  place(o, centre, R, to_rad);
  o.json["radius"] = o.obstacle.shape.radius;
  o.json["length"] = round_places(length, 4);
  o.obstacle.name.assign(name.c_str());
  return o;
}

ObstacleSpec box_obstacle(const std::string& name, const Vec3& centre, const Mat3& R, const Vec3& size, double to_rad) {
  ObstacleSpec o;
  o.json["name"] = name;
  o.json["type"] = "box";
  Vec3 rounded;
  for (int k = 0; k < 3; ++k) rounded[k] = round_places(size[k], 4);
  o.obstacle.shape.type = ShapeType::Box;
  o.obstacle.shape.half_extents = 0.5 * rounded;
  place(o, centre, R, to_rad);
  o.json["size"] = {rounded.x(), rounded.y(), rounded.z()};
  o.obstacle.name.assign(name.c_str());
  return o;
}

namespace {

ObstacleSpec draw_item(Rng& rng, int index, const Vec3& centre, double to_rad) {
  if (rng.uniform() < 0.5) {
    Vec3 dir(0, 0, 0);
    while (dir.norm() < 1e-6) dir = in_ball(rng, 1.0);
    const Mat3 R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), dir.normalized()).toRotationMatrix();
    const double radius = rng.uniform(0.005, 0.025);
    const double length = rng.uniform(0.15, 0.60);
    return cylinder_obstacle("clutter_bar_" + std::to_string(index), centre, R, radius, length, to_rad);
  }
  const Mat3 R = random_rotation(rng);
  Vec3 size;
  for (int k = 0; k < 3; ++k) size[k] = rng.uniform(0.02, 0.15);
  return box_obstacle("clutter_box_" + std::to_string(index), centre, R, size, to_rad);
}

}  // namespace

Vec3 grasp_target(const std::string& scenario_path) {
  const io::ScenarioFile s = io::load_scenario(scenario_path);
  return target_of(s);
}

ClutterResult make_clutter(const std::string& base_path, const ClutterOptions& opt) {
  if (opt.count < 0) throw io::LoadError("make_clutter: count must be non-negative");
  const io::ScenarioFile s = io::load_scenario(base_path);  // validates the file
  std::ifstream in(base_path);
  const nlohmann::ordered_json base = nlohmann::ordered_json::parse(in);  // keeps the file's key order
  const double to_rad = io::angle_to_rad(s);
  ClutterResult out;
  out.target = target_of(s);

  // The kept base obstacles.
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  const auto& base_obstacles = base.at("obstacles");
  for (std::size_t i = 0; i < base_obstacles.size(); ++i) {
    const std::string name = obstacle_name(base_obstacles[i], i);
    bool keep = opt.keep_all;
    for (const auto& k : opt.keep) keep = keep || k == name;
    if (keep) obstacles.push_back(base_obstacles[i]);
  }
  for (const auto& k : opt.keep) {
    bool found = false;
    for (std::size_t i = 0; i < base_obstacles.size(); ++i) {
      found = found || obstacle_name(base_obstacles[i], i) == k;
    }
    if (!found) throw io::LoadError(base_path + ": --keep: no obstacle named '" + k + "'");
  }
  if (static_cast<int>(obstacles.size()) + opt.count > kMaxObstacles) {
    throw io::LoadError("make_clutter: " + std::to_string(obstacles.size()) + " kept + " + std::to_string(opt.count) +
                        " items exceed kMaxObstacles (" + std::to_string(kMaxObstacles) + ")");
  }

  SceneProbe probe(s);
  if (!probe.start(s.scene.get()).valid || !probe.goal(s.scene.get()).valid) {
    throw io::LoadError(base_path + ": the base scenario's start or goal is not valid");
  }
  Hand hand{&s, {}};
  const PlanningSpace space(s.robot.get());
  Rng rng(opt.seed);
  auto one = std::make_unique<Scene>();
  for (int i = 0; i < opt.count; ++i) {
    for (;;) {
      if (++out.draws > opt.max_draws) {
        throw io::LoadError("make_clutter: no valid item " + std::to_string(i + 1) + " after " +
                            std::to_string(opt.max_draws) + " draws in all");
      }
      Vec3 centre;
      if (i == 0) {
        // Near a point of the hand on the direct motion, approaching the target.
        const double t = rng.uniform(0.3, 0.95);
        DofVector q;
        space.to_joints(probe.start_x() + t * (probe.goal_x() - probe.start_x()), q);
        hand.at(q);
        const char* anchor = kAnchors[rng.below(static_cast<std::uint32_t>(std::size(kAnchors)))];
        centre = hand.point(anchor) + Vec3(rng.uniform(-0.015, 0.015), rng.uniform(-0.015, 0.015), rng.uniform(-0.015, 0.015));
      } else {
        centre = out.target + in_ball(rng, opt.region_radius);
      }
      ObstacleSpec item = draw_item(rng, i + 1, centre, to_rad);
      one->count = 1;
      one->obstacles[0] = item.obstacle;
      if (!probe.start(one.get()).valid || !probe.goal(one.get()).valid) continue;
      if (opt.clear_rigid_sweep && probe.rigid_direct(one.get()).collides) continue;
      if (i == 0) {
        const DirectVerdict d = probe.direct(one.get());
        if (!d.collides) continue;
        out.first_item_contact = d.contact;
      }
      obstacles.push_back(item.json);
      break;
    }
  }

  out.scenario = base;
  out.scenario["obstacles"] = obstacles;
  const std::string name =
      opt.name.empty() ? "clutter-" + std::to_string(opt.count) + "-seed" + std::to_string(opt.seed) : opt.name;
  out.scenario["name"] = name;
  const std::string base_name = s.name;
  out.scenario["description"] =
      std::to_string(opt.count) + " seeded random bars and boxes (seed " + std::to_string(opt.seed) +
      ") around the grasp target of " + base_name + ", every item re-drawn until start and goal stay valid" +
      (opt.clear_rigid_sweep ? std::string(" and the arm's and palm's direct sweep stays clear of it") : std::string()) +
      ", the first " +
      "also until it alone makes the direct motion collide (docs/SCENARIOS.md). Generated by: " +
      (opt.command.empty() ? std::string("make_clutter") : opt.command);
  return out;
}

}  // namespace handplan::scenes
