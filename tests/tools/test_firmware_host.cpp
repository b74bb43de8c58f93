// The firmware image's host-checkable parts (docs/CROSS.md), built for this
// machine: its decimal formatter against the C library, its JSON writer, the
// scenario generated from JSON at build time against the loaders' structs, and
// its printed result against the CLI's result writer for the same plan.
#include <doctest/doctest.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "decimal.hpp"
#include "embedded_scenario.hpp"
#include "handplan/firmware_bindings.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "image_app.hpp"
#include "json_writer.hpp"
#include "plan_json.hpp"
#include "result_io.hpp"
#include "run_planner.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"

namespace test = handplan::test;
namespace board = handplan::board;
using handplan::DofVector;

namespace {

std::uint64_t bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// The 17 significant digits of the C library's %.17e, trailing zeros dropped,
// and its decimal exponent: an independent, correctly rounded reference (glibc).
std::string reference_digits(double v, int* exponent) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.16e", std::fabs(v));
  std::string digits;
  const char* p = buf;
  for (; *p != 'e'; ++p) {
    if (*p != '.') digits += *p;
  }
  *exponent = std::atoi(p + 1);
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  return digits;
}

// The same from the formatter's output.
std::string formatted_digits(const char* text, int* exponent) {
  std::string digits;
  int point = -1;
  const char* p = text;
  if (*p == '-') ++p;
  int count = 0;
  for (; *p != '\0' && *p != 'e'; ++p) {
    if (*p == '.') {
      point = count;
    } else {
      digits += *p;
      ++count;
    }
  }
  if (point < 0) point = count;
  int exp10 = *p == 'e' ? std::atoi(p + 1) : 0;
  // Leading zeros ("0.000123") move the exponent.
  std::size_t lead = 0;
  while (lead + 1 < digits.size() && digits[lead] == '0') ++lead;
  digits.erase(0, lead);
  *exponent = exp10 + point - 1 - static_cast<int>(lead);
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  return digits;
}

void check_round_trip(double v) {
  char text[board::kDecimalBufferSize];
  const std::size_t n = board::format_double(v, text);
  INFO("value bits 0x" << std::hex << bits_of(v) << ", text " << text);
  REQUIRE(n == std::strlen(text));
  REQUIRE(n < board::kDecimalBufferSize);
  char* end = nullptr;
  const double back = std::strtod(text, &end);
  CHECK(*end == '\0');
  CHECK(bits_of(back) == bits_of(v));
  if (v != 0.0) {
    int e_ref = 0, e_fmt = 0;
    const std::string ref = reference_digits(v, &e_ref);
    const std::string got = formatted_digits(text, &e_fmt);
    CHECK(got == ref);
    CHECK(e_fmt == e_ref);
  }
  // A JSON number, as nlohmann-json reads it.
  CHECK(bits_of(nlohmann::json::parse(text).get<double>()) == bits_of(v));
}

std::string write_json(void (*fill)(board::JsonWriter&)) {
  std::string out;
  board::TextSink sink{[](const char* text, void* ctx) { static_cast<std::string*>(ctx)->append(text); }, &out};
  {
    board::JsonWriter w(sink);
    fill(w);
  }
  return out;
}

}  // namespace

TEST_CASE("firmware decimal formatter: special and boundary values round-trip with the C library's digits") {
  const double values[] = {1.0,
                           -1.0,
                           0.1,
                           -0.3,
                           1.0 / 3.0,
                           2.0 / 3.0,
                           57.29577951308232,
                           M_PI,
                           1e-5,
                           9.9999999999999991e-6,
                           1e16,
                           9999999999999998.0,
                           1e17,
                           123456789012345678.0,
                           0.5,
                           5e-324,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::epsilon(),
                           9007199254740993.0,
                           2.5,
                           1e300,
                           1e-300,
                           0.000123456789};
  for (double v : values) check_round_trip(v);

  char text[board::kDecimalBufferSize];
  board::format_double(0.0, text);
  CHECK(std::string(text) == "0.0");
  board::format_double(-0.0, text);
  CHECK(std::string(text) == "-0.0");
  CHECK(std::signbit(std::strtod(text, nullptr)));
  board::format_double(std::numeric_limits<double>::quiet_NaN(), text);
  CHECK(std::string(text) == "null");
  board::format_double(-std::numeric_limits<double>::infinity(), text);
  CHECK(std::string(text) == "null");
  board::format_double(12.5, text);
  CHECK(std::string(text) == "12.5");
  board::format_double(100.0, text);
  CHECK(std::string(text) == "100.0");
}

