// Hostile and careless input to the handplan command and handplan-controller
// (docs/FUZZING.md): every case exits with the documented code (docs/FORMATS.md:
// 2 bad input, 3 a capacity) and a message naming the file, the key and the
// reason; nothing crashes, hangs, wraps, clamps or silently changes the plan.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "command.hpp"
#include "handplan/config/capacities.hpp"
#include "test_support.hpp"

// In a namespace of its own: the suite is built in unity batches.
namespace hostile_input {
namespace test = handplan::test;
namespace {

using Run = test::CommandResult;

// Every program run here is bounded: a hang fails the test instead of the suite.
Run run(const std::string& args) { return test::run_command("timeout 120 " + std::string(HANDPLAN_CLI) + " " + args); }
Run controller(const std::string& args) {
  return test::run_command("timeout 120 " + std::string(HANDPLAN_CONTROLLER) + " --no-realtime " + args);
}

std::string scenario(const char* name) { return test::source_dir() + "/config/scenarios/" + name + ".json"; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = test::scratch_path(name);
  std::ofstream(path) << text;
  return path;
}

nlohmann::json scenario1() { return nlohmann::json::parse(read_text(scenario("iros09-scenario1"))); }

std::string write_json(const std::string& name, const nlohmann::json& j) { return write_text(name, j.dump(2)); }

// A scenario whose planner block has one key changed.
std::string with_planner_key(const std::string& key, const nlohmann::json& value) {
  auto j = scenario1();
  j["planner"][key] = value;
  return write_json("planner_" + key + ".json", j);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A copy of sah_arm3 (and its geometry file) in the scratch folder, with a
// change applied to the robot's JSON text or object.
std::string robot_copy(const std::string& name, const nlohmann::json& robot) {
  const std::string geometry = read_text(test::source_dir() + "/config/robots/sah_hand_geometry.json");
  write_text("sah_hand_geometry.json", geometry);
  return write_json(name, robot);
}
nlohmann::json sah_arm3() {
  return nlohmann::json::parse(read_text(test::source_dir() + "/config/robots/sah_arm3.json"));
}
std::string scenario_with_robot(const std::string& name, const std::string& robot_path) {
  auto j = scenario1();
  j["robot"] = robot_path;
  return write_json(name, j);
}

}  // namespace

TEST_CASE("hostile input: validate never reports valid with fewer samples than its resolution demands") {
  const std::string result = test::scratch_path("hostile_result.json");
  REQUIRE(run("plan " + scenario("iros09-scenario1") + " --json --out " + result).exit_code == 0);
  // Two waypoints straight through the thin bar.
  auto direct = nlohmann::json::parse(read_text(result));
  direct["path"] = {direct["path"].front(), direct["path"].back()};
  const std::string straight = write_json("straight.json", direct);
  CHECK(run("validate " + scenario("iros09-scenario1") + " " + straight).exit_code == 1);
  for (const char* resolution : {"1e-20", "1e-12", "1e-9"}) {
    CAPTURE(resolution);
    const Run r = run("validate " + scenario("iros09-scenario1") + " " + straight + " --resolution " + resolution);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "cannot be honoured"));
    CHECK(r.out.empty());
  }
  for (const char* resolution : {"nan", "inf", "0", "-0.001", "1.5", "0x1p-3", "1e309"}) {
    CAPTURE(resolution);
    const Run r = run("validate " + scenario("iros09-scenario1") + " " + straight + " --resolution " + resolution);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "--resolution"));
    CHECK(has(r.err, "(0, 1]"));
  }
}

TEST_CASE("hostile input: an edge resolution coarser than the robot's bound is refused by every planner") {
  const std::string file = with_planner_key("edge_resolution", 10);
  for (const char* planner : {"pmd", "prm", "rrtc"}) {
    for (const char* mode : {"paper", "lazy"}) {
      CAPTURE(planner);
      CAPTURE(mode);
      const Run r = run("plan " + file + " --planner " + planner + " --mode " + mode);
      CHECK(r.exit_code == 2);
      CHECK(has(r.err, file));
      CHECK(has(r.err, "planner.edge_resolution"));
      CHECK(has(r.err, "at most 0.01"));
    }
  }
  // The bound itself and anything finer plan (and validate).
  const std::string at_bound = with_planner_key("edge_resolution", 0.01);
  const std::string out = test::scratch_path("at_bound.json");
  CHECK(run("plan " + at_bound + " --json --out " + out).exit_code == 0);
  CHECK(run("validate " + at_bound + " " + out).exit_code == 0);
  // sah_tx90's bound is its own default, 0.0015.
  auto tx = nlohmann::json::parse(read_text(scenario("tx90-scenario1")));
  tx["planner"] = {{"edge_resolution", 0.002}};
  const Run r = run("check " + write_json("tx90_coarse.json", tx));
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "at most 0.0015"));
}

