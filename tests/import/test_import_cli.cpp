// handplan import-urdf / import-moveit through the command (docs/FORMATS.md):
// bad input names the file and the element (exit 2), capacities exit 3, and
// no failed import leaves an output file behind or touches an existing one; a
// MoveIt problem round-trips through the import and plans.
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "command.hpp"
#include "test_support.hpp"

namespace test = handplan::test;
namespace {

using Run = test::CommandResult;

Run run(const std::string& args) { return test::run_command(std::string(HANDPLAN_CLI) + " " + args); }
std::string data(const std::string& f) { return test::source_dir() + "/tests/import/data/" + f; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
bool exists(const std::string& path) { return std::ifstream(path).good(); }

// A copy of the tiny arm's URDF with one text replaced, beside its meshes.
std::string tiny_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string urdf = read(data("tiny_arm/tiny_arm.urdf"));
  const auto at = urdf.find(from);
  REQUIRE(at != std::string::npos);
  urdf.replace(at, from.size(), to);
  // Mesh paths relative to the fixture's folder, wherever the copy lives.
  urdf = std::regex_replace(urdf, std::regex("filename=\"meshes/"), "filename=\"" + data("tiny_arm/meshes/"));
  urdf = std::regex_replace(urdf, std::regex("package://tiny_arm/meshes/"), data("tiny_arm/meshes/"));
  const std::string path = test::scratch_path(name + ".urdf");
  std::ofstream(path) << urdf;
  return path;
}

// The import fails with `code`, its message contains every one of `needles`,
// and the output (a file already there) is left as it was.
void expect_failure(const std::string& args, int code, const std::vector<std::string>& needles) {
  const std::string out = test::scratch_path("existing-output.json");
  std::ofstream(out) << "{\"untouched\": true}\n";
  const Run r = run(args + " -o " + out);
  CHECK_MESSAGE(r.exit_code == code, args << "\n" << r.err);
  for (const auto& n : needles) CHECK_MESSAGE(r.err.find(n) != std::string::npos, "'" << n << "' not in: " << r.err);
  CHECK(read(out) == "{\"untouched\": true}\n");
  const std::string fresh = test::scratch_path("fresh-output.json");
  std::remove(fresh.c_str());
  const Run again = run(args + " -o " + fresh);
  CHECK(again.exit_code == code);
  CHECK_FALSE(exists(fresh));
}

std::string tiny_args() { return "import-urdf " + data("tiny_arm/tiny_arm.urdf") + " --srdf " + data("tiny_arm/tiny_arm.srdf"); }

std::string import_tiny() {
  const std::string robot = test::scratch_path("tiny_arm.json");
  const Run r = run(tiny_args() + " -o " + robot + " --quiet");
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  return robot;
}

std::string yaml_variant(const std::string& name, const std::string& file, const std::string& from, const std::string& to) {
  std::string y = read(data("moveit/" + file));
  const auto at = y.find(from);
  REQUIRE(at != std::string::npos);
  y.replace(at, from.size(), to);
  const std::string path = test::scratch_path(name);
  std::ofstream(path) << y;
  return path;
}

}  // namespace

TEST_CASE("import-urdf: the tiny arm imports and its report names what was done") {
  const std::string robot = test::scratch_path("tiny_report.json");
  const Run r = run(tiny_args() + " --joint-value finger_joint=0.2 -o " + robot);
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.err.find("joint finger_joint (outside the chain): fixed at 0.200000") != std::string::npos);
  CHECK(r.err.find("every mesh vertex inside, margin at most") != std::string::npos);
  CHECK(r.err.find("SRDF") != std::string::npos);
  const auto j = nlohmann::json::parse(read(robot));
  CHECK(j["angle_unit"] == "rad");
  CHECK(j["hand_dofs"] == 0);
  CHECK(j["planner"]["edge_resolution"].get<double>() > 0.0);
}

