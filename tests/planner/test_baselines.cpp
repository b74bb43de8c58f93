// The full-space baselines (PRM in both edge modes, RRT-Connect) on the real
// sah_arm3 robot in synthetic scenes built here: thin walls in the plane
// y = 0, which the whole arm lies in when the shoulder is at its centre
// (normalized 0.5). Start and goal have the shoulder at its two limits, so
// every path crosses that plane:
//   free        no obstacles;
//   gap         a wall at x >= 0.35, just beyond the reach of the start's hand
//               (x >= 0.2 without hand hulls): the arm must fold up (the
//               straight line, with the last link level, hits it);
//   impossible  the gap wall, its mirror at x <= -0.2 and a roof over the
//               slot between them: with the shoulder centred, no posture of
//               the arm fits in the slot (checked on a grid below), so no
//               path exists.
// Every returned path is re-checked densely by a checker of the test's own.
// Until config/robots/sah_hand_geometry.json is committed the robot has no
// hand hulls, and the gap wall moves in to where the bare last link reaches.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "alloc_counter.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/prm_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"
#include "robot_io.hpp"
#include "command.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

constexpr double kDenseStep = 0.002;  // the independent re-check: 5x finer than the default edge resolution

// sah_arm3 as committed, with its hand hulls when
// config/robots/sah_hand_geometry.json exists; else a copy in a temporary
// folder without "hand_geometry" (arm shapes only: the hand never collides).
const RobotModel& test_robot() {
  static std::unique_ptr<RobotModel> robot = [] {
    namespace fs = std::filesystem;
    const fs::path robots = fs::path(test::source_dir()) / "config" / "robots";
    if (fs::exists(robots / "sah_hand_geometry.json")) return io::load_robot((robots / "sah_arm3.json").string());
    std::ifstream in(robots / "sah_arm3.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j.erase("hand_geometry");
    const std::string copy = test::scratch_path("sah_arm3.json");
    std::ofstream(copy) << j.dump(1);
    return io::load_robot(copy);
  }();
  return *robot;
}

bool has_hand_geometry() {
  return std::filesystem::exists(std::filesystem::path(test::source_dir()) / "config/robots/sah_hand_geometry.json");
}

void add_box(Scene& scene, const Vec3& centre, const Vec3& size) {
  Obstacle& o = scene.obstacles[static_cast<std::size_t>(scene.count++)];
  o.name.assign("wall");
  o.shape.type = ShapeType::Box;
  o.shape.half_extents = 0.5 * size;
  o.shape.local.t = centre;
}

enum class SceneKind { Free, Gap, Impossible };

std::unique_ptr<Scene> make_scene(SceneKind kind) {
  auto scene = std::make_unique<Scene>();
  if (kind == SceneKind::Gap) {
    const double x_min = has_hand_geometry() ? 0.35 : 0.2;
    add_box(*scene, Vec3(x_min + 0.5, 0.0, 0.5), Vec3(1.0, 0.05, 2.0));
  } else if (kind == SceneKind::Impossible) {
    add_box(*scene, Vec3(0.7, 0.0, 0.5), Vec3(1.0, 0.05, 2.0));   // x in [0.2, 1.2]
    add_box(*scene, Vec3(-0.7, 0.0, 0.5), Vec3(1.0, 0.05, 2.0));  // x in [-1.2, -0.2]
    add_box(*scene, Vec3(0.0, 0.0, 1.0), Vec3(0.4, 0.05, 1.1));   // the roof, z >= 0.45
  }
  return scene;
}

// Planning coordinates: shoulder, forearm, palm (normalized), then every
// glove coordinate at `hand`.
DofVector planning(double shoulder, double forearm, double palm, double hand) {
  DofVector x(test_robot().arm_dofs + test_robot().pmd.dims);
  x.setConstant(hand);
  x[0] = shoulder;
  x[1] = forearm;
  x[2] = palm;
  return x;
}

DofVector joints(const DofVector& x) {
  DofVector q;
  PlanningSpace(&test_robot()).to_joints(x, q);
  return q;
}

// Hand postures free of self-collision (every glove coordinate at 0.4 or
// more puts the thumb into the index finger).
constexpr double kStartHand = 0.3;
constexpr double kGoalHand = 0.25;

// Start and goal of a scene (in the walled ones the shoulder at its limits).
PlanRequest request_for(SceneKind kind, std::uint64_t seed = 1) {
  PlanRequest r;
  if (kind == SceneKind::Free) {
    r.start = joints(planning(0.1, 0.2, 0.3, kStartHand));
    r.goal = joints(planning(0.9, 0.7, 0.8, kGoalHand));
  } else {
    r.start = joints(planning(0.0, 0.0, 0.0, kStartHand));  // last link level, pointing out
    r.goal = joints(planning(1.0, 0.0, 0.0, kGoalHand));
  }
  r.params.seed = seed;
  return r;
}

bool same_bits(const DofVector& a, const DofVector& b) {
  if (a.size() != b.size()) return false;
  for (int i = 0; i < a.size(); ++i) {
    if (!(a[i] == b[i])) return false;
  }
  return true;
}

// The dense re-check of the straight segment a-b, sampled every kDenseStep
// or finer: how many samples are invalid, the longest run of consecutive
// invalid ones (as a length in normalized units: (run - 1) * spacing, a lower
// bound of the invalid stretch), and where the first one lies (t in [0,1]).
struct DenseCheck {
  int invalid = 0;
  double longest_invalid = 0.0;
  double first_bad_t = -1.0;
};

DenseCheck dense_check(ConfigChecker& checker, const DofVector& a, const DofVector& b) {
  DenseCheck out;
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / kDenseStep)));
  int run = 0;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (checker.valid(DofVector(a + t * (b - a)))) {
      run = 0;
      continue;
    }
    if (out.invalid++ == 0) out.first_bad_t = t;
    ++run;
    out.longest_invalid = std::max(out.longest_invalid, (run - 1) * length / steps);
  }
  return out;
}