TEST_CASE("hostile input: a key given twice is an error, never the last value winning") {
  const std::string base = read_text(scenario("iros09-scenario1"));
  const auto close = base.rfind('}');
  REQUIRE(close != std::string::npos);
  const struct {
    const char* added;
    const char* key;
  } cases[] = {{", \"obstacles\": []", "'obstacles'"}, {", \"angles\": \"rad\"", "'angles'"}};
  for (const auto& c : cases) {
    CAPTURE(c.key);
    const std::string file = write_text("dup.json", base.substr(0, close) + c.added + "}");
    const Run r = run("check " + file);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, c.key));
    CHECK(has(r.err, "given twice"));
  }
  // Inside a nested object too: the planner block's seed.
  std::string text = base;
  const auto seed = text.find("\"seed\": 1");
  REQUIRE(seed != std::string::npos);
  text.insert(seed, "\"seed\": 7, ");
  const Run r = run("plan " + write_text("dup_seed.json", text));
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "'planner.seed'"));
}

TEST_CASE("hostile input: planner integers outside their range are errors, never wrapped") {
  const long long two32 = 4294967296LL;
  const struct {
    const char* key;
    long long value;
    int code;
    const char* says;
  } cases[] = {
      {"max_dimension", two32 + 1, 2, "0 .. 11"},
      {"max_dimension", 12, 2, "0 .. 11"},
      {"layer_trial_budget_dims", 12, 2, "0 .. 11"},
      {"layer_trial_budget", two32, 2, "0 .. 2^31 - 1"},
      {"max_trials", two32 + 100, 2, "1 .. 1000000"},
      {"max_trials", 0, 2, "1 .. 1000000"},
      {"n_per_dim", two32 + 8, 3, "kMaxHandSet"},
      {"n_per_dim", 7, 2, "even"},
      {"max_nodes", two32 + 20, 3, "kRoadmapNodes"},
      {"max_nodes", 4097, 3, "kRoadmapNodes"},
      {"max_nodes", 1, 2, "start and goal"},
      {"k_neighbors", 32, 3, "kNearestCapacity"},
      {"k_neighbors", 0, 2, "1 .. 2^63 - 1"},
      {"smoothing_attempts", -5, 2, "0 .. 100000"},
      {"smoothing_attempts", 1000000000, 2, "0 .. 100000"},
      {"prm_batch", 5000, 2, "1 .. 4096"},
      {"max_checks", -1, 2, "0 .. 2^63 - 1"},
      {"seed", -1, 2, "0 .. 2^63 - 1"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.key);
    CAPTURE(c.value);
    const Run r = run("plan " + with_planner_key(c.key, c.value));
    CHECK(r.exit_code == c.code);
    CHECK(has(r.err, std::string("'planner.") + c.key + "'"));
    CHECK(has(r.err, c.says));
  }
  // A seed beyond 64 bits in the file.
  auto j = scenario1();
  std::string text = j.dump();
  const auto pos = text.find("\"seed\":1");
  REQUIRE(pos != std::string::npos);
  text.replace(pos, 8, "\"seed\":99999999999999999999999");
  const Run r = run("plan " + write_text("seed_big.json", text));
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "beyond 64 bits"));
}

