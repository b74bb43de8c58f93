#include "sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/rng.hpp"
#include "run_planner.hpp"
#include "scenario_io.hpp"
#include "validate_path.hpp"

namespace handplan::sweep {
namespace {

using Clock = std::chrono::steady_clock;

// Where the robot reaches: the box of every frame origin over 256 seeded
// configurations, grown by 0.15 m. Obstacles are placed in it.
struct Box {
  Vec3 lo, hi;
};
Box reach_box(const RobotModel& robot) {
  Rng rng(12345);
  const PlanningSpace space(&robot);
  Box box{Vec3::Constant(1e9), Vec3::Constant(-1e9)};
  FramePoses poses;
  for (int i = 0; i < 256; ++i) {
    DofVector x(space.dims()), q;
    for (int k = 0; k < space.dims(); ++k) x[k] = rng.uniform();
    space.to_joints(x, q);
    forward_kinematics(robot, q, poses);
    for (int f = 0; f < robot.frame_count; ++f) {
      box.lo = box.lo.cwiseMin(poses.world[static_cast<std::size_t>(f)].t);
      box.hi = box.hi.cwiseMax(poses.world[static_cast<std::size_t>(f)].t);
    }
  }
  box.lo -= Vec3::Constant(0.15);
  box.hi += Vec3::Constant(0.15);
  return box;
}

double log_uniform(Rng& rng, double lo, double hi) { return lo * std::exp(rng.uniform() * std::log(hi / lo)); }

// One random obstacle of any kind: sizes log-uniform in 5 mm .. 250 mm, a
// uniform position in the reach box, a uniform random orientation (rpy).
Obstacle random_obstacle(Rng& rng, const Box& box, int index) {
  Obstacle o;
  o.name.assign(("sweep" + std::to_string(index)).c_str());
  Shape& s = o.shape;
  switch (rng.below(5)) {
    case 0:
      s.type = ShapeType::Sphere;
      s.radius = log_uniform(rng, 0.005, 0.25);
      break;
    case 1:
      s.type = ShapeType::Capsule;
      s.radius = log_uniform(rng, 0.005, 0.15);
      s.half_length = 0.5 * log_uniform(rng, 0.005, 0.5);
      break;
    case 2:
      s.type = ShapeType::Cylinder;
      s.radius = log_uniform(rng, 0.005, 0.15);
      s.half_length = 0.5 * log_uniform(rng, 0.005, 0.5);
      break;
    case 3:
      s.type = ShapeType::Box;
      for (int k = 0; k < 3; ++k) s.half_extents[k] = 0.5 * log_uniform(rng, 0.005, 0.5);
      break;
    default: {
      s.type = ShapeType::Convex;
      s.vertex_count = 4 + static_cast<int>(rng.below(static_cast<std::uint32_t>(kMaxHullVertices - 3)));
      const double r = log_uniform(rng, 0.01, 0.25);
      for (int v = 0; v < s.vertex_count; ++v) {
        s.vertices[static_cast<std::size_t>(v)] = Vec3(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r));
      }
      break;
    }
  }
  const Vec3 t(rng.uniform(box.lo.x(), box.hi.x()), rng.uniform(box.lo.y(), box.hi.y()),
               rng.uniform(box.lo.z(), box.hi.z()));
  s.local = Pose{rpy(rng.uniform(-M_PI, M_PI), rng.uniform(-M_PI / 2, M_PI / 2), rng.uniform(-M_PI, M_PI)), t};
  finalize_shape(s);
  return o;
}

// A configuration the planners accept as a start or goal: uniform planning
// coordinates (on the PMD map and inside the ranges by construction), free
// for the planners' own padded check. False after 200 draws.
bool random_free_config(Rng& rng, ConfigChecker& checker, DofVector& q) {
  const PlanningSpace& space = checker.space();
  for (int attempt = 0; attempt < 200; ++attempt) {
    DofVector x(space.dims());
    for (int k = 0; k < space.dims(); ++k) x[k] = rng.uniform();
    if (!space.to_joints(x, q)) continue;
    DofVector back;
    if (space.from_joints(q, back) != Status::Ok) continue;
    if (checker.valid(back)) return true;
  }
  return false;
}

struct RobotCase {
  std::string name;
  std::unique_ptr<RobotModel> model;
  io::RobotInfo info;
  Box box;
  double resolution = 0.0;  // the validator's
  std::unique_ptr<io::PathValidator> validator;
};

}  // namespace