// The spacing of the local planner's samples on a segment of this length:
// any invalid stretch it passes is shorter than that.
double local_spacing(double length, double resolution) {
  return length / std::ldexp(1.0, bisection_depth(length, resolution));
}

// The checks every returned path must pass: it starts and ends exactly at the
// query's planning coordinates, every waypoint is valid and every segment
// densely valid up to what a sampled local planner cannot see (a checker of
// the test's own: an invalid stretch, if any, must be shorter than the
// spacing of the local planner's samples on that segment; a missed obstacle,
// an unchecked or wrong edge gives far longer ones), and path_length is its
// length in joint units. Finger-finger self-collision has no padding, so a
// brief graze between two samples of an edge is possible (a few per hundred
// RRT-Connect paths here); they are counted and reported, not failed.
void check_solution(const Scene& scene, const PlanRequest& request, const PlanResult& result) {
  REQUIRE(result.status == Status::Ok);
  REQUIRE(result.solved);
  REQUIRE(result.path.size() >= 2);
  CHECK(result.dimension == 0);
  CHECK(result.dims_tried == 1);
  const PlanningSpace space(&test_robot());
  DofVector x_start, x_goal;
  REQUIRE(space.from_joints(request.start, x_start) == Status::Ok);
  REQUIRE(space.from_joints(request.goal, x_goal) == Status::Ok);
  CHECK(same_bits(result.path[0], x_start));
  CHECK(same_bits(result.path.back(), x_goal));
  auto checker = std::make_unique<ConfigChecker>();
  REQUIRE(checker->init(&test_robot(), &scene) == Status::Ok);
  double length = 0.0;
  int grazed = 0;
  for (std::size_t i = 0; i < result.path.size(); ++i) {
    INFO("waypoint " << i);
    CHECK(checker->valid(result.path[i]));
  }
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const DofVector& a = result.path[i - 1];
    const DofVector& b = result.path[i];
    const DenseCheck dense = dense_check(*checker, a, b);
    const double spacing = local_spacing((b - a).norm(), request.params.edge_resolution);
    INFO("segment " << i - 1 << " -> " << i << " of " << result.path.size() - 1 << ": " << dense.invalid
                    << " invalid samples from t = " << dense.first_bad_t << ", longest stretch "
                    << dense.longest_invalid << ", local planner spacing " << spacing);
    CHECK(dense.longest_invalid < spacing);
    grazed += dense.invalid > 0 ? 1 : 0;
    length += space.joint_distance(a, b);
  }
  if (grazed > 0) MESSAGE("segments with a graze shorter than the local planner's spacing: " << grazed);
  CHECK(result.path_length == doctest::Approx(length).epsilon(1e-12));
  CHECK(result.collision_checks > 0);
  CHECK(result.nodes >= 2);
}

