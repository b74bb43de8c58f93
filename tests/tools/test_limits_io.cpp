// The limits loader: the real file, unit conversion, and errors that name
// the file, the key and what was expected.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "handplan/planner/trajectory.hpp"
#include "limits_io.hpp"
#include "robot_io.hpp"
#include "command.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {


// The robot without its generated hand geometry (only the DOF matter here).
std::unique_ptr<RobotModel> robot() {
  nlohmann::json j;
  {
    std::ifstream in(test::source_dir() + "/config/robots/sah_arm3.json");
    in >> j;
  }
  j.erase("hand_geometry");
  const std::string p = test::scratch_path("sah_arm3.json");
  std::ofstream(p) << j.dump();
  return io::load_robot(p);
}

const std::string kLimits = "/config/robots/sah_arm3_limits.json";

nlohmann::json real_file() {
  nlohmann::json j;
  std::ifstream in(test::source_dir() + kLimits);
  in >> j;
  return j;
}

// Writes an edited copy and returns the loader's error message ("" if it loaded).
std::string error_of(const std::function<void(nlohmann::json&)>& edit, const RobotModel& r, std::string* path_out) {
  nlohmann::json j = real_file();
  edit(j);
  const std::string p = test::scratch_path("edited_limits.json");
  std::ofstream(p) << j.dump(2);
  *path_out = p;
  try {
    io::load_limits(p, r);
  } catch (const io::LoadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("limits: the sah_arm3 file loads, covers every DOF in configuration order, in rad") {
  const auto r = robot();
  io::LimitsInfo info;
  const MotionLimits l = io::load_limits(test::source_dir() + kLimits, *r, &info);
  CHECK(l.dof_count == r->dof_count);
  CHECK(validate_limits(l) == Status::Ok);
  CHECK(info.robot == "sah_arm3");
  CHECK(info.angle_unit == "deg");
  CHECK(info.rationale.size() > 100);
  const nlohmann::json j = real_file();
  for (int i = 0; i < r->dof_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto& e = j["dofs"][r->dofs[k].name.c_str()];
    CHECK(l.velocity[k] == doctest::Approx(e["velocity"].get<double>() * M_PI / 180.0).epsilon(1e-15));
    CHECK(l.acceleration[k] == doctest::Approx(e["acceleration"].get<double>() * M_PI / 180.0).epsilon(1e-15));
    CHECK(l.jerk[k] == doctest::Approx(e["jerk"].get<double>() * M_PI / 180.0).epsilon(1e-15));
  }
  CHECK(io::limits_path_for_robot_file("/a/b/sah_arm3.json") == "/a/b/sah_arm3_limits.json");
}

TEST_CASE("limits: errors name the file, the key and the expectation") {
  const auto r = robot();
  std::string path;
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* key;
    const char* expect;
  };
  const Case cases[] = {
      {"unknown top-level key", [](nlohmann::json& j) { j["speed"] = 1; }, "speed", "unknown key"},
      {"wrong format", [](nlohmann::json& j) { j["format"] = "handplan-limits/2"; }, "format", "handplan-limits/1"},
      {"other robot", [](nlohmann::json& j) { j["robot"] = "sah_tx90"; }, "robot", "sah_arm3"},
      {"bad unit", [](nlohmann::json& j) { j["angle_unit"] = "grad"; }, "angle_unit", "\"deg\" or \"rad\""},
      {"no rationale", [](nlohmann::json& j) { j.erase("rationale"); }, "rationale", "required"},
      {"unknown DOF", [](nlohmann::json& j) { j["dofs"]["pinky_proximal"] = j["dofs"]["ring_proximal"]; },
       "dofs.pinky_proximal", "DOF name"},
      {"missing DOF", [](nlohmann::json& j) { j["dofs"].erase("palm"); }, "dofs.palm", "missing"},
      {"negative velocity", [](nlohmann::json& j) { j["dofs"]["forearm"]["velocity"] = -1; },
       "dofs.forearm.velocity", "positive"},
      {"zero acceleration", [](nlohmann::json& j) { j["dofs"]["index_medial"]["acceleration"] = 0; },
       "dofs.index_medial.acceleration", "positive"},
      {"string velocity", [](nlohmann::json& j) { j["dofs"]["shoulder"]["velocity"] = "fast"; },
       "dofs.shoulder.velocity", "a number"},
      {"typo in an entry", [](nlohmann::json& j) { j["dofs"]["shoulder"]["jerkk"] = 1; }, "dofs.shoulder.jerkk",
       "unknown key"},
      {"missing jerk", [](nlohmann::json& j) { j["dofs"]["shoulder"].erase("jerk"); }, "dofs.shoulder.jerk",
       "required"},
      {"bad jerk word", [](nlohmann::json& j) { j["dofs"]["shoulder"]["jerk"] = "infinite"; }, "dofs.shoulder.jerk",
       "unlimited"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const std::string msg = error_of(c.edit, *r, &path);
    CAPTURE(msg);
    REQUIRE_FALSE(msg.empty());
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find(std::string("'") + c.key + "'") != std::string::npos);
    CHECK(msg.find(c.expect) != std::string::npos);
  }
  // "unlimited" jerk: trapezoidal profiles for that DOF.
  const std::string ok = error_of([](nlohmann::json& j) { j["dofs"]["shoulder"]["jerk"] = "unlimited"; }, *r, &path);
  CHECK(ok.empty());
  const MotionLimits l = io::load_limits(path, *r);
  CHECK(std::isinf(l.jerk[0]));
  // rad files are taken as they are.
  error_of([](nlohmann::json& j) { j["angle_unit"] = "rad"; }, *r, &path);
  CHECK(io::load_limits(path, *r).velocity[0] == 60.0);
  CHECK_THROWS_AS(io::load_limits(test::scratch_path("absent.json"), *r), io::LoadError);
}
