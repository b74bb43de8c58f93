// The handplan command's contract (docs/FORMATS.md): exit codes, messages that
// name the problem, JSON on stdout only, validate accepting plan's own output.
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "handplan/geometry/simd.hpp"
#include "test_support.hpp"

namespace test = handplan::test;
namespace {

using Run = test::CommandResult;

Run run(const std::string& args) { return test::run_command(std::string(HANDPLAN_CLI) + " " + args); }

std::string scenario(const char* name) { return test::source_dir() + "/config/scenarios/" + name + ".json"; }

std::string write_temp(const std::string& name, const nlohmann::json& j) {
  const std::string path = test::scratch_path(name);
  std::ofstream(path) << j.dump(2);
  return path;
}

nlohmann::json load(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("handplan --version: the project version and the batched checker's vector ISA") {
  const auto r = run("--version");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find(HANDPLAN_PROJECT_VERSION) == 0);
  CHECK(r.out.find(std::string("(batched checker: ") + handplan::simd::kIsaName + ", " +
                   std::to_string(handplan::simd::kWidth) + " lanes") != std::string::npos);
}

TEST_CASE("handplan check: both paper scenarios have free start and goal") {
  for (const char* name : {"iros09-scenario1", "iros09-scenario2"}) {
    const Run r = run("check " + scenario(name) + " --json");
    CHECK(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["start"]["free"] == true);
    CHECK(j["goal"]["free"] == true);
  }
}

TEST_CASE("handplan check: malformed files exit 2 naming the problem") {
  SUBCASE("not JSON") {
    const std::string path = test::scratch_path("broken.json");
    std::ofstream(path) << "{ \"format\": ";
    const Run r = run("check " + path);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("not valid JSON") != std::string::npos);
  }
  SUBCASE("an unknown key") {
    auto j = load(scenario("iros09-scenario1"));
    j["planner"]["delat"] = 0.04;
    const Run r = run("check " + write_temp("typo.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("planner.delat") != std::string::npos);
  }
  SUBCASE("a negative trial budget or budget dimension") {
    for (const char* key : {"layer_trial_budget", "layer_trial_budget_dims"}) {
      auto j = load(scenario("iros09-scenario1"));
      j["planner"][key] = -1;
      const Run r = run("check " + write_temp("budget.json", j));
      CHECK(r.exit_code == 2);
      CHECK(r.err.find(std::string("planner.") + key) != std::string::npos);
    }
  }
  SUBCASE("an unknown lazy edge order") {
    auto j = load(scenario("iros09-scenario1"));
    j["planner"]["lazy_order"] = "random";
    const Run r = run("check " + write_temp("lazy_order.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("planner.lazy_order") != std::string::npos);
    CHECK(r.err.find("edge_by_edge") != std::string::npos);
    j["planner"]["lazy_order"] = "edge_by_edge";
    CHECK(run("check " + write_temp("lazy_order_ok.json", j)).exit_code == 0);
  }
  SUBCASE("a wrong size") {
    auto j = load(scenario("iros09-scenario1"));
    j["start"]["hand"].erase(0);
    const Run r = run("check " + write_temp("size.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("start.hand") != std::string::npos);
  }
  SUBCASE("a bad obstacle type") {
    auto j = load(scenario("iros09-scenario1"));
    j["obstacles"][1]["type"] = "cone";
    const Run r = run("check " + write_temp("cone.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("obstacles[1].type") != std::string::npos);
  }
}

TEST_CASE("handplan check: a start in collision exits 1 naming the pair") {
  auto j = load(scenario("iros09-scenario1"));
  j["start"]["arm"] = {0, 0, -90};  // the hand on the table
  const Run r = run("check " + write_temp("hit.json", j));
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("floor") != std::string::npos);
}

TEST_CASE("handplan plan: the result contract, and validate accepts it") {
  const std::string out = test::scratch_path("plan_result.json");
  const Run r = run("plan " + scenario("iros09-scenario1") + " --json --seed 3 --out " + out);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);  // stdout holds only the JSON
  for (const char* key : {"solved", "status", "dimension", "nodes", "edges", "collision_checks", "time_us",
                          "path_length", "path"}) {
    CHECK(j.contains(key));
  }
  CHECK(j["solved"] == true);
  CHECK(j["status"] == "ok");
  CHECK(j["dimension"] == 1);
  const auto s = load(scenario("iros09-scenario1"));
  CHECK(j["path"].front()["arm"] == s["start"]["arm"]);
  CHECK(j["path"].front()["hand"] == s["start"]["hand"]);
  CHECK(j["path"].back()["arm"] == s["goal"]["arm"]);
  CHECK(j["path"].back()["hand"] == s["goal"]["hand"]);
  CHECK(run("validate " + scenario("iros09-scenario1") + " " + out).exit_code == 0);
  // A path through the obstacles is rejected, naming the segment.
  auto bad = j;
  bad["path"] = {j["path"].front(), j["path"].back()};
  const Run v = run("validate " + scenario("iros09-scenario1") + " " + write_temp("direct.json", bad));
  CHECK(v.exit_code == 1);
  CHECK(v.err.find("segment 0") != std::string::npos);
}

TEST_CASE("handplan validate: the default resolution scales with the robot's edge resolution") {
  // sah_arm3 keeps 0.002; sah_tx90 (edge resolution 0.0015) gets 0.0003, and
  // its path still passes; --resolution overrides the default.
  const struct {
    const char* scene;
    const char* resolution;
  } cases[] = {{"iros09-scenario1", "resolution 0.002\n"}, {"tx90-scenario1", "resolution 0.0003\n"}};
  for (const auto& c : cases) {
    CAPTURE(c.scene);
    const std::string out = test::scratch_path(std::string(c.scene) + "_result.json");
    REQUIRE(run("plan " + scenario(c.scene) + " --json --seed 1 --out " + out).exit_code == 0);
    const Run v = run("validate " + scenario(c.scene) + " " + out);
    CHECK(v.exit_code == 0);
    CHECK(v.out.find(c.resolution) != std::string::npos);
    const Run coarse = run("validate " + scenario(c.scene) + " " + out + " --resolution 0.01");
    CHECK(coarse.exit_code == 0);
    CHECK(coarse.out.find("resolution 0.01\n") != std::string::npos);
  }
}

TEST_CASE("handplan plan: bad queries exit 2 naming the status, a small roadmap exits 3") {
  auto j = load(scenario("iros09-scenario1"));
  SUBCASE("out of range") {
    j["goal"]["hand"][5] = 80.0;
    const Run r = run("plan " + write_temp("range.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("index_proximal") != std::string::npos);
  }
  SUBCASE("outside the PMD map") {
    j["start"]["hand"][7] = 5.0;  // middle abduction off its centre
    const Run r = run("plan " + write_temp("map.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("middle_abduction") != std::string::npos);
  }
  SUBCASE("start in collision") {
    j["start"]["arm"] = {0, 0, -90};
    const Run r = run("plan " + write_temp("hit2.json", j));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("start_in_collision") != std::string::npos);
  }
  SUBCASE("max_nodes") {
    // FIND PATH's roadmap at a cap below what the query needs.
    j["planner"]["max_nodes"] = 20;
    const Run r = run("plan " + write_temp("small.json", j) + " --planner pmd --json");
    CHECK(r.exit_code == 3);
    CHECK(nlohmann::json::parse(r.out)["status"] == "capacity_exhausted");
  }
}

TEST_CASE("handplan bench: a full roadmap is a failed run in its row, every row printed, exit 3") {
  auto j = load(scenario("iros09-scenario1"));
  j["planner"]["max_nodes"] = 20;
  const Run r = run("bench " + write_temp("bench_small.json", j) + " " + scenario("iros09-scenario1") +
                    " --planners pmd --runs 2 --json");
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("capacity_exhausted") != std::string::npos);
  const auto rows = nlohmann::json::parse(r.out);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["capacity_exhausted_runs"] == 2);
  CHECK(rows[0]["success_rate"] == 0.0);
  CHECK(rows[1]["capacity_exhausted_runs"] == 0);  // the scenario after it still ran
  CHECK(rows[1]["success_rate"] == 1.0);
}

TEST_CASE("handplan bench --json: one row per scenario and planner with the contract's keys") {
  const Run r = run("bench " + scenario("iros09-scenario1") + " --planners pmd,rrtc --runs 2 --json");
  REQUIRE(r.exit_code == 0);
  const auto rows = nlohmann::json::parse(r.out);
  REQUIRE(rows.size() == 2);
  for (const auto& row : rows) {
    for (const char* key : {"scenario", "planner", "runs", "success_rate", "median_us", "p95_us", "median_nodes",
                            "median_checks", "median_path_length", "capacity_exhausted_runs"}) {
      CHECK(row.contains(key));
    }
    CHECK(row["scenario"] == "iros09-scenario1");
  }
}

TEST_CASE("handplan plan: FIND PATH proves a detour scene's tube blocked (exit 1), pmd-connect solves it") {
  const std::string scene = test::source_dir() + "/config/scenarios/detour/detour-01.json";
  const Run pmd = run("plan " + scene + " --planner pmd --json");
  CHECK(pmd.exit_code == 1);
  const auto j = nlohmann::json::parse(pmd.out);
  CHECK(j["status"] == "arm_tube_blocked");
  CHECK(j["solved"] == false);
  CHECK(j["diagnostics"]["blocked_layer"].get<int>() > 0);
  CHECK(j["diagnostics"]["blocked_by"]["kind"] == "scene");
  CHECK(j["diagnostics"]["blocked_by"]["b"] == "detour_blocker");
  CHECK(j["diagnostics"]["arm_must_leave_line"] == true);
  const Run text = run("plan " + scene + " --planner pmd");
  CHECK(text.exit_code == 1);
  CHECK(text.out.find("arm_tube_blocked") != std::string::npos);

  const std::string out = test::scratch_path("detour_result.json");
  const Run connect = run("plan " + scene + " --planner pmd-connect --json --out " + out);
  CHECK(connect.exit_code == 0);
  const auto c = nlohmann::json::parse(connect.out);
  CHECK(c["planner"] == "pmd-connect");
  CHECK(c["dimension"].get<int>() >= 1);
  CHECK(run("validate " + scene + " " + out).exit_code == 0);
}

TEST_CASE("handplan plan and bench: the default planner is pmd-connect, --planner takes every registered name") {
  const Run r = run("plan " + scenario("iros09-scenario2") + " --json");
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.out)["planner"] == "pmd-connect");
  const Run b = run("bench " + scenario("iros09-scenario2") + " --runs 1 --json");
  REQUIRE(b.exit_code == 0);
  const auto rows = nlohmann::json::parse(b.out);
  REQUIRE(rows.size() == 1);
  CHECK(rows[0]["planner"] == "pmd-connect");
  CHECK(rows[0]["median_dimension"].is_number());
  for (const char* p : {"pmd", "pmd-connect", "prm", "rrtc"}) {
    CAPTURE(p);
    CHECK(run("plan " + scenario("iros09-scenario1") + " --planner " + p + " --json").exit_code == 0);
  }
  const Run bad = run("plan " + scenario("iros09-scenario1") + " --planner nope");
  CHECK(bad.exit_code != 0);
}