template <class Planner>
std::unique_ptr<Planner> make_planner(const Scene& scene) {
  auto planner = std::make_unique<Planner>();
  REQUIRE(planner->init(&test_robot(), &scene) == Status::Ok);
  return planner;
}

template <class Planner>
std::unique_ptr<PlanResult> run(Planner& planner, const PlanRequest& request) {
  auto result = std::make_unique<PlanResult>();
  const Status st = planner.plan(request, *result);
  CHECK(st == result->status);
  return result;
}

using Prm = PrmPlanner<>;
using Rrt = RrtConnectPlanner<>;

PlanRequest with_mode(PlanRequest r, EdgeMode mode) {
  r.params.mode = mode;
  return r;
}

}  // namespace

TEST_CASE("the synthetic scenes are what the tests assume") {
  MESSAGE(std::string(has_hand_geometry() ? "sah_arm3 with its hand hulls" : "sah_arm3 without hand hulls (no geometry file)"));
  const auto gap = make_scene(SceneKind::Gap);
  const auto impossible = make_scene(SceneKind::Impossible);
  auto checker = std::make_unique<ConfigChecker>();
  REQUIRE(checker->init(&test_robot(), impossible.get()) == Status::Ok);
  const PlanRequest r = request_for(SceneKind::Impossible);
  const PlanningSpace space(&test_robot());
  DofVector xs, xg;
  REQUIRE(space.from_joints(r.start, xs) == Status::Ok);
  REQUIRE(space.from_joints(r.goal, xg) == Status::Ok);
  CHECK(checker->valid(xs));
  CHECK(checker->valid(xg));
  // With the shoulder centred, no arm posture fits the slot (a 41 x 41 grid
  // over forearm and palm, the hand at the start's posture), though most are
  // free without the walls.
  const auto nothing = make_scene(SceneKind::Free);
  auto open = std::make_unique<ConfigChecker>();
  REQUIRE(open->init(&test_robot(), nothing.get()) == Status::Ok);
  int free_without_walls = 0;
  int free_centred = 0;
  for (int i = 0; i <= 40; ++i) {
    for (int k = 0; k <= 40; ++k) {
      const DofVector x = planning(0.5, i / 40.0, k / 40.0, kStartHand);
      free_without_walls += open->valid(x) ? 1 : 0;
      free_centred += checker->valid(x) ? 1 : 0;
    }
  }
  CHECK(free_without_walls > 41 * 41 / 2);
  CHECK(free_centred == 0);
  // The gap scene blocks the straight line but not the folded arm.
  REQUIRE(checker->init(&test_robot(), gap.get()) == Status::Ok);
  CHECK(checker->valid(xs));
  CHECK(checker->valid(xg));
  // ... by far more than a sampled local planner could miss: the dense
  // re-check of the paths would catch a path through the wall.
  const DenseCheck straight = dense_check(*checker, xs, xg);
  CHECK(straight.invalid > 0);
  CHECK(straight.longest_invalid > 5.0 * local_spacing((xg - xs).norm(), kDefaultLocalResolution));
  CHECK(checker->valid(planning(0.5, 0.0, 1.0, kStartHand)));
}

TEST_CASE("free scene: every planner solves and its path is densely valid") {
  const auto scene = make_scene(SceneKind::Free);
  const PlanRequest request = request_for(SceneKind::Free);
  auto prm = make_planner<Prm>(*scene);
  auto rrt = make_planner<Rrt>(*scene);
  SUBCASE("PRM, paper mode") {
    const auto result = run(*prm, with_mode(request, EdgeMode::Paper));
    check_solution(*scene, request, *result);
    CHECK(result->path.size() == 2);  // the straight line is free: start and goal connect at once
  }
  SUBCASE("PRM, lazy mode") {
    const auto result = run(*prm, with_mode(request, EdgeMode::Lazy));
    check_solution(*scene, request, *result);
    CHECK(result->path.size() == 2);
  }
  SUBCASE("RRT-Connect") {
    const auto result = run(*rrt, request);
    check_solution(*scene, request, *result);
    CHECK(result->edges == result->nodes - 2);
    CHECK(result->per_dim[0].samples > 0);
  }
}