TEST_CASE("hostile input: command-line numbers are decimal and in range, never octal, clamped or wrapped") {
  for (const char* seed : {"010", "0x10", "99999999999999999999999", "-1", "1.5", "", "1e3", " 5"}) {
    CAPTURE(seed);
    const Run r = run("plan " + scenario("iros09-scenario1") + " --seed '" + seed + "'");
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "--seed"));
    CHECK(has(r.err, "0 .. 2^63 - 1"));
  }
  // The largest seed is taken as given.
  const Run ok = run("plan " + scenario("iros09-scenario1") + " --seed 9223372036854775807 --json");
  REQUIRE(ok.exit_code == 0);
  CHECK(nlohmann::json::parse(ok.out)["seed"] == 9223372036854775807ULL);
  for (const char* runs : {"0", "2147483648", "010", "-3"}) {
    CAPTURE(runs);
    const Run r = run("bench " + scenario("iros09-scenario1") + " --runs " + runs);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "--runs"));
  }
  // No message prints a 309-digit bound.
  const Run r = run("validate " + scenario("iros09-scenario1") + " x.json --resolution 2");
  CHECK(r.exit_code == 2);
  CHECK(r.err.size() < 300);
  CHECK(!has(r.err, "179769"));
}

TEST_CASE("hostile input: smoothing stops at max_checks") {
  auto j = scenario1();
  j["planner"]["smoothing_attempts"] = 100000;
  j["planner"]["max_checks"] = 5000;
  const Run r = run("plan " + write_json("smooth_budget.json", j) + " --json");
  CHECK(r.exit_code == 0);  // scenario 1's path is found in ~1200 checks; smoothing stops at the budget
  const auto result = nlohmann::json::parse(r.out);
  // Overrun by less than one batch of the batched checker (a batch is never split).
  CHECK(result["collision_checks"].get<long long>() <= 5000 + handplan::kBatchLanes - 1);
}

TEST_CASE("hostile input: a number no double holds (1e309) is bad input in every file") {
  const std::string text = read_text(scenario("iros09-scenario1"));
  const auto pos = text.find("0.01");  // the thin bar's radius
  REQUIRE(pos != std::string::npos);
  std::string big = text;
  big.replace(pos, 4, "1e309");
  const std::string file = write_text("e309.json", big);
  for (const char* command : {"check", "plan", "bench"}) {
    CAPTURE(command);
    const Run r = run(std::string(command) + " " + file);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "obstacles[1].radius"));
    CHECK(has(r.err, "1e309"));
  }
  // In a result file.
  const std::string result = test::scratch_path("e309_result.json");
  REQUIRE(run("plan " + scenario("iros09-scenario1") + " --json --out " + result).exit_code == 0);
  std::string rtext = read_text(result);
  const auto p = rtext.find("-15.0");
  REQUIRE(p != std::string::npos);
  rtext.replace(p, 5, "-1e309");
  const Run v = run("validate " + scenario("iros09-scenario1") + " " + write_text("e309_r.json", rtext));
  CHECK(v.exit_code == 2);
  CHECK(has(v.err, "path[0].arm[0]"));
  // In a robot file.
  auto robot = sah_arm3();
  std::string rt = robot.dump();
  const auto q = rt.find("\"scene_padding\":0.005");
  REQUIRE(q != std::string::npos);
  rt.replace(q, 21, "\"scene_padding\":1e400");
  write_text("sah_hand_geometry.json", read_text(test::source_dir() + "/config/robots/sah_hand_geometry.json"));
  const std::string robot_file = write_text("robot_e400.json", rt);
  const Run b = run("check " + scenario_with_robot("with_robot_e400.json", robot_file));
  CHECK(b.exit_code == 2);
  CHECK(has(b.err, "scene_padding"));
}

TEST_CASE("hostile input: a directory or a FIFO given as a file is refused at once") {
  const std::string dir = test::scratch_path("a_directory");
  ::mkdir(dir.c_str(), 0755);
  const Run d = run("check " + dir);
  CHECK(d.exit_code == 2);
  CHECK(has(d.err, "a directory"));
  CHECK(run("check " + scenario_with_robot("robot_dir.json", dir + "/")).exit_code == 2);
  const std::string fifo = test::scratch_path("a_fifo.json");
  ::unlink(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  const Run f = run("check " + scenario_with_robot("robot_fifo.json", fifo));
  CHECK(f.exit_code == 2);  // not 124: the timeout never fired
  CHECK(has(f.err, "a FIFO"));
  const Run v = run("validate " + scenario("iros09-scenario1") + " " + fifo);
  CHECK(v.exit_code == 2);
  // --out to a FIFO without a reader, or to a directory.
  CHECK(run("plan " + scenario("iros09-scenario1") + " --out " + fifo).exit_code == 2);
  CHECK(run("plan " + scenario("iros09-scenario1") + " --out " + dir).exit_code == 2);
  ::unlink(fifo.c_str());
}

TEST_CASE("hostile input: failed writes are errors") {
  const Run out = run("plan " + scenario("iros09-scenario1") + " --out /dev/full");
  CHECK(out.exit_code == 2);
  CHECK(has(out.err, "/dev/full"));
  for (const char* command : {"plan", "check"}) {
    CAPTURE(command);
    const Run r = test::run_command(std::string(HANDPLAN_CLI) + " " + command + " " + scenario("iros09-scenario1") +
                                    " --json > /dev/full");
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "stdout"));
  }
  const Run c = test::run_command(std::string(HANDPLAN_CONTROLLER) + " --no-realtime --max-seconds 0.05 > /dev/full");
  CHECK(c.exit_code == 2);
  // plan X --out X: the scenario is not overwritten.
  const std::string own = write_text("own.json", read_text(scenario("iros09-scenario1")));
  const std::string before = read_text(own);
  const Run r = run("plan " + own + " --out " + own);
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "an input of this run"));
  CHECK(read_text(own) == before);
}

