// pmd-connect (planner/pmd_connect.hpp) on the paper's scenes and a detour
// scene, and its contract: the j <= 2 fact on the paper's scenes, every path
// densely valid with its hand in the subspace of the stage that connected,
// determinism, step() equal to plan() within its budget, limits, bad input,
// no heap. The counts of the seeded sweeps come from the command line
// (--sweep-count, --sweep-seed).
#include <doctest/doctest.h>

#include <limits>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

#include "alloc_counter.hpp"
#include "handplan/planner/pmd_connect.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"
#include "validate_path.hpp"

using namespace handplan;

namespace {

std::string scenario_path(const std::string& name) { return test::source_dir() + "/config/scenarios/" + name + ".json"; }

PlanRequest request_for(const io::ScenarioFile& s, std::uint64_t seed) {
  PlanRequest r;
  r.start = s.start.q;
  r.goal = s.goal.q;
  r.params = s.params;
  r.params.seed = seed;
  return r;
}

// The independent dense check (validate_path at the robot's resolution), and
// the path's ends exactly at start and goal.
void expect_valid_path(const io::ScenarioFile& s, const PlanningSpace& space, const PlanResult& r) {
  REQUIRE(r.path.size() >= 2);
  std::vector<DofVector> path;
  for (const DofVector& x : r.path) {
    DofVector q;
    space.to_joints(x, q);
    path.push_back(q);
  }
  CHECK((path.front() - s.start.q).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((path.back() - s.goal.q).cwiseAbs().maxCoeff() < 1e-9);
  const io::PathCheck check = io::validate_path(*s.robot, *s.scene, path, io::default_validate_resolution(s.robot_info));
  INFO("segment " << check.bad_segment << " t " << check.bad_t << ": " << check.reason);
  CHECK(check.valid);
}

// Does the hand of planning configuration x lie in SC^j (HAND MOTION's
// parallelotope, within rounding)?
bool hand_in_subspace(const HandMotion& hm, int arm_dofs, const DofVector& x, int j) {
  PmdVector s;
  double residual = 0.0;
  if (hand_motion_locate(hm, j, x.segment(arm_dofs, hm.dims), s, &residual) != Status::Ok) return false;
  constexpr double kTol = 1e-9;
  for (int i = 0; i < j; ++i) {
    if (s[i] < -kTol || s[i] > 1.0 + kTol) return false;
  }
  return residual <= kTol;
}

bool same_path(const PlanResult& a, const PlanResult& b) {
  if (a.path.size() != b.path.size()) return false;
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    if (!(a.path[i].array() == b.path[i].array()).all()) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("pmd-connect: the paper's scenes at j <= 2, every path valid and its hand in SC^j (seeded sweep)") {
  // The target: j <= 2 in at least 95% of the seeds; every seed solved.
  const int runs = test::sweep_count(100);
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  for (const char* name : {"iros09-scenario1", "iros09-scenario2"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
    int solved = 0, low = 0, in_subspace = 0;
    for (int seed = 1; seed <= runs; ++seed) {
      planner->plan(request_for(s, static_cast<std::uint64_t>(seed) + test::sweep_seed(0)), *result);
      if (!result->solved) continue;
      ++solved;
      low += result->dimension <= 2 ? 1 : 0;
      expect_valid_path(s, planner->checker().space(), *result);
      // Smoothing's shortcuts are straight segments between points of SC^j:
      // every waypoint's hand stays in the subspace of the stage that connected.
      bool all = true;
      for (const DofVector& x : result->path) {
        all = all && hand_in_subspace(planner->hand_motion(), s.robot->arm_dofs, x, result->dimension);
      }
      in_subspace += all ? 1 : 0;
    }
    MESSAGE(std::string(name) << ": " << solved << "/" << runs << " solved, " << low << " at j <= 2");
    CHECK(solved == runs);
    CHECK(low >= static_cast<int>(std::ceil(0.95 * runs)));
    CHECK(in_subspace == solved);
  }
}

TEST_CASE("pmd-connect: tree nodes lie in the subspace of their stage, stages never fall along a tree") {
  // narrow-slot with the smallest stall budget climbs to higher stages; every
  // node added at stage j < H has its hand in SC^j, and a node's stage is at
  // least its parent's (SC^j ⊂ SC^(j+1): the trees carry over).
  const io::ScenarioFile s = io::load_scenario(scenario_path("narrow-slot"));
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
  PlanRequest req = request_for(s, 2);
  req.params.connect_stall = 1;
  planner->plan(req, *result);
  REQUIRE(result->solved);
  const int h = s.robot->pmd.dims;
  int highest = 0, checked = 0;
  for (int tree = 0; tree < 2; ++tree) {
    for (int i = 0; i < planner->tree_size(tree); ++i) {
      const int stage = planner->tree_stage(tree, i);
      highest = std::max(highest, stage);
      const int parent = planner->tree_parent(tree, i);
      if (parent >= 0) CHECK(stage >= planner->tree_stage(tree, parent));
      if (stage >= 1 && stage < h) {
        CHECK(hand_in_subspace(planner->hand_motion(), s.robot->arm_dofs, planner->tree_node(tree, i), stage));
        ++checked;
      }
    }
  }
  MESSAGE("narrow-slot, connect_stall 1: up to stage " << highest << ", " << checked << " nodes checked");
  CHECK(highest >= 2);
  CHECK(result->dimension == result->dims_tried);
  expect_valid_path(s, planner->checker().space(), *result);
}

namespace {

// Plans of the batched check against the reference check, which checks an
// extension's new configuration on its own before its segment, one
// configuration at a time: equal paths, trees, samples and rejections.
bool same_plan(const PlanResult& a, const PlanResult& b) {
  if (!same_path(a, b) || a.status != b.status || a.nodes != b.nodes || a.edges != b.edges ||
      a.dimension != b.dimension || a.dims_tried != b.dims_tried) {
    return false;
  }
  for (int j = 0; j < a.dims_tried; ++j) {
    const DimensionReport& x = a.per_dim[static_cast<std::size_t>(j)];
    const DimensionReport& y = b.per_dim[static_cast<std::size_t>(j)];
    if (x.samples != y.samples || x.rejected != y.rejected || x.nodes_added != y.nodes_added ||
        x.top_scene_count != y.top_scene_count || x.top_self_count != y.top_self_count ||
        x.top_scene_pair.a != y.top_scene_pair.a || x.top_scene_pair.b != y.top_scene_pair.b) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("pmd-connect and rrtc: a new configuration checked in its segment's first batch gives the plans of checking it alone") {
  // docs/PLANNER.md: an extension's new configuration goes first in its
  // segment's first batch (LeadCheck, BatchMode::LeadLane) under the batched
  // check; the reference check decides it on its own first.
  const int runs = test::sweep_count(8);
  auto connect = std::make_unique<PmdConnectPlanner<>>();
  auto rrtc = std::make_unique<RrtConnectPlanner<>>();
  auto batched = std::make_unique<PlanResult>();
  auto single = std::make_unique<PlanResult>();
  for (const char* name : {"iros09-scenario1", "clutter-8-seed1"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    REQUIRE(connect->init(s.robot.get(), s.scene.get()) == Status::Ok);
    REQUIRE(rrtc->init(s.robot.get(), s.scene.get()) == Status::Ok);
    int same_connect = 0, same_rrtc = 0, same_failures = 0;
    std::int64_t rejected = 0, checks_batched = 0, checks_single = 0;
    for (int i = 0; i < runs; ++i) {
      PlanRequest req = request_for(s, test::sweep_seed(1) + static_cast<std::uint64_t>(i));
      REQUIRE(req.params.checker == CheckerKind::Batched);
      PlanRequest ref = req;
      ref.params.checker = CheckerKind::Reference;
      connect->plan(req, *batched);
      std::array<std::array<std::int64_t, kFailureCauses>, kMaxPmdDims> failures{};
      for (int j = 1; j <= batched->dims_tried; ++j) {
        for (int c = 0; c < kFailureCauses; ++c) failures[static_cast<std::size_t>(j - 1)][static_cast<std::size_t>(c)] = connect->failures(j, static_cast<FailureCause>(c));
      }
      checks_batched += batched->collision_checks;
      connect->plan(ref, *single);
      checks_single += single->collision_checks;
      same_connect += same_plan(*batched, *single) ? 1 : 0;
      bool failures_equal = true;
      for (int j = 1; j <= single->dims_tried; ++j) {
        for (int c = 0; c < kFailureCauses; ++c) {
          failures_equal = failures_equal && failures[static_cast<std::size_t>(j - 1)][static_cast<std::size_t>(c)] ==
                                                 connect->failures(j, static_cast<FailureCause>(c));
        }
      }
      same_failures += failures_equal ? 1 : 0;
      for (const auto r : single->per_dim[0].rejected) rejected += r;
      rrtc->plan(req, *batched);
      rrtc->plan(ref, *single);
      same_rrtc += same_plan(*batched, *single) ? 1 : 0;
      for (const auto r : single->per_dim[0].rejected) rejected += r;
    }
    MESSAGE(std::string(name) << ": pmd-connect " << same_connect << "/" << runs << " plans equal (failure causes " << same_failures
                 << "/" << runs << "), rrtc " << same_rrtc << "/" << runs << "; pmd-connect checks " << checks_batched
                 << " batched, " << checks_single << " one at a time; " << rejected << " new configurations rejected");
    CHECK(same_connect == runs);
    CHECK(same_failures == runs);
    CHECK(same_rrtc == runs);
    CHECK(rejected > 0);
  }
}

TEST_CASE("pmd-connect: a stage ends only after its stall budget") {
  // With a budget no run reaches, every node is of stage 1; the rule counts
  // only iterations stalled by the hand, so the stall counts of stage 1 stay
  // below the budget that raised nothing.
  const io::ScenarioFile s = io::load_scenario(scenario_path("narrow-slot"));
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
  PlanRequest req = request_for(s, 3);
  req.params.connect_stall = 1000000;
  planner->plan(req, *result);
  CHECK(result->dims_tried == 1);
  for (int tree = 0; tree < 2; ++tree) {
    for (int i = 1; i < planner->tree_size(tree); ++i) CHECK(planner->tree_stage(tree, i) == 1);
  }
  CHECK(planner->stage_iterations(1) > 0);
  CHECK(planner->longest_stall(1) <= planner->stage_iterations(1));
}

TEST_CASE("pmd-connect: the same seed gives the same path, step() equals plan() and keeps to its budget") {
  for (const char* name : {"iros09-scenario2", "narrow-slot"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    auto a = std::make_unique<PmdConnectPlanner<>>();
    auto b = std::make_unique<PmdConnectPlanner<>>();
    REQUIRE(a->init(s.robot.get(), s.scene.get()) == Status::Ok);
    REQUIRE(b->init(s.robot.get(), s.scene.get()) == Status::Ok);
    auto ra = std::make_unique<PlanResult>();
    auto ra2 = std::make_unique<PlanResult>();
    auto rb = std::make_unique<PlanResult>();
    const PlanRequest req = request_for(s, 42);
    REQUIRE(a->plan(req, *ra) == Status::Ok);
    REQUIRE(a->plan(req, *ra2) == Status::Ok);
    CHECK(same_path(*ra, *ra2));
    constexpr std::int64_t kBudget = 25;
    Status st = b->begin(req, *rb);
    int steps = 0;
    std::int64_t most = 0;
    while (st == Status::InProgress) {
      const std::int64_t before = b->checker().checks();
      st = b->step(*rb, kBudget);
      most = std::max(most, b->checker().checks() - before);
      ++steps;
    }
    REQUIRE(st == Status::Ok);
    CHECK(steps > 5);
    // Segment checks pause at the step's allowance: a step overruns it by less
    // than one batch of the batched checker (validity.hpp, batch_lanes_of).
    CHECK(most < kBudget + kBatchLanes);
    CHECK(same_path(*ra, *rb));
    CHECK(ra->collision_checks == rb->collision_checks);
    CHECK(ra->nodes == rb->nodes);
    CHECK(ra->dimension == rb->dimension);
    PlanRequest other = req;
    other.params.seed = 43;
    REQUIRE(a->plan(other, *ra2) == Status::Ok);
    CHECK_FALSE(same_path(*ra, *ra2));
  }
}

TEST_CASE("pmd-connect: the straight segment first, a free one is the whole plan") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario1"));
  auto empty = std::make_unique<Scene>();
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(planner->init(s.robot.get(), empty.get()) == Status::Ok);
  REQUIRE(planner->plan(request_for(s, 1), *result) == Status::Ok);
  CHECK(result->path.size() == 2);
  CHECK(result->dimension == 1);
  CHECK(result->nodes == 2);
  // Start and goal (the front door), then the segment's interior at the edge resolution.
  const double length = (result->path[1] - result->path[0]).norm();
  CHECK(result->collision_checks == 2 + (std::int64_t{1} << bisection_depth(length, s.params.edge_resolution)) - 1);
}

TEST_CASE("pmd-connect: limits, cancellation and bad input get their statuses") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario2"));
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
  PlanRequest req = request_for(s, 1);
  SUBCASE("a check budget") {
    req.params.max_checks = 50;
    CHECK(planner->plan(req, *result) == Status::BudgetExhausted);
    CHECK(result->collision_checks >= 50);
    CHECK(result->collision_checks <= 50 + 16);  // at most one segment piece beyond it
  }
  SUBCASE("a run-time node cap is NoPath, the compiled capacity CapacityExhausted") {
    req.params.max_nodes = 4;
    CHECK(planner->plan(req, *result) == Status::NoPath);
    auto tiny = std::make_unique<PmdConnectPlanner<4>>();
    REQUIRE(tiny->init(s.robot.get(), s.scene.get()) == Status::Ok);
    req.params.max_nodes = 0;
    CHECK(tiny->plan(req, *result) == Status::CapacityExhausted);
  }
  SUBCASE("cancelled before and during the query") {
    std::atomic<bool> cancel{true};
    req.cancel = &cancel;
    CHECK(planner->plan(req, *result) == Status::Cancelled);
    cancel.store(false);
    REQUIRE(planner->begin(req, *result) == Status::InProgress);
    REQUIRE(planner->step(*result, 3) == Status::InProgress);
    cancel.store(true);
    CHECK(planner->step(*result, 3) == Status::Cancelled);
    CHECK_FALSE(result->solved);
    CHECK_FALSE(planner->in_progress());
  }
  SUBCASE("bad parameters") {
    for (int which = 0; which < 4; ++which) {
      PlanRequest bad = req;
      if (which == 0) bad.params.connect_stall = 0;
      if (which == 1) bad.params.rrt_step = 0.0;
      if (which == 2) bad.params.max_dimension = -1;
      if (which == 3) bad.params.edge_resolution = std::numeric_limits<double>::quiet_NaN();
      CAPTURE(which);
      CHECK(planner->plan(bad, *result) == Status::InvalidArgument);
    }
  }
  SUBCASE("start in collision, goal out of range") {
    PlanRequest bad = req;
    bad.start.head(s.robot->arm_dofs) << 0.0, 0.0, s.robot->dofs[2].lower;  // the hand on the table
    CHECK(planner->plan(bad, *result) == Status::StartInCollision);
    bad = req;
    bad.goal[s.robot->arm_dofs + 5] = s.robot->dofs[static_cast<std::size_t>(s.robot->arm_dofs + 5)].upper + 0.1;
    CHECK(planner->plan(bad, *result) == Status::OutOfRange);
  }
  CHECK_FALSE(result->solved);
}

TEST_CASE("pmd-connect and FIND PATH on a detour scene: the tube proven blocked, pmd-connect solves") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("detour/detour-01"));
  auto pmd = std::make_unique<PmdPlanner<>>();
  auto connect = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(pmd->init(s.robot.get(), s.scene.get()) == Status::Ok);
  REQUIRE(connect->init(s.robot.get(), s.scene.get()) == Status::Ok);
  // The proof runs before any sample: the two checks are the query's front door.
  CHECK(pmd->plan(request_for(s, 1), *result) == Status::ArmTubeBlocked);
  CHECK(result->collision_checks == 2);
  CHECK(result->blocked_layer > 0);
  CHECK(result->blocked_layer < result->k_max - 1);
  CHECK(result->blocked_contact.kind == ContactKind::Scene);
  CHECK(rigid_shape(*s.robot, result->blocked_contact.a));
  const int runs = std::max(3, test::sweep_count(100) / 10);
  for (int seed = 1; seed <= runs; ++seed) {
    CAPTURE(seed);
    REQUIRE(connect->plan(request_for(s, static_cast<std::uint64_t>(seed) + test::sweep_seed(0)), *result) == Status::Ok);
    expect_valid_path(s, connect->checker().space(), *result);
  }
}

TEST_CASE("pmd-connect allocates nothing (paper scenes and a detour scene)") {
  REQUIRE(test::allocation_counting_available());
  for (const char* name : {"iros09-scenario1", "iros09-scenario2", "detour/detour-01"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    auto planner = std::make_unique<PmdConnectPlanner<>>();
    REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
    auto result = std::make_unique<PlanResult>();
    const PlanRequest req = request_for(s, 5);
    test::CountAllocations counter;
    planner->plan(req, *result);
    Status st = planner->begin(req, *result);
    while (st == Status::InProgress) st = planner->step(*result, 10);
    CHECK(counter.count() == 0);
    CHECK(result->solved);
  }
}

TEST_CASE("the glove cube is not inside W^H: why the last stage samples the cube, as RRT-Connect does") {
  // docs/PLANNER.md: SC^H is the PMD box W^H; the valid hand postures fill
  // the glove cube [0,1]^H, much of which lies outside W^H, so the last stage
  // samples the cube and is probabilistically complete like rrtc.
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario1"));
  const PmdModel& pmd = s.robot->pmd;
  Rng rng(7);
  int outside = 0;
  constexpr int kSamples = 1000;
  for (int k = 0; k < kSamples; ++k) {
    PmdVector g(pmd.dims);
    for (int i = 0; i < pmd.dims; ++i) g[i] = rng.uniform();
    const PmdVector e = pmd.basis.transpose() * (g - pmd.mean);
    bool in_box = true;
    for (int i = 0; i < pmd.dims; ++i) in_box = in_box && std::fabs(e[i]) <= pmd.half_side[i];
    outside += in_box ? 0 : 1;
  }
  MESSAGE(outside << " of " << kSamples << " glove-cube samples lie outside W^H");
  CHECK(outside > kSamples / 2);
}

TEST_CASE("merge_collinear_waypoints drops the waypoints on their neighbours' segment, nothing else") {
  DefaultWaypointPath path;
  auto point = [](double x, double y) {
    DofVector q(3);
    q << x, y, 0.5;
    return q;
  };
  // a run along x (two interior points, one of them off by a rounding), a corner, a run back.
  for (const DofVector& q : {point(0, 0), point(0.1, 0), point(0.2, 1e-12), point(0.3, 0), point(0.3, 0.2),
                             point(0.3, 0.4), point(0.1, 0.4), point(0.2, 0.4)}) {
    path.push_back(q);
  }
  CHECK(merge_collinear_waypoints(path) == 3);
  REQUIRE(path.size() == 5);
  CHECK((path[0] - point(0, 0)).norm() == 0.0);
  CHECK((path[1] - point(0.3, 0)).norm() == 0.0);
  CHECK((path[2] - point(0.3, 0.4)).norm() == 0.0);
  CHECK((path[3] - point(0.1, 0.4)).norm() == 0.0);  // a reversal is no shortcut: kept
  CHECK((path[4] - point(0.2, 0.4)).norm() == 0.0);
  DefaultWaypointPath two;
  two.push_back(point(0, 0));
  two.push_back(point(1, 1));
  CHECK(merge_collinear_waypoints(two) == 0);
  CHECK(two.size() == 2);
}