TEST_CASE("gap scene: every planner finds a detour, densely valid (seeded sweep)") {
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  auto rrt = make_planner<Rrt>(*scene);
  const int runs = test::sweep_count(3);
  const std::uint64_t first_seed = test::sweep_seed(1);
  for (int i = 0; i < runs; ++i) {
    const PlanRequest request = request_for(SceneKind::Gap, first_seed + static_cast<std::uint64_t>(i));
    INFO("seed " << request.params.seed);
    const auto lazy = run(*prm, with_mode(request, EdgeMode::Lazy));
    check_solution(*scene, request, *lazy);
    CHECK(lazy->path.size() > 2);
    const auto connect = run(*rrt, request);
    check_solution(*scene, request, *connect);
    CHECK(connect->path.size() > 2);
  }
}

TEST_CASE("PRM: lazy and paper mode build the same roadmap nodes and find equally long paths") {
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  PlanRequest request = request_for(SceneKind::Gap, test::sweep_seed(1));
  request.params.smoothing = false;
  request.params.k_neighbors = 5;  // keeps paper mode's edge checks affordable
  const auto paper = run(*prm, with_mode(request, EdgeMode::Paper));
  check_solution(*scene, request, *paper);
  const auto lazy = run(*prm, with_mode(request, EdgeMode::Lazy));
  check_solution(*scene, request, *lazy);
  // The same samples; at each search both see the same free edges (lazy
  // mode assumes the unchecked ones free and verifies its candidate).
  CHECK(lazy->path.size() > 2);
  CHECK(lazy->nodes == paper->nodes);
  CHECK(lazy->path_length == doctest::Approx(paper->path_length).epsilon(1e-12));
  CHECK(lazy->edges >= paper->edges);
  CHECK(lazy->collision_checks < paper->collision_checks);
}

// Both solved, with the same nodes and the same path bit for bit.
static bool same_plan(const PlanResult& a, const PlanResult& b) {
  bool equal = a.solved && b.solved && a.nodes == b.nodes && a.path.size() == b.path.size();
  for (std::size_t k = 0; equal && k < a.path.size(); ++k) equal = (a.path[k].array() == b.path[k].array()).all();
  return equal;
}

TEST_CASE("PRM: the lazy edge order changes the checks, not the plans (seeded sweep)") {
  // docs/PLANNER.md, "Lazy edge order": each search ends at the shortest valid
  // path of the roadmap whichever order checks the candidates' edges.
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  const int runs = test::sweep_count(10);
  const std::uint64_t first_seed = test::sweep_seed(1);
  int same = 0;
  std::int64_t checks_ctf = 0, checks_ebe = 0;
  for (int i = 0; i < runs; ++i) {
    PlanRequest request = with_mode(request_for(SceneKind::Gap, first_seed + static_cast<std::uint64_t>(i)), EdgeMode::Lazy);
    REQUIRE(request.params.lazy_order == LazyOrder::CoarseToFine);
    const auto ctf = run(*prm, request);
    check_solution(*scene, request, *ctf);
    request.params.lazy_order = LazyOrder::EdgeByEdge;
    const auto ebe = run(*prm, request);
    same += same_plan(*ctf, *ebe) ? 1 : 0;
    checks_ctf += ctf->collision_checks;
    checks_ebe += ebe->collision_checks;
  }
  MESSAGE("gap scene PRM: " << same << "/" << runs << " plans equal; checks " << checks_ctf << " coarse to fine, "
                            << checks_ebe << " edge by edge");
  CHECK(same == runs);
  CHECK(checks_ctf <= checks_ebe);
}