TEST_CASE("firmware decimal formatter: random doubles round-trip exactly (seeded sweep)") {
  const int n = test::sweep_count(20000);
  std::mt19937_64 rng(test::sweep_seed(5));
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  int checked = 0;
  for (int i = 0; i < n; ++i) {
    // Every finite bit pattern is fair game; half of the cases are plain
    // angles in degrees, the values a path holds.
    double v = 0.0;
    if (i % 2 == 0) {
      const std::uint64_t b = rng();
      std::memcpy(&v, &b, sizeof v);
      if (!std::isfinite(v)) continue;
    } else {
      v = angle(rng);
    }
    check_round_trip(v);
    ++checked;
  }
  CHECK(checked > n / 2);
}

TEST_CASE("firmware integer formatter matches std::to_string") {
  const long long values[] = {0, 1, -1, 42, -1234567890123LL, std::numeric_limits<long long>::max(),
                              std::numeric_limits<long long>::min()};
  for (long long v : values) {
    char text[board::kDecimalBufferSize];
    board::format_int(v, text);
    CHECK(std::string(text) == std::to_string(v));
  }
}

TEST_CASE("firmware JSON writer: nesting, commas, escapes, chunked output parse back") {
  const std::string out = write_json([](board::JsonWriter& w) {
    w.begin_object();
    w.key("a");
    w.value(1);
    w.key("quote\"and\\backslash\n");
    w.value("tab\there");
    w.key("list");
    w.begin_array();
    for (int i = 0; i < 300; ++i) w.value(i * 0.25);  // longer than one chunk
    w.begin_object();
    w.end_object();
    w.null();
    w.value(true);
    w.end_array();
    w.key("big");
    w.value(std::uint64_t{18446744073709551615u});
    w.end_object();
    CHECK_FALSE(w.failed());
  });
  const auto j = nlohmann::json::parse(out);
  CHECK(j["a"] == 1);
  CHECK(j["quote\"and\\backslash\n"] == "tab\there");
  REQUIRE(j["list"].size() == 303);
  CHECK(j["list"][299].get<double>() == 299 * 0.25);
  CHECK(j["list"][300].is_object());
  CHECK(j["list"][301].is_null());
  CHECK(j["list"][302] == true);
  CHECK(j["big"].get<std::uint64_t>() == 18446744073709551615u);
}