TEST_CASE("import-urdf: bad input is exit 2 naming the file and the element") {
  const std::string srdf = " --srdf " + data("tiny_arm/tiny_arm.srdf");
  expect_failure("import-urdf " + tiny_variant("malformed", "</robot>", "</robt>") + srdf, 2, {"malformed URDF", "line"});
  expect_failure("import-urdf " + tiny_variant("floating", "type=\"continuous\"", "type=\"floating\"") + srdf, 2,
                 {"joint2", "floating", "not supported"});
  expect_failure("import-urdf " + tiny_variant("unknown", "type=\"continuous\"", "type=\"spherical\"") + srdf, 2,
                 {"joint2", "unknown joint type 'spherical'"});
  expect_failure("import-urdf " + tiny_variant("missing_mesh", "ellipsoid.obj", "nowhere.obj") + srdf, 2,
                 {"link3", "nowhere.obj", "missing"});
  expect_failure("import-urdf " + tiny_variant("dae", "ellipsoid.obj", "ellipsoid.dae") + srdf, 2, {"link3"});
  expect_failure("import-urdf " + data("tiny_arm/tiny_arm.urdf") + " --srdf " + data("tiny_arm/tiny_arm.urdf") , 2,
                 {"tiny_arm.urdf", "has 0 (groups: none)"});
  // SRDF: malformed, two chain groups without --tip, a link the URDF lacks.
  const std::string bad_srdf = test::scratch_path("bad.srdf");
  std::ofstream(bad_srdf) << "<robot name=\"x\"><group name=\"arm\"><chain base_link=\"base\"/></group></robot>\n";
  expect_failure("import-urdf " + data("tiny_arm/tiny_arm.urdf") + " --srdf " + bad_srdf, 2, {"bad.srdf", "line 1", "<chain>", "tip_link"});
  const std::string two = test::scratch_path("two.srdf");
  std::ofstream(two) << "<robot name=\"x\"><group name=\"a\"><chain base_link=\"base\" tip_link=\"tool0\"/></group>"
                        "<group name=\"b\"><chain base_link=\"base\" tip_link=\"link2\"/></group></robot>\n";
  expect_failure("import-urdf " + data("tiny_arm/tiny_arm.urdf") + " --srdf " + two, 2, {"two.srdf", "a (chain), b (chain)"});
  const std::string ghost = test::scratch_path("ghost.srdf");
  std::ofstream(ghost) << "<robot name=\"x\"><group name=\"a\"><chain base_link=\"base\" tip_link=\"tool0\"/></group>\n"
                          "<disable_collisions link1=\"base\" link2=\"ghost\" reason=\"Never\"/></robot>\n";
  expect_failure("import-urdf " + data("tiny_arm/tiny_arm.urdf") + " --srdf " + ghost, 2, {"ghost.srdf", "line 2", "ghost"});
  const std::string broken = test::scratch_path("broken.srdf");
  std::ofstream(broken) << "<robot name=\"x\"><group name=\"a\">\n";
  expect_failure("import-urdf " + data("tiny_arm/tiny_arm.urdf") + " --srdf " + broken, 2, {"broken.srdf", "malformed SRDF"});
}