TEST_CASE("PRM: samples drawn a batch at a time give the plans of one at a time (seeded sweep)") {
  // docs/PLANNER.md: under the batched check the PRM draws and checks a batch
  // of samples at once (SampleBatch) and sets the generator back after the
  // last one it used; the reference check draws one at a time.
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  const int runs = test::sweep_count(10);
  const std::uint64_t first_seed = test::sweep_seed(1);
  int same = 0;
  std::int64_t checks_batched = 0, checks_single = 0, rejected = 0;
  for (int i = 0; i < runs; ++i) {
    PlanRequest request = with_mode(request_for(SceneKind::Gap, first_seed + static_cast<std::uint64_t>(i)), EdgeMode::Lazy);
    REQUIRE(request.params.checker == CheckerKind::Batched);
    const auto batched = run(*prm, request);
    check_solution(*scene, request, *batched);
    request.params.checker = CheckerKind::Reference;
    const auto single = run(*prm, request);
    const DimensionReport& a = batched->per_dim[0];
    const DimensionReport& b = single->per_dim[0];
    const bool equal = same_plan(*batched, *single) && batched->edges == single->edges && a.samples == b.samples &&
                       a.rejected == b.rejected;
    same += equal ? 1 : 0;
    for (const auto r : a.rejected) rejected += r;
    checks_batched += batched->collision_checks;
    checks_single += single->collision_checks;
  }
  MESSAGE("gap scene PRM: " << same << "/" << runs << " plans equal; checks " << checks_batched << " batched, "
                            << checks_single << " one at a time; " << rejected << " samples rejected");
  CHECK(same == runs);
  CHECK(rejected > 0);
  CHECK(checks_batched >= checks_single);
}

TEST_CASE("impossible scene: NoPath at a node cap or the sample limit, BudgetExhausted at a check budget") {
  const auto scene = make_scene(SceneKind::Impossible);
  auto prm = make_planner<Prm>(*scene);
  auto rrt = make_planner<Rrt>(*scene);
  const int dims = test_robot().arm_dofs + test_robot().pmd.dims;
  SUBCASE("run-time node cap") {
    PlanRequest request = request_for(SceneKind::Impossible);
    request.params.max_nodes = 40;
    request.params.max_trials = 10000;  // about 1 sample in 100 is free here: the sample limit must not end it first
    request.params.k_neighbors = 4;     // keeps paper mode's edge checks affordable
    for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
      const auto r = run(*prm, with_mode(request, mode));
      CHECK(r->status == Status::NoPath);
      CHECK_FALSE(r->solved);
      CHECK(r->path.size() == 0);
      CHECK(r->nodes == 40);
      CHECK(r->per_dim[0].nodes_added == 38);
      CHECK(r->per_dim[0].samples > r->per_dim[0].nodes_added);  // the walls reject samples
      CHECK(r->per_dim[0].rejected[static_cast<std::size_t>(Rejection::Scene)] > 0);
      CHECK(r->per_dim[0].top_scene_count > 0);
      CHECK_FALSE(r->per_dim[0].start_goal_connected);
    }
    const auto c = run(*rrt, request);
    CHECK(c->status == Status::NoPath);
    CHECK_FALSE(c->solved);
    CHECK(c->nodes == 40);
  }
  SUBCASE("sample limit: max_trials samples per node of the cap") {
    PlanRequest request = request_for(SceneKind::Impossible);
    request.params.max_nodes = 60;
    request.params.max_trials = 3;
    for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
      const auto r = run(*prm, with_mode(request, mode));
      CHECK(r->status == Status::NoPath);
      CHECK(r->per_dim[0].samples == 3 * 60);
      CHECK(r->nodes < 60);
    }
    const auto c = run(*rrt, request);
    CHECK(c->status == Status::NoPath);
    CHECK(c->nodes < 60);
  }
  SUBCASE("check budget: stops within one segment of it") {
    PlanRequest request = request_for(SceneKind::Impossible);
    request.params.max_checks = 3000;
    // A segment costs at most 2^depth - 1 interior checks (+ its end for RRT-Connect).
    const int longest_edge = (1 << bisection_depth(std::sqrt(static_cast<double>(dims)), request.params.edge_resolution)) - 1;
    const int extension = 1 << bisection_depth(request.params.rrt_step, request.params.edge_resolution);
    for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
      const auto r = run(*prm, with_mode(request, mode));
      CHECK(r->status == Status::BudgetExhausted);
      CHECK_FALSE(r->solved);
      CHECK(r->collision_checks >= 3000);
      CHECK(r->collision_checks <= 3000 + longest_edge);
    }
    const auto c = run(*rrt, request);
    CHECK(c->status == Status::BudgetExhausted);
    CHECK(c->collision_checks >= 3000);
    CHECK(c->collision_checks <= 3000 + extension);
  }
}

