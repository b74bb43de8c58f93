// retarget_scene: the same task for another arm carrying the same hand. The
// new robot's base is placed at --base-xyz in the base scenario's world; the
// scene is moved into the new robot's frame (the robot's base frame is the
// world frame, docs/FORMATS.md) and the new arm's start and goal are found by
// numerical inverse kinematics so that the palm frame has exactly the pose it
// has in the base scenario (docs/SCENARIOS.md: tx90-scenario1/2 from the
// paper's scenes). The hand postures are kept as written.
//   retarget_scene BASE.json --robot sah_tx90 --base-xyz X Y Z --out OUT.json --name NAME [--seed S] [--restarts N]
// Among the IK solutions inside the joint ranges with a valid start and goal,
// the pair closest in normalized arm units is taken (FIND PATH's arm line is
// straight in those units). The base's planner block is dropped except its
// seed: its delta/rho were chosen for the base's arm, the new robot file
// carries its own defaults.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "scene_checks.hpp"

using namespace handplan;

namespace {

// Position (m) and rotation (rad, as an axis-angle vector) from `from` to `to`.
Eigen::Matrix<double, 6, 1> pose_error(const Pose& from, const Pose& to) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = to.t - from.t;
  const Eigen::AngleAxisd aa(to.R * from.R.transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

struct Ik {
  const RobotModel& robot;
  int palm;
  FramePoses poses;

  Pose palm_pose(const DofVector& q) {
    forward_kinematics(robot, q, poses);
    return poses.world[static_cast<std::size_t>(palm)];
  }
  // Damped least squares from q (arm joints only); true when converged inside the ranges.
  bool solve(const Pose& goal, DofVector& q) {
    const int n = robot.arm_dofs;
    for (int it = 0; it < 200; ++it) {
      const auto e = pose_error(palm_pose(q), goal);
      if (e.head<3>().norm() < 1e-7 && e.tail<3>().norm() < 1e-7) break;
      Eigen::MatrixXd J(6, n);
      for (int j = 0; j < n; ++j) {
        DofVector q2 = q;
        q2[j] += 1e-6;
        J.col(j) = (e - pose_error(palm_pose(q2), goal)) / 1e-6;
      }
      const Eigen::MatrixXd A = J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(6, 6);
      Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
      const double step = dq.cwiseAbs().maxCoeff();
      if (step > 0.2) dq *= 0.2 / step;
      for (int j = 0; j < n; ++j) q[j] += dq[j];
    }
    const auto e = pose_error(palm_pose(q), goal);
    if (e.head<3>().norm() > 1e-6 || e.tail<3>().norm() > 1e-6) return false;
    for (int j = 0; j < n; ++j) {
      const DofModel& d = robot.dofs[static_cast<std::size_t>(j)];
      if (q[j] < d.lower || q[j] > d.upper) return false;
    }
    return true;
  }
};

// Rounded to `decimals` places (the nearest double to the decimal, so it prints short).
double round_places(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Retarget a scenario to another arm carrying the same hand"};
  std::string base, robot_name, out, name;
  std::vector<double> base_xyz;
  std::uint64_t seed = 1;
  int restarts = 200;
  app.add_option("base", base, "Base scenario")->required();
  app.add_option("--robot", robot_name, "The new robot (name or file)")->required();
  app.add_option("--base-xyz", base_xyz, "The new robot's base position in the base scenario's world (m)")
      ->expected(3)
      ->required();
  app.add_option("--out", out, "Output scenario")->required();
  app.add_option("--name", name, "Output scenario name")->required();
  app.add_option("--seed", seed, "Seed of the IK restarts")->capture_default_str();
  app.add_option("--restarts", restarts, "IK restarts per configuration")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::string command = "retarget_scene";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  std::string base_xyz_text;
  for (double v : base_xyz) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%g", base_xyz_text.empty() ? "" : ", ", v);
    base_xyz_text += buf;
  }

  try {
    const io::ScenarioFile src = io::load_scenario(base);
    std::ifstream in(base);
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
    const Vec3 offset(base_xyz[0], base_xyz[1], base_xyz[2]);
    const double f = 1.0 / io::angle_to_rad(src);

    // The palm poses of the base scenario, in the new robot's frame.
    FramePoses fp;
    const int palm_src = find_frame(*src.robot, "palm");
    forward_kinematics(*src.robot, src.start.q, fp);
    Pose goal_start = fp.world[static_cast<std::size_t>(palm_src)];
    forward_kinematics(*src.robot, src.goal.q, fp);
    Pose goal_goal = fp.world[static_cast<std::size_t>(palm_src)];
    goal_start.t -= offset;
    goal_goal.t -= offset;

    for (auto& o : j["obstacles"]) {
      for (int k = 0; k < 3; ++k) o["xyz"][static_cast<std::size_t>(k)] = round_places(o["xyz"][static_cast<std::size_t>(k)].get<double>() - offset[k], 6);
    }
    j["robot"] = robot_name;
    j["name"] = name;
    if (j.contains("planner")) {
      nlohmann::ordered_json p = nlohmann::ordered_json::object();
      if (j["planner"].contains("seed")) p["seed"] = j["planner"]["seed"];
      j["planner"] = p;
      if (p.empty()) j.erase("planner");
    }
    // A first file with the base's arm values replaced by zeros loads the new robot.
    const std::string robot_path = io::resolve_robot_path(robot_name, ".");
    if (robot_path.empty()) throw io::LoadError("--robot: no robot '" + robot_name + "'");
    auto robot = io::load_robot(robot_path);
    Ik ik{*robot, find_frame(*robot, "palm"), {}};
    if (ik.palm < 0) throw io::LoadError(robot_path + ": no frame named 'palm'");

    // IK solutions for start and goal (the hand joints as in the base scenario).
    Rng rng(seed);
    auto solutions = [&](const Pose& target, const DofVector& hand_q) {
      std::vector<DofVector> sols;
      for (int r = 0; r < restarts; ++r) {
        DofVector q = DofVector::Zero(robot->dof_count);
        for (int d = 0; d < robot->arm_dofs; ++d) {
          const DofModel& m = robot->dofs[static_cast<std::size_t>(d)];
          q[d] = rng.uniform(m.lower, m.upper);
        }
        for (int d = 0; d < kHandDofs; ++d) q[robot->arm_dofs + d] = hand_q[src.robot->arm_dofs + d];
        if (!ik.solve(target, q)) continue;
        bool known = false;
        for (const auto& s : sols) known = known || (s - q).cwiseAbs().maxCoeff() < 1e-3;
        if (!known) sols.push_back(q);
      }
      return sols;
    };
    const auto starts = solutions(goal_start, src.start.q);
    const auto goals = solutions(goal_goal, src.goal.q);
    std::fprintf(stderr, "%zu start and %zu goal IK solutions inside the ranges\n", starts.size(), goals.size());

    // Try pairs, closest first, until one has a valid start and goal.
    std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> pairs;
    for (std::size_t a = 0; a < starts.size(); ++a) {
      for (std::size_t b = 0; b < goals.size(); ++b) {
        double d2 = 0.0;
        for (int d = 0; d < robot->arm_dofs; ++d) {
          const DofModel& m = robot->dofs[static_cast<std::size_t>(d)];
          d2 += std::pow((starts[a][d] - goals[b][d]) / (m.upper - m.lower), 2);
        }
        pairs.push_back({std::sqrt(d2), {a, b}});
      }
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [dist, ab] : pairs) {
      for (const char* which : {"start", "goal"}) {
        const DofVector& q = std::string(which) == "start" ? starts[ab.first] : goals[ab.second];
        j[which]["arm"] = nlohmann::ordered_json::array();
        for (int d = 0; d < robot->arm_dofs; ++d) j[which]["arm"].push_back(round_places(q[d] * f, 4));
      }
      j["description"] = src.name + "'s task on " + robot_name + ": the same obstacles, palm poses and hand postures, " +
                         "the robot's base at (" + base_xyz_text + ") m in " + src.name + "'s world (docs/SCENARIOS.md). " +
                         "Generated by: " + command;
      std::ofstream(out) << j.dump(2) << "\n";
      const io::ScenarioFile s = io::load_scenario(out);
      scenes::SceneProbe probe(s);
      const auto vs = probe.start();
      const auto vg = probe.goal();
      if (!vs.valid || !vg.valid) {
        std::fprintf(stderr, "pair at %.4f: %s%s\n", dist, vs.problem.c_str(), vg.problem.c_str());
        continue;
      }
      const auto d = probe.direct();
      std::printf("%s: arm distance %.4f (normalized); direct motion %s%s\n", out.c_str(), dist,
                  d.collides ? "collides: " : "is free", d.contact.c_str());
      return 0;
    }
    std::fprintf(stderr, "retarget_scene: no IK pair with a valid start and goal\n");
    return 1;
  } catch (const io::LoadError& e) {
    std::cerr << "retarget_scene: " << e.what() << "\n";
    return 2;
  }
}