TEST_CASE("import-urdf: beyond the core's capacities is exit 3 naming the capacity") {
  // Eight movable joints in the chain: kMaxArmJoints is 7.
  std::ostringstream u;
  u << "<robot name=\"long\"><link name=\"l0\"/>";
  for (int i = 1; i <= 8; ++i) {
    u << "<link name=\"l" << i << "\"/><joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1
      << "\"/><child link=\"l" << i << "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  }
  u << "</robot>";
  const std::string chain = test::scratch_path("long.urdf");
  std::ofstream(chain) << u.str();
  expect_failure("import-urdf " + chain + " --tip l8", 3, {"kMaxArmJoints"});
  // 49 boxes on one link: kMaxRobotShapes is 48.
  std::ostringstream b;
  b << "<robot name=\"boxes\"><link name=\"base\"/><link name=\"l1\">";
  for (int i = 0; i < 49; ++i) b << "<collision><origin xyz=\"" << i * 0.1 << " 0 0\"/><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision>";
  b << "</link><joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/><axis xyz=\"0 0 1\"/>"
       "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>";
  const std::string boxes = test::scratch_path("boxes.urdf");
  std::ofstream(boxes) << b.str();
  expect_failure("import-urdf " + boxes + " --tip l1", 3, {"kMaxRobotShapes"});
  // 33 links with geometry: kMaxFrames is 32.
  std::ostringstream f;
  f << "<robot name=\"frames\"><link name=\"base\"/><link name=\"l1\"/><joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/>"
       "<child link=\"l1\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  for (int i = 0; i < 33; ++i) {
    f << "<link name=\"f" << i << "\"><collision><geometry><sphere radius=\"0.01\"/></geometry></collision></link>"
      << "<joint name=\"fj" << i << "\" type=\"fixed\"><parent link=\"l1\"/><child link=\"f" << i << "\"/><origin xyz=\"" << i * 0.1
      << " 0 0\"/></joint>";
  }
  f << "</robot>";
  const std::string frames = test::scratch_path("frames.urdf");
  std::ofstream(frames) << f.str();
  expect_failure("import-urdf " + frames + " --tip l1", 3, {"kMaxFrames"});
}

TEST_CASE("import-moveit: the fixture scene and request import, plan and validate") {
  const std::string robot = import_tiny();
  const std::string scenario = test::scratch_path("tiny_problem.json");
  const Run r = run("import-moveit --robot " + robot + " " + data("moveit/scene.yaml") + " " + data("moveit/request.yaml") + " -o " + scenario);
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  // The notes name what was ignored.
  CHECK(r.err.find("'allowed_collision_matrix': ignored") != std::string::npos);
  CHECK(r.err.find("not DOF of the robot (fixed there), ignored: finger_joint") != std::string::npos);
  const auto j = nlohmann::json::parse(read(scenario));
  REQUIRE(j["obstacles"].size() == 3);
  // The can: its object pose (0.1, 0, 0) turned 90 degrees about z, then its primitive pose (0.3, 0, 0.3).
  CHECK(j["obstacles"][1]["name"] == "can#0");
  CHECK(j["obstacles"][1]["xyz"][0].get<double>() == doctest::Approx(0.1));
  CHECK(j["obstacles"][1]["xyz"][1].get<double>() == doctest::Approx(0.3));
  CHECK(j["obstacles"][1]["xyz"][2].get<double>() == doctest::Approx(0.3));
  CHECK(j["obstacles"][1]["length"] == 0.12);
  CHECK(j["obstacles"][1]["radius"] == 0.03);
  CHECK(j["start"]["arm"] == nlohmann::json::array({1.2, -0.3, 0.0, 0.2}));
  CHECK(j["goal"]["arm"] == nlohmann::json::array({-1.2, 0.4, 0.05, -0.5}));
  CHECK_FALSE(j["start"].contains("hand"));
  const std::string result = test::scratch_path("tiny_result.json");
  const Run plan = run("plan " + scenario + " --planner rrtc --json --out " + result);
  REQUIRE_MESSAGE(plan.exit_code == 0, plan.err);
  const auto res = nlohmann::json::parse(plan.out);
  CHECK(res["joints"]["arm"] == nlohmann::json::array({"joint1", "joint2", "joint3", "joint4"}));
  CHECK(res["joints"]["hand"].empty());
  CHECK_FALSE(res["path"][0].contains("hand"));
  const Run valid = run("validate " + scenario + " " + result);
  CHECK_MESSAGE(valid.exit_code == 0, valid.err);
  // The PMD planner refuses an arm-only robot: exit 2 and a message.
  const Run pmd = run("plan " + scenario + " --planner pmd");
  CHECK(pmd.exit_code == 2);
  CHECK(pmd.err.find("no hand DOF") != std::string::npos);
}