TEST_CASE("embedded scenario: the generated structs hold exactly what the JSON loaders produce") {
  const handplan::io::ScenarioFile s = handplan::io::load_scenario(HANDPLAN_EMBEDDED_SCENARIO_FILE);
  auto robot = std::make_unique<handplan::RobotModel>();
  auto scene = std::make_unique<handplan::Scene>();
  handplan::PlanRequest request;
  handplan::embedded::fill_robot(*robot);
  handplan::embedded::fill_scene(*scene);
  handplan::embedded::fill_request(request);
  const handplan::RobotModel& r = *s.robot;

  CHECK(std::string(handplan::embedded::kScenario.name) == s.name);
  CHECK(std::string(handplan::embedded::kScenario.angle_unit) == s.angle_unit);
  CHECK(handplan::embedded::kScenario.from_rad == 1.0 / handplan::io::angle_to_rad(s));
  REQUIRE(robot->dof_count == r.dof_count);
  REQUIRE(robot->arm_dofs == r.arm_dofs);
  for (int d = 0; d < r.dof_count; ++d) {
    const auto k = static_cast<std::size_t>(d);
    CHECK(std::string(robot->dofs[k].name.c_str()) == r.dofs[k].name.c_str());
    CHECK(robot->dofs[k].lower == r.dofs[k].lower);
    CHECK(robot->dofs[k].upper == r.dofs[k].upper);
  }
  REQUIRE(robot->frame_count == r.frame_count);
  for (int f = 0; f < r.frame_count; ++f) {
    const auto& a = robot->frames[static_cast<std::size_t>(f)];
    const auto& b = r.frames[static_cast<std::size_t>(f)];
    CHECK(std::string(a.name.c_str()) == b.name.c_str());
    CHECK(a.parent == b.parent);
    CHECK(a.pre.R == b.pre.R);
    CHECK(a.pre.t == b.pre.t);
    CHECK((a.alpha == b.alpha && a.a == b.a && a.theta == b.theta && a.d == b.d));
    CHECK((a.dof == b.dof && a.sign == b.sign && a.ratio == b.ratio));
  }
  REQUIRE(robot->shape_count == r.shape_count);
  int vertices = 0;
  for (int i = 0; i < r.shape_count; ++i) {
    const auto& a = robot->shapes[static_cast<std::size_t>(i)];
    const auto& b = r.shapes[static_cast<std::size_t>(i)];
    INFO("robot shape " << b.name.c_str());
    CHECK(std::string(a.name.c_str()) == b.name.c_str());
    CHECK(a.frame == b.frame);
    CHECK(a.hand == b.hand);
    CHECK(a.shape.type == b.shape.type);
    CHECK((a.shape.radius == b.shape.radius && a.shape.half_length == b.shape.half_length));
    CHECK(a.shape.half_extents == b.shape.half_extents);
    CHECK(a.shape.local.R == b.shape.local.R);
    CHECK(a.shape.local.t == b.shape.local.t);
    CHECK(a.shape.hull_center == b.shape.hull_center);
    CHECK(a.shape.hull_radius == b.shape.hull_radius);
    REQUIRE(a.shape.vertex_count == b.shape.vertex_count);
    for (int v = 0; v < b.shape.vertex_count; ++v) {
      CHECK(a.shape.vertices[static_cast<std::size_t>(v)] == b.shape.vertices[static_cast<std::size_t>(v)]);
      ++vertices;
    }
    CHECK((a.bound_p0 == b.bound_p0 && a.bound_p1 == b.bound_p1 && a.bound_radius == b.bound_radius));
  }
  CHECK(vertices > 0);  // the hand hulls are in the model
  REQUIRE(robot->allowed_count == r.allowed_count);
  for (int i = 0; i < r.allowed_count; ++i) {
    CHECK(robot->allowed[static_cast<std::size_t>(i)].a == r.allowed[static_cast<std::size_t>(i)].a);
    CHECK(robot->allowed[static_cast<std::size_t>(i)].b == r.allowed[static_cast<std::size_t>(i)].b);
  }
  CHECK(robot->scene_padding == r.scene_padding);
  CHECK(robot->self_padding == r.self_padding);
  CHECK(robot->pmd.dims == r.pmd.dims);
  CHECK(robot->pmd.published == r.pmd.published);
  CHECK(robot->pmd.basis == r.pmd.basis);
  CHECK(robot->pmd.mean == r.pmd.mean);
  CHECK(robot->pmd.half_side == r.pmd.half_side);
  CHECK(robot->pmd.coordinate == r.pmd.coordinate);
  CHECK(robot->pmd.gain == r.pmd.gain);
  CHECK(robot->pmd.offset == r.pmd.offset);

  REQUIRE(scene->count == s.scene->count);
  for (int i = 0; i < scene->count; ++i) {
    const auto& a = scene->obstacles[static_cast<std::size_t>(i)];
    const auto& b = s.scene->obstacles[static_cast<std::size_t>(i)];
    CHECK(std::string(a.name.c_str()) == b.name.c_str());
    CHECK(a.shape.type == b.shape.type);
    CHECK(a.shape.local.R == b.shape.local.R);
    CHECK(a.shape.local.t == b.shape.local.t);
    CHECK((a.shape.radius == b.shape.radius && a.shape.half_length == b.shape.half_length));
    CHECK(a.shape.half_extents == b.shape.half_extents);
    CHECK(a.shape.vertex_count == b.shape.vertex_count);
  }
  // The scene as the C API's constant data: what obstacle_view() makes of each loaded obstacle.
  REQUIRE(handplan::embedded::kObstacleCount == s.scene->count);
  for (int i = 0; i < s.scene->count; ++i) {
    const handplan_obstacle& a = handplan::embedded::kObstacles[i];
    const handplan_obstacle b = handplan::firmware::obstacle_view(s.scene->obstacles[static_cast<std::size_t>(i)]);
    CHECK(std::string(a.name) == b.name);
    CHECK(a.type == b.type);
    CHECK((a.radius == b.radius && a.half_length == b.half_length));
    CHECK(std::memcmp(a.half_extents, b.half_extents, sizeof a.half_extents) == 0);
    CHECK(std::memcmp(a.position, b.position, sizeof a.position) == 0);
    CHECK(std::memcmp(a.rotation, b.rotation, sizeof a.rotation) == 0);
    REQUIRE(a.vertex_count == b.vertex_count);
    CHECK((a.vertex_count == 0 ||
           std::memcmp(a.vertices, b.vertices, 3 * sizeof(double) * static_cast<std::size_t>(a.vertex_count)) == 0));
  }

  CHECK(request.start == s.start.q);
  CHECK(request.goal == s.goal.q);
  CHECK(request.params.seed == s.params.seed);
  CHECK(request.params.delta == s.params.delta);
  CHECK(request.params.n_per_dim == s.params.n_per_dim);
  CHECK(request.params.mode == s.params.mode);
  CHECK(request.params.k_neighbors == s.params.k_neighbors);
  CHECK(request.params.edge_resolution == s.params.edge_resolution);
  CHECK(request.params.max_checks == s.params.max_checks);
  CHECK(request.cancel == nullptr);
}