TEST_CASE("the compiled capacity: a full buffer before any path is CapacityExhausted") {
  const auto scene = make_scene(SceneKind::Impossible);
  PlanRequest request = request_for(SceneKind::Impossible);
  request.params.max_trials = 10000;  // not the sample limit
  SUBCASE("PRM node buffer") {
    auto prm = make_planner<PrmPlanner<32, 1024>>(*scene);
    const auto r = run(*prm, request);
    CHECK(r->status == Status::CapacityExhausted);
    CHECK(r->nodes == 32);
    CHECK_FALSE(r->solved);
    // A run-time cap above the capacity is refused.
    PlanRequest over = request;
    over.params.max_nodes = 33;
    CHECK(run(*prm, over)->status == Status::InvalidArgument);
    // The capacity itself as the cap is the buffer: still CapacityExhausted.
    over.params.max_nodes = 32;
    CHECK(run(*prm, over)->status == Status::CapacityExhausted);
  }
  SUBCASE("PRM edge buffer") {
    auto prm = make_planner<PrmPlanner<256, 40>>(*scene);
    const auto r = run(*prm, with_mode(request, EdgeMode::Lazy));
    CHECK(r->status == Status::CapacityExhausted);
    CHECK(r->edges == 40);
    CHECK(r->nodes < 256);
  }
  SUBCASE("RRT-Connect node pool") {
    auto rrt = make_planner<RrtConnectPlanner<24>>(*scene);
    const auto r = run(*rrt, request);
    CHECK(r->status == Status::CapacityExhausted);
    CHECK(r->nodes == 24);
    CHECK(rrt->tree_size(0) + rrt->tree_size(1) == 24);
    CHECK(rrt->tree_size(0) >= 1);
    CHECK(rrt->tree_size(1) >= 1);
  }
  SUBCASE("RRT-Connect path longer than kPathCapacity") {
    const auto free_scene = make_scene(SceneKind::Free);
    auto rrt = make_planner<Rrt>(*free_scene);
    PlanRequest tiny_steps = request_for(SceneKind::Free);
    tiny_steps.params.rrt_step = 0.002;
    const PlanningSpace space(&test_robot());
    DofVector xs, xg;
    REQUIRE(space.from_joints(tiny_steps.start, xs) == Status::Ok);
    REQUIRE(space.from_joints(tiny_steps.goal, xg) == Status::Ok);
    REQUIRE((xg - xs).norm() / tiny_steps.params.rrt_step > kPathCapacity);  // no shorter chain exists
    const auto r = run(*rrt, tiny_steps);
    CHECK(r->status == Status::CapacityExhausted);
    CHECK_FALSE(r->solved);
    CHECK(r->path.size() == 0);
  }
}

TEST_CASE("the RRT-Connect trees: rooted at start and goal, every edge at most one step and checked") {
  const auto scene = make_scene(SceneKind::Gap);
  auto rrt = make_planner<Rrt>(*scene);
  const PlanRequest request = request_for(SceneKind::Gap, test::sweep_seed(3));
  const auto r = run(*rrt, request);
  check_solution(*scene, request, *r);
  const PlanningSpace space(&test_robot());
  DofVector xs, xg;
  REQUIRE(space.from_joints(request.start, xs) == Status::Ok);
  REQUIRE(space.from_joints(request.goal, xg) == Status::Ok);
  CHECK(same_bits(rrt->tree_node(0, 0), xs));
  CHECK(same_bits(rrt->tree_node(1, 0), xg));
  auto checker = std::make_unique<ConfigChecker>();
  REQUIRE(checker->init(&test_robot(), scene.get()) == Status::Ok);
  int edges = 0;
  for (int t = 0; t < 2; ++t) {
    CHECK(rrt->tree_parent(t, 0) == -1);
    for (int i = 1; i < rrt->tree_size(t); ++i) {
      const int parent = rrt->tree_parent(t, i);
      REQUIRE(parent >= 0);
      REQUIRE(parent < i);
      const DofVector& a = rrt->tree_node(t, parent);
      const DofVector& b = rrt->tree_node(t, i);
      CHECK((b - a).norm() <= request.params.rrt_step * (1.0 + 1e-12));
      CHECK(checker->valid(b));
      CHECK(dense_check(*checker, a, b).longest_invalid < local_spacing((b - a).norm(), request.params.edge_resolution));
      ++edges;
    }
  }
  CHECK(edges == r->edges);
}

