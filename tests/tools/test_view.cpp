// The viewer's data and page (tools/view, docs/VIEWER.md) without a browser:
// the poses it embeds are the robot's forward kinematics at the path's
// waypoints and first contact, the JSON block cannot be broken out of, the
// three.js transform knows its forms and refuses others, and `handplan view`
// fails with exit 2 and a message when three.js is missing. The browser test
// (tests/viewer) checks what the page draws.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "command.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "run_planner.hpp"
#include "test_support.hpp"
#include "validate_path.hpp"
#include "view_page.hpp"

namespace test = handplan::test;
using namespace handplan;

namespace {

std::string scenario_file(const char* name) { return test::source_dir() + "/config/scenarios/" + name + ".json"; }

// The robot shapes' world poses for q, as the view data writes them (rounded).
void expect_poses(const RobotModel& robot, const DofVector& q, const nlohmann::json& row) {
  auto poses = std::make_unique<FramePoses>();
  forward_kinematics(robot, q, *poses);
  REQUIRE(row.size() == static_cast<std::size_t>(7 * robot.shape_count));
  for (int i = 0; i < robot.shape_count; ++i) {
    const RobotShape& rs = robot.shapes[static_cast<std::size_t>(i)];
    const Pose w = poses->world[static_cast<std::size_t>(rs.frame)] * rs.shape.local;
    const Eigen::Quaterniond qw(w.R);
    const double want[7] = {w.t.x(), w.t.y(), w.t.z(), qw.x(), qw.y(), qw.z(), qw.w()};
    for (int k = 0; k < 7; ++k) CHECK(row[static_cast<std::size_t>(7 * i + k)].get<double>() == doctest::Approx(want[k]).scale(1.0).epsilon(1e-6));
  }
}

int frame_at(const nlohmann::json& data, double t) {
  const auto& ts = data["frames"]["t"];
  for (std::size_t k = 0; k < ts.size(); ++k) {
    if (std::fabs(ts[k].get<double>() - t) < 1e-6) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace

TEST_CASE("view data: at every waypoint the shapes are placed by the waypoint's forward kinematics") {
  const io::ScenarioFile s = io::load_scenario(scenario_file("iros09-scenario2"));
  PlannerParams params = s.params;
  params.seed = 3;
  const io::PlanRun& run = io::run_planner(s, "pmd", params);
  REQUIRE(run.result.solved);
  const view::ViewRequest req = view::request_for_run(s, run.result, view::RunInfo{"pmd", "lazy", 3, run.result.dimension, "", false, ""});
  REQUIRE(req.path.size() == run.result.path.size());
  const nlohmann::json data = view::view_data(req);
  CHECK(data["format"] == "handplan-view/1");
  CHECK(data["run"]["dimension"] == run.result.dimension);
  CHECK(data["timing"] == "limits");
  CHECK(data["validation"]["valid"] == true);
  const auto& wps = data["waypoints"];
  REQUIRE(wps.size() == req.path.size());
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const int k = frame_at(data, wps[i]["t"].get<double>());
    REQUIRE(k >= 0);
    expect_poses(*s.robot, req.path[i], data["frames"]["poses"][static_cast<std::size_t>(k)]);
  }
  // Times increase; the first frame is the start, the last the goal.
  const auto& ts = data["frames"]["t"];
  for (std::size_t k = 1; k < ts.size(); ++k) CHECK(ts[k].get<double>() > ts[k - 1].get<double>());
  CHECK(ts.back().get<double>() == doctest::Approx(data["duration"].get<double>()).epsilon(1e-6));
  expect_poses(*s.robot, s.start.q, data["frames"]["poses"][0]);
  expect_poses(*s.robot, s.goal.q, data["frames"]["poses"][ts.size() - 1]);
  expect_poses(*s.robot, s.goal.q, data["goal_poses"]);
}

TEST_CASE("view data: a path the validator rejects carries its first contact, posed, at its time") {
  const io::ScenarioFile s = io::load_scenario(scenario_file("iros09-scenario1"));
  view::ViewRequest req;
  req.scenario = &s;
  req.path = {s.start.q, s.goal.q};
  const nlohmann::json data = view::view_data(req);
  const io::PathCheck check = io::validate_path(*s.robot, *s.scene, req.path, io::default_validate_resolution(s.robot_info));
  REQUIRE_FALSE(check.valid);
  const auto& v = data["validation"];
  CHECK(v["valid"] == false);
  CHECK(v["reason"] == check.reason);
  CHECK(v["contact"]["kind"] == "scene");
  CHECK(v["contact"]["a"] == check.contact.a);
  CHECK(v["contact"]["b"] == check.contact.b);
  CHECK(v["contact"]["b_name"] == s.scene->obstacles[static_cast<std::size_t>(check.contact.b)].name.c_str());
  const int k = frame_at(data, v["t"].get<double>());
  REQUIRE(k >= 0);
  CHECK(data["frames"]["segment"][static_cast<std::size_t>(k)] == 0);
  CHECK(data["frames"]["u"][static_cast<std::size_t>(k)].get<double>() == doctest::Approx(check.bad_t).epsilon(1e-5));
  const DofVector q = s.start.q + check.bad_t * (s.goal.q - s.start.q);
  expect_poses(*s.robot, q, data["frames"]["poses"][static_cast<std::size_t>(k)]);
  // Without a path: one frame, the start, and no validation.
  view::ViewRequest none;
  none.scenario = &s;
  const nlohmann::json still = view::view_data(none);
  CHECK(still["frames"]["t"].size() == 1);
  CHECK(still["duration"] == 0.0);
  CHECK(still["validation"].is_null());
  CHECK(still["run"].is_null());
  // A waypoint of the wrong size is refused.
  none.path = {DofVector::Zero(3), DofVector::Zero(3)};
  CHECK_THROWS_AS(view::view_data(none), view::ViewError);
}

TEST_CASE("view page: the JSON block holds no character that could end it, and parses back the same") {
  const std::string hostile = "</script><img src onerror=X=1>&\xe2\x80\xa8\xe2\x80\xa9<!--";
  const nlohmann::json doc = {{"name", hostile}, {"list", {hostile, "plain"}}};
  const std::string safe = view::script_safe_json(doc);
  for (const char* bad : {"<", ">", "&", "\xe2\x80\xa8", "\xe2\x80\xa9"}) CHECK(safe.find(bad) == std::string::npos);
  CHECK(nlohmann::json::parse(safe) == doc);
  // A name cut inside a UTF-8 character (31-byte names) still writes.
  const nlohmann::json cut = {{"name", std::string("ab\xc3")}};
  CHECK(nlohmann::json::parse(view::script_safe_json(cut))["name"].get<std::string>().rfind("ab", 0) == 0);
}

TEST_CASE("view page: the three.js transform knows three's build layout and refuses other forms") {
  namespace fs = std::filesystem;
  const fs::path dir = test::scratch_path("fake-three");
  fs::create_directories(dir / "build");
  auto write = [&](const char* file, const std::string& text) { std::ofstream(dir / "build" / file) << text; };
  write("three.core.js", "const A = 1;\nconst B = 2;\nexport { A, B as Bee };\n");
  write("three.module.js",
        "import { A, Bee as B } from './three.core.js';\nexport { A } from './three.core.js';\nconst C = A + B;\n"
        "const s = '</script>';\nexport { C };\n");
  CHECK(view::find_three_dir(dir.string()) == dir.string());
  const std::string script = view::three_classic_script(dir.string());
  CHECK(script.find("return { A, Bee: B };") != std::string::npos);
  CHECK(script.find("const { A, Bee: B } = __threeCore;") != std::string::npos);
  CHECK(script.find("return { C };") != std::string::npos);
  CHECK(script.find("</script") == std::string::npos);
  CHECK(script.find("<\\/script>") != std::string::npos);
  write("three.module.js", "import * as X from './three.core.js';\nexport { X };\n");
  try {
    view::three_classic_script(dir.string());
    FAIL("an unknown import form was accepted");
  } catch (const view::ViewError& e) {
    CHECK(std::string(e.what()).find("three.module.js:1") != std::string::npos);
  }
  CHECK_THROWS_AS(view::find_three_dir((dir / "nothing").string()), view::ViewError);
}

TEST_CASE("handplan view: writes the page, and exits 2 naming why without three.js or with a bad result") {
  const std::string cli = HANDPLAN_CLI;
  const std::string scen = scenario_file("iros09-scenario1");
  const std::string out = test::scratch_path("view.html");
  const test::CommandResult missing = test::run_command(cli + " view " + scen + " -o " + out + " --three-dir " +
                                                        test::scratch_path("no-three"));
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("no build/three.core.js") != std::string::npos);
  const test::CommandResult env = test::run_command("HANDPLAN_THREE_DIR=/nonexistent " + cli + " view " + scen + " -o " + out);
  CHECK(env.exit_code == 2);
  CHECK(env.err.find("HANDPLAN_THREE_DIR") != std::string::npos);
  std::ofstream(test::scratch_path("bad-result.json")) << R"({"path": [{"arm": [0, 0], "hand": []}]})";
  const test::CommandResult bad = test::run_command(cli + " view " + scen + " " + test::scratch_path("bad-result.json") + " -o " + out);
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("path[0].arm") != std::string::npos);
  if (!std::filesystem::exists(std::string(HANDPLAN_SOURCE_DIR) + "/tools/viewer/node_modules/three/build/three.core.js")) {
    MESSAGE("three.js not installed (tools/setup.sh): the page itself is not written here");
    return;
  }
  const test::CommandResult ok = test::run_command(cli + " view " + scen + " -o " + out);
  CHECK(ok.exit_code == 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string page = ss.str();
  CHECK(page.find("<script type=\"application/json\" id=\"handplan-view-data\">") != std::string::npos);
  CHECK(page.find("var THREE = (function") != std::string::npos);
  CHECK(page.find("window.handplanView") != std::string::npos);
}