TEST_CASE("embedded scenario: plans exactly like the JSON one, and the firmware prints what the CLI prints") {
  const handplan::io::ScenarioFile s = handplan::io::load_scenario(HANDPLAN_EMBEDDED_SCENARIO_FILE);
  auto robot = std::make_unique<handplan::RobotModel>();
  auto scene = std::make_unique<handplan::Scene>();
  handplan::PlanRequest embedded_request;
  handplan::embedded::fill_robot(*robot);
  handplan::embedded::fill_scene(*scene);
  handplan::embedded::fill_request(embedded_request);

  using Planner = handplan::PmdPlanner<>;
  auto from_json = std::make_unique<Planner>();
  auto from_embedded = std::make_unique<Planner>();
  auto r_json = std::make_unique<handplan::PlanResult>();
  auto r_emb = std::make_unique<handplan::PlanResult>();
  REQUIRE(from_json->init(s.robot.get(), s.scene.get()) == handplan::Status::Ok);
  REQUIRE(from_embedded->init(robot.get(), scene.get()) == handplan::Status::Ok);
  handplan::PlanRequest json_request;
  json_request.start = s.start.q;
  json_request.goal = s.goal.q;
  json_request.params = s.params;
  from_json->plan(json_request, *r_json);
  from_embedded->plan(embedded_request, *r_emb);

  REQUIRE(r_json->status == handplan::Status::Ok);  // scenario 1 is solvable with its seed
  CHECK(r_emb->status == r_json->status);
  CHECK(r_emb->nodes == r_json->nodes);
  CHECK(r_emb->edges == r_json->edges);
  CHECK(r_emb->collision_checks == r_json->collision_checks);
  CHECK(r_emb->path_length == r_json->path_length);
  REQUIRE(r_emb->path.size() == r_json->path.size());
  for (std::size_t i = 0; i < r_json->path.size(); ++i) CHECK(r_emb->path[i] == r_json->path[i]);

  // The firmware's writer against the CLI's, on the same result.
  handplan::io::ResultMeta meta;
  meta.seed = s.params.seed;
  meta.time_us = 1234.5;
  nlohmann::json cli = handplan::io::result_json(s, from_json->checker().world(), *r_json, meta);
  cli.erase("joints");  // the DOF names: the image's printer does not write them (docs/FORMATS.md)
  std::vector<double> joints;
  const handplan::PlanningSpace& space = from_embedded->checker().space();
  for (std::size_t i = 0; i < r_emb->path.size(); ++i) {
    DofVector q;
    space.to_joints(r_emb->path[i], q);
    for (int d = 0; d < q.size(); ++d) joints.push_back(q[d]);
  }
  std::string text;
  {
    board::TextSink sink{[](const char* t, void* ctx) { static_cast<std::string*>(ctx)->append(t); }, &text};
    board::JsonWriter w(sink);
    board::PlanJsonMeta fmeta;
    fmeta.planner = "pmd";  // a FIND PATH result, as the CLI's meta says
    fmeta.seed = embedded_request.params.seed;
    fmeta.time_us = 1234.5;
    board::PathView path;
    path.q_rad = joints.data();
    path.waypoints = static_cast<int>(r_emb->path.size());
    path.dof_count = robot->dof_count;
    w.begin_object();
    board::write_plan_members(w, handplan::embedded::kScenario,
                              board::summary_of(*r_emb, from_embedded->checker().world()), path, fmeta);
    w.end_object();
    CHECK_FALSE(w.failed());
  }
  const nlohmann::json fw = nlohmann::json::parse(text);
  // Same keys and, number by number, the same doubles (nlohmann compares
  // integers and floats by value).
  CHECK(fw == cli);
  for (auto it = cli.begin(); it != cli.end(); ++it) {
    INFO("key " << it.key());
    CHECK(fw.contains(it.key()));
    if (fw.contains(it.key())) CHECK(fw[it.key()] == it.value());
  }
  REQUIRE(fw["path"].size() == r_json->path.size());
  CHECK(fw["path"].size() >= 2);
}