TEST_CASE("query errors: start or goal in collision, out of range, bad parameters") {
  const auto scene = make_scene(SceneKind::Gap);
  // A block around the start's last link.
  auto blocked = std::make_unique<Scene>(*scene);
  add_box(*blocked, Vec3(0.15, -0.09, 0.35), Vec3(0.08, 0.08, 0.08));
  auto prm = make_planner<Prm>(*blocked);
  auto rrt = make_planner<Rrt>(*blocked);
  const PlanRequest request = request_for(SceneKind::Gap);
  CHECK(run(*prm, request)->status == Status::StartInCollision);
  CHECK(run(*rrt, request)->status == Status::StartInCollision);
  PlanRequest reversed = request;
  reversed.start = request.goal;
  reversed.goal = request.start;
  CHECK(run(*prm, reversed)->status == Status::GoalInCollision);
  CHECK(run(*rrt, reversed)->status == Status::GoalInCollision);

  PlanRequest out_of_range = request;
  out_of_range.start[0] = test_robot().dofs[0].upper + 0.1;
  CHECK(run(*prm, out_of_range)->status == Status::OutOfRange);
  CHECK(run(*rrt, out_of_range)->status == Status::OutOfRange);

  PlanRequest bad = request;
  bad.params.k_neighbors = 0;
  CHECK(run(*prm, bad)->status == Status::InvalidArgument);
  bad = request;
  bad.params.prm_batch = 0;
  CHECK(run(*prm, bad)->status == Status::InvalidArgument);
  bad = request;
  bad.params.rrt_step = 0.0;
  CHECK(run(*rrt, bad)->status == Status::InvalidArgument);
  bad = request;
  bad.params.edge_resolution = -1.0;
  CHECK(run(*prm, bad)->status == Status::InvalidArgument);
  CHECK(run(*rrt, bad)->status == Status::InvalidArgument);
  bad = request;
  bad.params.max_nodes = 1;
  CHECK(run(*prm, bad)->status == Status::InvalidArgument);
  CHECK(run(*rrt, bad)->status == Status::InvalidArgument);
}

TEST_CASE("a cancelled query stops with Cancelled") {
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  auto rrt = make_planner<Rrt>(*scene);
  std::atomic<bool> cancel{true};
  PlanRequest request = request_for(SceneKind::Gap);
  request.cancel = &cancel;
  for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
    const auto r = run(*prm, with_mode(request, mode));
    CHECK(r->status == Status::Cancelled);
    CHECK(r->collision_checks <= 2);  // start and goal only
  }
  const auto c = run(*rrt, request);
  CHECK(c->status == Status::Cancelled);
  CHECK(c->collision_checks <= 2);
}

TEST_CASE("the same seed gives the same path bit for bit, another seed another path") {
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  auto rrt = make_planner<Rrt>(*scene);
  auto same = [](const PlanResult& a, const PlanResult& b) {
    if (a.path.size() != b.path.size() || a.nodes != b.nodes || a.edges != b.edges ||
        a.collision_checks != b.collision_checks) {
      return false;
    }
    for (std::size_t i = 0; i < a.path.size(); ++i) {
      if (!same_bits(a.path[i], b.path[i])) return false;
    }
    return true;
  };
  const std::uint64_t seed = test::sweep_seed(5);
  for (int which = 0; which < 2; ++which) {
    INFO((which == 0 ? "PRM" : "RRT-Connect"));
    auto plan = [&](std::uint64_t s) { return which == 0 ? run(*prm, request_for(SceneKind::Gap, s)) : run(*rrt, request_for(SceneKind::Gap, s)); };
    const auto a = plan(seed);
    const auto b = plan(seed);
    const auto c = plan(seed + 1);
    REQUIRE(a->solved);
    REQUIRE(c->solved);
    CHECK(same(*a, *b));
    CHECK_FALSE(same(*a, *c));
  }
}