TEST_CASE("import-moveit: bad input is exit 2 naming the file and the entry") {
  const std::string robot = import_tiny();
  const std::string scene = data("moveit/scene.yaml"), request = data("moveit/request.yaml");
  auto args = [&](const std::string& s, const std::string& r) { return "import-moveit --robot " + robot + " " + s + " " + r; };
  expect_failure(args(yaml_variant("dup.yaml", "scene.yaml", "    - id: can\n", "    - id: can\n      id: can2\n"), request), 2,
                 {"dup.yaml", "duplicate key 'world.collision_objects[1].id'"});
  expect_failure(args(scene, yaml_variant("dupreq.yaml", "request.yaml", "planner_id:", "group_name: x\nplanner_id:")), 2,
                 {"dupreq.yaml", "duplicate key 'group_name'"});
  expect_failure(args(yaml_variant("bad.yaml", "scene.yaml", "world:", "world: [\n"), request), 2, {"bad.yaml", "malformed YAML"});
  expect_failure(args(yaml_variant("cone.yaml", "scene.yaml", "type: sphere", "type: cone"), request), 2,
                 {"cone.yaml", "world.collision_objects[1].primitives[1].type", "cone"});
  expect_failure(args(scene, yaml_variant("partial.yaml", "request.yaml", "      - joint_name: joint4\n        position: -0.5\n", "")), 2,
                 {"partial.yaml", "not a full joint goal", "joint4"});
  expect_failure(args(scene, yaml_variant("stranger.yaml", "request.yaml", "joint_name: joint4", "joint_name: joint9")), 2,
                 {"stranger.yaml", "goal_constraints[0].joint_constraints[3].joint_name", "joint9"});
  expect_failure(args(scene, yaml_variant("cartesian.yaml", "request.yaml", "  - joint_constraints:",
                                          "  - position_constraints: [{link_name: tool0}]\n    joint_constraints:")),
                 2, {"cartesian.yaml", "not a joint goal"});
  expect_failure(args(yaml_variant("moved.yaml", "scene.yaml", "translation: [0, 0, 0]", "translation: [0, 0, 1]"), request), 2,
                 {"moved.yaml", "fixed_frame_transforms[0]"});
}

TEST_CASE("import-moveit: a MotionBenchMaker problem round-trips through the import and plans") {
  if (test::shared_dir().empty()) {
    MESSAGE("skipped: no ../shared (the MotionBenchMaker problems)");
    return;
  }
  const std::string vamp = test::shared_dir() + "/data/robots-vamp/panda/";
  const std::string robot = test::scratch_path("panda.json");
  const Run imp = run("import-urdf " + vamp + "panda.urdf --srdf " + vamp + "panda.srdf --quiet -o " + robot);
  REQUIRE_MESSAGE(imp.exit_code == 0, imp.err);
  const std::string set = test::shared_dir() + "/data/motionbenchmaker/panda/problems/box_panda/";
  const std::string scenario = test::scratch_path("box1.json");
  const Run mi = run("import-moveit --robot " + robot + " " + set + "scene0001.yaml " + set + "request0001.yaml --quiet -o " + scenario);
  REQUIRE_MESSAGE(mi.exit_code == 0, mi.err);
  const auto j = nlohmann::json::parse(read(scenario));
  CHECK(j["obstacles"].size() == 7);
  const std::string result = test::scratch_path("box1_result.json");
  const Run plan = run("plan " + scenario + " --planner rrtc --json --out " + result);
  REQUIRE_MESSAGE(plan.exit_code == 0, plan.err);
  // Valid at 1/1024 rad per sample on the widest joint (5.93 rad).
  const Run valid = run("validate " + scenario + " " + result + " --resolution 0.0001646");
  CHECK_MESSAGE(valid.exit_code == 0, valid.err);
}