TEST_CASE("hostile input: a typo'd subcommand is named") {
  const Run r = run("plna " + scenario("iros09-scenario1"));
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "\"plna\""));
  CHECK(has(r.err, "plan"));
}

TEST_CASE("hostile input: inputs beyond a compiled capacity exit 3 naming it") {
  SUBCASE("10,000 obstacles") {
    auto j = scenario1();
    const auto sphere = nlohmann::json{{"type", "sphere"}, {"xyz", {5, 5, 5}}, {"radius", 0.1}};
    j["obstacles"] = nlohmann::json::array();
    for (int i = 0; i < 10000; ++i) j["obstacles"].push_back(sphere);
    const Run r = run("check " + write_json("many.json", j));
    CHECK(r.exit_code == 3);
    CHECK(has(r.err, "kMaxObstacles"));
  }
  SUBCASE("a convex obstacle of 49 vertices") {
    auto j = scenario1();
    nlohmann::json verts = nlohmann::json::array();
    for (int i = 0; i < 49; ++i) verts.push_back({0.01 * i, 0.02 * (i % 7), 0.03 * (i % 5)});
    j["obstacles"].push_back({{"type", "convex"}, {"xyz", {2, 2, 2}}, {"vertices", verts}});
    const Run r = run("check " + write_json("hull49.json", j));
    CHECK(r.exit_code == 3);
    CHECK(has(r.err, "kMaxHullVertices"));
  }
  SUBCASE("a name of 32 bytes, counted in bytes and characters") {
    auto j = scenario1();
    j["obstacles"][0]["name"] = std::string(16, 'a') + "\xc3\xb1\xc3\xb1\xc3\xb1\xc3\xb1\xc3\xb1\xc3\xb1\xc3\xb1\xc3\xb1";
    const Run r = run("check " + write_json("long_name.json", j));
    CHECK(r.exit_code == 3);
    CHECK(has(r.err, "obstacles[0].name"));
    CHECK(has(r.err, "32 bytes (24 characters)"));
  }
  SUBCASE("a robot of 21 DOF") {
    auto robot = sah_arm3();
    for (int i = 0; i < 8; ++i) robot["dofs"].insert(robot["dofs"].begin(), {{"name", "extra" + std::to_string(i)}, {"range", {0, 1}}});
    const Run r = run("check " + scenario_with_robot("r21.json", robot_copy("robot21.json", robot)));
    CHECK(r.exit_code == 3);
    CHECK(has(r.err, "kMaxDofs"));
  }
}