TEST_CASE("plan() allocates nothing") {
  REQUIRE(test::allocation_counting_available());
  const auto scene = make_scene(SceneKind::Gap);
  auto prm = make_planner<Prm>(*scene);
  auto rrt = make_planner<Rrt>(*scene);
  const auto impossible = make_scene(SceneKind::Impossible);
  auto small = make_planner<PrmPlanner<32, 1024>>(*impossible);
  const auto free_scene = make_scene(SceneKind::Free);
  auto prm_free = make_planner<Prm>(*free_scene);
  auto result = std::make_unique<PlanResult>();
  const PlanRequest request = request_for(SceneKind::Gap);
  const PlanRequest paper = with_mode(request_for(SceneKind::Free), EdgeMode::Paper);
  PlanRequest hopeless = request_for(SceneKind::Impossible);
  hopeless.params.max_trials = 10000;
  std::array<Status, 4> status{};
  long count = -1;
  {
    test::CountAllocations allocations;  // no doctest assertion in here: they may allocate
    status[0] = prm->plan(request, *result);
    status[1] = prm_free->plan(paper, *result);
    status[2] = rrt->plan(request, *result);
    status[3] = small->plan(hopeless, *result);
    count = allocations.count();
  }
  CHECK(count == 0);
  CHECK(status[0] == Status::Ok);
  CHECK(status[1] == Status::Ok);
  CHECK(status[2] == Status::Ok);
  CHECK(status[3] == Status::CapacityExhausted);
}

TEST_CASE("RejectionStats keeps the most frequent pair a scan of its counts finds (seeded sweep)") {
  // note() keeps the top pair up to date; a scan for the largest count, the
  // lowest index among equals, is the reference.
  Rng rng(test::sweep_seed(1) + 91);
  auto stats = std::make_unique<RejectionStats>();
  int cases = 0, ties = 0;
  // The sweep's count of cases, and more (at most 2,000) until a tie has come up.
  const int wanted = test::sweep_count(200);
  for (int c = 0; c < 2000 && (c < wanted || ties == 0); ++c) {
    stats->clear();
    // Few distinct pairs, so that counts tie often.
    const int shapes = 1 + static_cast<int>(rng.below(6));
    const int notes = static_cast<int>(rng.below(60));
    for (int n = 0; n < notes; ++n) {
      const bool scene = rng.uniform() < 0.5;
      const int a = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes)));
      const int b = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes)));
      stats->note(scene ? Rejection::Scene : Rejection::HandSelf, Contact{scene ? ContactKind::Scene : ContactKind::Self, a, b});
    }
    for (const ContactKind kind : {ContactKind::Scene, ContactKind::Self}) {
      const bool scene = kind == ContactKind::Scene;
      const std::int32_t* counts = scene ? stats->scene_pairs.data() : stats->self_pairs.data();
      const std::size_t size = scene ? stats->scene_pairs.size() : stats->self_pairs.size();
      const int stride = scene ? kMaxObstacles : kMaxRobotShapes;
      std::int32_t best = 0;
      std::size_t at = 0;
      int equal = 0;
      for (std::size_t i = 0; i < size; ++i) {
        if (counts[i] > best) {
          best = counts[i];
          at = i;
          equal = 1;
        } else if (counts[i] == best && best > 0) {
          ++equal;
        }
      }
      std::int32_t count = -1;
      const Contact top = stats->most_frequent(kind, &count);
      CHECK(count == best);
      if (best > 0) {
        CHECK(top.kind == kind);
        CHECK(top.a == static_cast<int>(at) / stride);
        CHECK(top.b == static_cast<int>(at) % stride);
        ties += equal > 1 ? 1 : 0;
      } else {
        CHECK(top.a == -1);
      }
      ++cases;
    }
  }
  MESSAGE(cases << " summaries, " << ties << " with a tie for the top");
  CHECK(ties > 0);
}
