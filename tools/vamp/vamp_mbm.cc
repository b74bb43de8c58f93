// VAMP's RRT-Connect on handplan scenarios (imported MotionBenchMaker problems):
// built by tools/vamp/build_and_run_vamp.sh against a local copy of VAMP's
// headers, never by the project's CMake (VAMP is not a dependency of handplan).
//
//   vamp_mbm panda|ur5 OUT_DIR SCENARIO.json...
//
// Per scenario: the obstacles (box, cylinder, sphere at xyz / rpy, rpy as
// handplan's R = Rz(yaw) Ry(pitch) Rx(roll), which is the order of VAMP's
// factories), the start and the goal; VAMP's RRTC with the settings of its
// evaluate_mbm.py (RRTCSettings with the robot's range: Panda 1.0, UR5 1.5;
// Halton sampling; default SimplifySettings). Writes OUT_DIR/<stem>.vamp.json
// (the raw path) and OUT_DIR/<stem>.vamp-simplified.json (the result's "path"
// format, for handplan validate), and one CSV line per scenario on stdout:
// scenario,solved,plan_us,simplify_us,waypoints,simplified_waypoints.
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <vamp/collision/factory.hh>
#include <vamp/planning/rrtc.hh>
#include <vamp/planning/simplify.hh>
#include <vamp/random/halton.hh>
#include <vamp/robots/panda.hh>
#include <vamp/robots/ur5.hh>

namespace {

constexpr std::size_t kRake = vamp::FloatVectorWidth;

std::string stem(const std::string& path) {
  std::string base = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  return base.size() > 5 ? base.substr(0, base.size() - 5) : base;
}

vamp::collision::Environment<float> environment_of(const nlohmann::json& scenario) {
  vamp::collision::Environment<float> env;
  for (const auto& o : scenario.at("obstacles")) {
    const auto xyz = o.at("xyz").get<std::vector<float>>();
    const auto rpy = o.contains("rpy") ? o.at("rpy").get<std::vector<float>>() : std::vector<float>{0, 0, 0};
    const std::string type = o.at("type");
    if (type == "box") {
      const auto size = o.at("size").get<std::vector<float>>();
      env.cuboids.emplace_back(vamp::collision::factory::cuboid::flat(xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2],
                                                                       0.5F * size[0], 0.5F * size[1], 0.5F * size[2]));
    } else if (type == "cylinder") {
      env.cylinders.emplace_back(vamp::collision::factory::cylinder::center::flat(
          xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], o.at("radius").get<float>(), o.at("length").get<float>()));
    } else if (type == "sphere") {
      env.spheres.emplace_back(vamp::collision::factory::sphere::flat(xyz[0], xyz[1], xyz[2], o.at("radius").get<float>()));
    } else {
      throw std::runtime_error("obstacle type " + type + " has no VAMP counterpart here");
    }
  }
  env.sort();
  return env;
}

template <class Robot>
nlohmann::json path_json(const vamp::planning::Path<Robot>& path, const nlohmann::json& scenario) {
  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t i = 0; i < path.size(); ++i) {
    // The first and last exactly as the scenario gives them (handplan validate compares them to 1e-9).
    if (i == 0) {
      waypoints.push_back({{"arm", scenario.at("start").at("arm")}});
    } else if (i + 1 == path.size()) {
      waypoints.push_back({{"arm", scenario.at("goal").at("arm")}});
    } else {
      const auto a = path[i].to_array();
      waypoints.push_back({{"arm", std::vector<double>(a.begin(), a.begin() + Robot::dimension)}});
    }
  }
  return {{"planner", "vamp-rrtc"}, {"path", waypoints}};
}

template <class Robot>
int run(float range, const std::string& out, const std::vector<std::string>& files) {
  using RRTC = vamp::planning::RRTC<Robot, kRake, Robot::resolution>;
  for (const auto& file : files) {
    std::ifstream in(file);
    const nlohmann::json s = nlohmann::json::parse(in);
    const auto env_v = vamp::collision::Environment<vamp::FloatVector<kRake>>(environment_of(s));
    typename Robot::ConfigurationArray start{}, goal{};
    for (std::size_t i = 0; i < Robot::dimension; ++i) {
      start[i] = s.at("start").at("arm").at(i).template get<float>();
      goal[i] = s.at("goal").at("arm").at(i).template get<float>();
    }
    auto rng = std::make_shared<vamp::rng::Halton<Robot>>();
    vamp::planning::RRTCSettings settings;
    settings.range = range;
    const auto result = RRTC::solve(typename Robot::Configuration(start), typename Robot::Configuration(goal), env_v, settings, rng);
    const bool solved = result.path.size() > 0;
    double simplify_us = 0.0;
    std::size_t simplified = 0;
    if (solved) {
      std::ofstream(out + "/" + stem(file) + ".vamp.json") << path_json<Robot>(result.path, s).dump(1) << "\n";
      vamp::planning::SimplifySettings simplify_settings;
      const auto simple = vamp::planning::simplify<Robot, kRake, Robot::resolution>(result.path, env_v, simplify_settings, rng);
      simplify_us = static_cast<double>(simple.nanoseconds) * 1e-3;
      simplified = simple.path.size();
      std::ofstream(out + "/" + stem(file) + ".vamp-simplified.json") << path_json<Robot>(simple.path, s).dump(1) << "\n";
    }
    std::cout << stem(file) << "," << (solved ? 1 : 0) << "," << static_cast<double>(result.nanoseconds) * 1e-3 << ","
              << simplify_us << "," << result.path.size() << "," << simplified << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: vamp_mbm panda|ur5 OUT_DIR SCENARIO.json...\n";
    return 2;
  }
  const std::string robot = argv[1];
  const std::vector<std::string> files(argv + 3, argv + argc);
  if (robot == "panda") return run<vamp::robots::Panda>(1.0F, argv[2], files);
  if (robot == "ur5") return run<vamp::robots::UR5>(1.5F, argv[2], files);
  std::cerr << "vamp_mbm: robot panda or ur5\n";
  return 2;
}