TEST_CASE("hostile input: names are unique, printable, and the robot's hand DOF are the SAH's") {
  SUBCASE("duplicate obstacle names") {
    auto j = scenario1();
    j["obstacles"][2]["name"] = j["obstacles"][1]["name"];
    const Run r = run("check " + write_json("dup_names.json", j));
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "obstacles[2].name"));
  }
  SUBCASE("control characters are refused and never printed raw") {
    auto j = scenario1();
    j["obstacles"][0]["name"] = "bar\x1b[31m";
    const Run r = run("check " + write_json("ctrl.json", j));
    CHECK(r.exit_code == 2);
    CHECK(!has(r.err, "\x1b"));
    CHECK(has(r.err, "\\u001b"));
    j = scenario1();
    j["obstacles"][0]["type"] = "\x07";
    const Run t = run("check " + write_json("ctrl_type.json", j));
    CHECK(t.exit_code == 2);
    CHECK(!has(t.err, "\x07"));
  }
  SUBCASE("robot files: repeated and misnamed DOF, a zero ratio, a loose capsule") {
    auto robot = sah_arm3();
    robot["dofs"][1]["name"] = robot["dofs"][0]["name"];
    Run r = run("check " + scenario_with_robot("rd.json", robot_copy("robot_dup.json", robot)));
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "dofs[1].name"));
    robot = sah_arm3();
    robot["dofs"][3]["name"] = "thumb_spin";
    r = run("check " + scenario_with_robot("rn.json", robot_copy("robot_name.json", robot)));
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "thumb_rotation"));
    robot = sah_arm3();
    for (auto& f : robot["frames"]) {
      if (f.contains("dof")) {
        f["ratio"] = 0;
        break;
      }
    }
    r = run("check " + scenario_with_robot("rr.json", robot_copy("robot_ratio.json", robot)));
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "ratio"));
  }
}

TEST_CASE("hostile input: validate reports a degrees scenario in degrees") {
  // An empty scene, and a path whose middle waypoint turns the shoulder past
  // its range (-22.5 .. 22.5 deg): the first bad sample is out of range.
  auto j = scenario1();
  j["obstacles"] = nlohmann::json::array();
  const std::string empty = write_json("deg_empty.json", j);
  nlohmann::json middle = {{"arm", j["start"]["arm"]}, {"hand", j["start"]["hand"]}};
  middle["arm"][0] = 30.0;
  const nlohmann::json result = {
      {"path", {{{"arm", j["start"]["arm"]}, {"hand", j["start"]["hand"]}}, middle,
                {{"arm", j["goal"]["arm"]}, {"hand", j["goal"]["hand"]}}}}};
  const Run r = run("validate " + empty + " " + write_json("deg_bad.json", result));
  CHECK(r.exit_code == 1);
  CHECK(has(r.err, "out of range: shoulder = 22.5"));
  CHECK(has(r.err, " deg (range -22.5 .. 22.5 deg)"));
  CHECK(!has(r.err, " rad"));
}

TEST_CASE("hostile input: the controller's options exit 2 with their range") {
  const struct {
    const char* args;
    const char* says;
  } cases[] = {
      {"--max-seconds 1e300", "(0, 3600]"}, {"--max-seconds 0", "(0, 3600]"},
      {"--goal-tolerance nan", "(0, 1]"},   {"--seed -1", "0 .. 2^64 - 1"},
      {"--seed abc", "0 .. 2^64 - 1"},      {"--seed 18446744073709551616", "0 .. 2^64 - 1"},
      {"--plan-budget 0", "1 .. "},         {"--bogus", "--bogus"},
      {"--seed", "--seed"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.args);
    const Run r = controller(c.args);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, c.says));
  }
  CHECK(controller("--help").exit_code == 0);
}

TEST_CASE("hostile input: the controller honours the scenario's planner block and says 'goal reached' only then") {
  // A check budget too small to plan: the block's max_checks reaches the planner.
  auto j = nlohmann::json::parse(read_text(scenario("iros09-scenario2")));
  j["planner"]["max_checks"] = 50;
  const Run budget = controller(write_json("ctl_budget.json", j) + " --max-seconds 5");
  CHECK(budget.exit_code == 1);
  CHECK(has(budget.out, "planning: budget_exhausted"));
  CHECK(!has(budget.out, "goal reached"));
  // The block's edge_resolution too: above the robot's bound it is refused on load.
  j = nlohmann::json::parse(read_text(scenario("iros09-scenario2")));
  j["planner"]["edge_resolution"] = 10;
  const Run coarse = controller(write_json("ctl_coarse.json", j));
  CHECK(coarse.exit_code == 2);
  CHECK(has(coarse.err, "planner.edge_resolution"));
  // Time up during the execution: not "ok", not "goal reached", exit 1.
  const Run late = controller("--max-seconds 1.5");
  CHECK(late.exit_code == 1);
  CHECK(has(late.out, "final: time up"));
  CHECK(!has(late.out, "goal reached"));
}

}  // namespace hostile_input