TEST_CASE("firmware image's run on this machine: through the C API on the mock devices, the CLI's path and figures") {
  const handplan::io::ScenarioFile s = handplan::io::load_scenario(HANDPLAN_EMBEDDED_SCENARIO_FILE);
  // The C API's default planner is the CLI's.
  handplan::io::PlanRun& cli_run = handplan::io::run_planner(s, handplan::io::default_planner(), s.params);
  REQUIRE(cli_run.result.status == handplan::Status::Ok);
  handplan::io::ResultMeta meta;
  meta.planner = handplan::io::default_planner();
  meta.seed = s.params.seed;
  const nlohmann::json cli = handplan::io::result_json(s, *cli_run.world, cli_run.result, meta);

  // Small plan steps, as the image takes them: the path must not depend on the budget.
  int ticks = 0;
  static int* tick_counter = nullptr;
  tick_counter = &ticks;
  const board::ImageRun run = board::plan_embedded(20, [] { return static_cast<std::uint64_t>(++*tick_counter); });
  INFO("failed call: " << (run.failed_call != nullptr ? run.failed_call : "none"));
  REQUIRE(run.failed_call == nullptr);
  CHECK(run.params_match);
  CHECK(run.status == HANDPLAN_OK);
  CHECK(run.steps > 1);             // the budget split the query
  CHECK(run.plan_ticks > 0);        // the tick source was used around every call
  // Two readings around each call: handplan_init, handplan_set_scene, plan_begin, every step.
  CHECK(ticks == 2 * (run.steps + 1) + 4);
  CHECK(run.init_ticks == 1);
  CHECK(run.set_scene_ticks == 1);

  std::string text;
  {
    board::TextSink sink{[](const char* t, void* ctx) { static_cast<std::string*>(ctx)->append(t); }, &text};
    board::JsonWriter w(sink);
    w.begin_object();
    board::write_image_result(w, run, 0.0);
    w.end_object();
    CHECK_FALSE(w.failed());
  }
  // The image then executes the path on the mock at 1 kHz, timing every tick.
  ticks = 0;
  const board::ExecuteRun exec = board::execute_embedded(60000, [] { return static_cast<std::uint64_t>(++*tick_counter); });
  CHECK(exec.status == HANDPLAN_OK);
  CHECK(exec.goal_reached);
  CHECK_FALSE(exec.contact);
  CHECK(exec.trajectory_duration > 0.0);
  CHECK(std::abs(exec.cycles - exec.trajectory_duration / 1e-3) < 50.0);  // the mock settles within a few ticks
  CHECK(exec.execute_ticks == 1);
  CHECK(exec.max_tick_ticks == 1);
  CHECK(ticks == 2 * (exec.cycles + 1));
  board::finish_embedded();
  const nlohmann::json fw = nlohmann::json::parse(text);
  // What the C API does not report is left out; everything else is the CLI's.
  for (const char* absent : {"box_grown", "smoothed", "diagnostics", "joints"}) CHECK_FALSE(fw.contains(absent));
  for (auto it = cli.begin(); it != cli.end(); ++it) {
    if (it.key() == "time_us" || it.key() == "box_grown" || it.key() == "smoothed" || it.key() == "diagnostics" ||
        it.key() == "joints") {
      continue;
    }
    INFO("key " << it.key());
    REQUIRE(fw.contains(it.key()));
    CHECK(fw[it.key()] == it.value());
  }
}