std::vector<std::string> all_planners() {
  // io::planner_names() is "pmd, prm, rrtc": every planner run_planner knows.
  std::vector<std::string> out;
  std::string names = io::planner_names();
  for (std::size_t at = 0; at < names.size();) {
    const std::size_t comma = names.find(", ", at);
    out.push_back(names.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    at = comma == std::string::npos ? names.size() : comma + 2;
  }
  return out;
}

SweepReport run_sweep(const SweepOptions& opt, std::ostream* progress) {
  SweepReport report;
  const auto t0 = Clock::now();
  std::vector<RobotCase> robots;
  for (const auto& name : opt.robots) {
    RobotCase r;
    r.name = name;
    r.model = io::load_robot(opt.config_dir + "/robots/" + name + ".json", &r.info);
    r.box = reach_box(*r.model);
    r.resolution = io::default_validate_resolution(r.info);
    r.validator = std::make_unique<io::PathValidator>(*r.model, Scene{});
    robots.push_back(std::move(r));
  }
  const std::vector<std::string> planners = opt.planners.empty() ? all_planners() : opt.planners;
  Rng rng(opt.seed);
  auto checker = std::make_unique<ConfigChecker>();
  std::int64_t scene_index = 0;
  const auto robot_count = static_cast<std::int64_t>(robots.size());
  while (report.queries < opt.queries) {
    // The robots in turn by blocks of kScenesPerRobot scenes, not scene by
    // scene: a planner's collision world proves its self pairs apart once per
    // robot (and reuses the proof while the robot stays), which costs more
    // than a query; a capped run still covers every robot.
    constexpr std::int64_t kScenesPerRobot = 32;
    RobotCase& robot = robots[static_cast<std::size_t>((scene_index++ / kScenesPerRobot) % robot_count)];
    io::ScenarioFile s;
    s.path = "sweep";
    s.name = "sweep-" + std::to_string(scene_index);
    s.angle_unit = "rad";
    s.robot = std::make_unique<RobotModel>(*robot.model);
    s.robot_info = robot.info;
    s.scene = std::make_unique<Scene>();
    const int count = static_cast<int>(rng.below(static_cast<std::uint32_t>(opt.max_obstacles + 1)));
    for (int i = 0; i < count; ++i) s.scene->obstacles[static_cast<std::size_t>(i)] = random_obstacle(rng, robot.box, i);
    s.scene->count = count;
    ++report.scenes;
    if (checker->init(s.robot.get(), s.scene.get()) != Status::Ok) {
      ++report.scenes_without_query;
      continue;
    }
    robot.validator->set_scene(*s.scene);
    int made = 0;
    for (int k = 0; k < opt.queries_per_scene && report.queries < opt.queries; ++k) {
      if (opt.time_limit_s > 0.0 &&
          std::chrono::duration<double>(Clock::now() - t0).count() > opt.time_limit_s) {
        report.time_limit_hit = true;
        report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        return report;
      }
      DofVector start, goal;
      if (!random_free_config(rng, *checker, start) || !random_free_config(rng, *checker, goal)) break;
      ++made;
      const std::int64_t query = report.queries++;
      s.start.q = start;
      s.goal.q = goal;
      for (const auto& planner : planners) {
        PlannerParams params = s.robot_info.planner;
        params.seed = static_cast<std::uint64_t>(query + 1);
        params.max_checks = opt.max_checks;
        const io::PlanRun& run = io::run_planner(s, planner, params);
        ++report.runs;
        ++report.outcomes[planner][status_name(run.result.status)];
        if (!run.result.solved) continue;
        const PlanningSpace space(s.robot.get());
        std::vector<DofVector> path;
        for (std::size_t w = 0; w < run.result.path.size(); ++w) {
          DofVector q;
          space.to_joints(run.result.path[w], q);
          path.push_back(q);
        }
        const io::PathCheck check = robot.validator->check(path, robot.resolution);
        ++report.paths_validated;
        report.validation_samples += check.samples;
        if (!check.valid) report.invalid.push_back(InvalidPath{robot.name, planner, query, check.reason});
      }
      if (progress != nullptr && report.queries % 100 == 0) {
        *progress << "\rhandplan-sweep: " << report.queries << "/" << opt.queries << " queries, "
                  << report.invalid.size() << " invalid paths" << std::flush;
      }
    }
    if (made == 0) ++report.scenes_without_query;
  }
  if (progress != nullptr) *progress << "\n";
  report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return report;
}

void print_report(const SweepOptions& opt, const SweepReport& r, std::ostream& out) {
  out << "handplan-sweep: seed " << opt.seed << ", " << r.queries << " queries over " << r.scenes << " scenes ("
      << r.scenes_without_query << " without a valid query), max_checks " << opt.max_checks << ", "
      << std::fixed << std::setprecision(1) << r.seconds << " s" << (r.time_limit_hit ? " (time limit hit)" : "")
      << "\n";
  for (const auto& [planner, statuses] : r.outcomes) {
    out << "  " << std::left << std::setw(6) << planner;
    for (const auto& [status, n] : statuses) out << " " << status << " " << n;
    out << "\n";
  }
  out << "  paths validated: " << r.paths_validated << " (" << r.validation_samples << " samples), invalid: "
      << r.invalid.size() << "\n";
  for (const auto& bad : r.invalid) {
    out << "  INVALID: query " << bad.query << " (" << bad.robot << ", " << bad.planner << "): " << bad.reason << "\n";
  }
}

std::string report_json(const SweepOptions& opt, const SweepReport& r) {
  nlohmann::json j;
  j["seed"] = opt.seed;
  j["max_checks"] = opt.max_checks;
  j["queries"] = r.queries;
  j["scenes"] = r.scenes;
  j["scenes_without_query"] = r.scenes_without_query;
  j["runs"] = r.runs;
  j["paths_validated"] = r.paths_validated;
  j["validation_samples"] = r.validation_samples;
  j["outcomes"] = r.outcomes;
  j["invalid_paths"] = nlohmann::json::array();
  for (const auto& bad : r.invalid) {
    j["invalid_paths"].push_back({{"robot", bad.robot}, {"planner", bad.planner}, {"query", bad.query}, {"reason", bad.reason}});
  }
  j["time_limit_hit"] = r.time_limit_hit;
  j["seconds"] = r.seconds;
  return j.dump(2);
}

}  // namespace handplan::sweep
