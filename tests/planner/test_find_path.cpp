// FIND PATH on the paper's two scenarios, and its contract: the j facts over
// many seeds in both edge modes, independent dense re-validation of every
// path, determinism, incremental planning, error statuses, capacity, no heap.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "alloc_counter.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/prm_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"
#include "validate_path.hpp"

using namespace handplan;

namespace {

std::string scenario_path(const char* name) { return test::source_dir() + "/config/scenarios/" + name + ".json"; }

// A planner of type P, initialized for the scenario's robot and scene.
template <class P>
std::unique_ptr<P> initialized(const io::ScenarioFile& s) {
  auto planner = std::make_unique<P>();
  REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
  return planner;
}

PlanRequest request_for(const io::ScenarioFile& s, std::uint64_t seed, EdgeMode mode) {
  PlanRequest r;
  r.start = s.start.q;
  r.goal = s.goal.q;
  r.params = s.params;
  r.params.seed = seed;
  r.params.mode = mode;
  return r;
}

// The path in joint values, for the independent validator.
std::vector<DofVector> joint_path(const PlanningSpace& space, const PlanResult& r) {
  std::vector<DofVector> out;
  for (const DofVector& x : r.path) {
    DofVector q;
    space.to_joints(x, q);
    out.push_back(q);
  }
  return out;
}

// The dense independent check: every DOF moves at most 0.002 (normalized)
// between samples, the real (unpadded) shapes. Why 0.002: a 0.002 step moves
// a fingertip at most ~2 mm (arm lever 0.87 m times 0.12 deg), below the
// 5 mm scene padding the planner checks with at its own 0.01 resolution.
void expect_valid_path(const io::ScenarioFile& s, const PlanningSpace& space, const PlanResult& r) {
  REQUIRE(r.path.size() >= 2);
  const auto path = joint_path(space, r);
  CHECK((path.front() - s.start.q).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((path.back() - s.goal.q).cwiseAbs().maxCoeff() < 1e-9);
  const io::PathCheck check = io::validate_path(*s.robot, *s.scene, path, io::kValidateResolution);
  INFO("segment " << check.bad_segment << " t " << check.bad_t << ": " << check.reason);
  CHECK(check.valid);
}

struct JStats {
  int runs = 0, solved = 0, at_j1 = 0, at_j2 = 0, failed_j1 = 0;
};

JStats sweep(const char* name, EdgeMode mode, int runs) {
  const io::ScenarioFile s = io::load_scenario(scenario_path(name));
  auto planner = initialized<PmdPlanner<>>(s);
  auto result = std::make_unique<PlanResult>();
  JStats st;
  for (int seed = 1; seed <= runs; ++seed) {
    planner->plan(request_for(s, static_cast<std::uint64_t>(seed) + test::sweep_seed(0), mode), *result);
    ++st.runs;
    if (!result->solved) continue;
    ++st.solved;
    st.at_j1 += result->dimension == 1 ? 1 : 0;
    st.at_j2 += result->dimension == 2 ? 1 : 0;
    // j = 1 was tried first and did not connect start and goal.
    st.failed_j1 += result->dimension > 1 && !result->per_dim[0].start_goal_connected ? 1 : 0;
    expect_valid_path(s, planner->checker().space(), *result);
  }
  return st;
}

}  // namespace

TEST_CASE("scenario 1 is solved at j = 1 (both edge modes, seeded sweep)") {
  const int runs = test::sweep_count(100);
  for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
    CAPTURE(static_cast<int>(mode));
    const JStats st = sweep("iros09-scenario1", mode, runs);
    MESSAGE("scenario 1, " << std::string(mode == EdgeMode::Lazy ? "lazy" : "paper") << ": " << st.at_j1 << "/" << st.runs
                           << " solved at j = 1");
    CHECK(st.at_j1 >= static_cast<int>(std::ceil(0.99 * runs)));
  }
}

TEST_CASE("scenario 2 fails at j = 1 and is solved at j = 2 (both edge modes, seeded sweep)") {
  const int runs = test::sweep_count(100);
  for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
    CAPTURE(static_cast<int>(mode));
    const JStats st = sweep("iros09-scenario2", mode, runs);
    MESSAGE("scenario 2, " << std::string(mode == EdgeMode::Lazy ? "lazy" : "paper") << ": " << st.at_j1 << " at j = 1, "
                           << st.at_j2 << "/" << st.runs << " at j = 2");
    CHECK(st.at_j1 == 0);
    CHECK(st.at_j2 >= static_cast<int>(std::ceil(0.99 * runs)));
  }
}

TEST_CASE("the layer trial budget (not the paper's, on at j = 1 by default) against the paper's T trials per hand of S") {
  // docs/PLANNER.md: once layer_trial_budget trials in a row have failed at a
  // layer, its remaining hands of S get no trials there; by default B = 100 at
  // j = 1 only (layer_trial_budget_dims = 1). A budget of 0 is the paper.
  const int runs = test::sweep_count(100);
  const io::ScenarioFile s1 = io::load_scenario(scenario_path("iros09-scenario1"));
  const io::ScenarioFile s2 = io::load_scenario(scenario_path("iros09-scenario2"));
  REQUIRE(s1.params.layer_trial_budget == 100);
  REQUIRE(s1.params.layer_trial_budget_dims == 1);
  REQUIRE(s2.params.layer_trial_budget == 100);
  REQUIRE(s2.params.layer_trial_budget_dims == 1);
  auto planner = std::make_unique<PmdPlanner<>>();
  auto paper = std::make_unique<PlanResult>();
  auto budget = std::make_unique<PlanResult>();
  auto budget_j1 = std::make_unique<PlanResult>();
  auto every_j = std::make_unique<PlanResult>();
  SUBCASE("a negative budget or budget dimension is an invalid argument") {
    REQUIRE(planner->init(s1.robot.get(), s1.scene.get()) == Status::Ok);
    PlanRequest req = request_for(s1, 1, EdgeMode::Lazy);
    req.params.layer_trial_budget = -1;
    CHECK(planner->plan(req, *budget) == Status::InvalidArgument);
    req.params.layer_trial_budget = 100;
    req.params.layer_trial_budget_dims = -1;
    CHECK(planner->plan(req, *budget) == Status::InvalidArgument);
  }
  SUBCASE("scenario 1: trials there succeed within the budget, so the plans are the paper's") {
    REQUIRE(planner->init(s1.robot.get(), s1.scene.get()) == Status::Ok);
    int same = 0;
    for (int seed = 1; seed <= runs; ++seed) {
      PlanRequest req = request_for(s1, static_cast<std::uint64_t>(seed) + test::sweep_seed(0), EdgeMode::Lazy);
      planner->plan(req, *budget);
      req.params.layer_trial_budget = 0;
      planner->plan(req, *paper);
      bool equal = budget->solved == paper->solved && budget->collision_checks == paper->collision_checks &&
                   budget->nodes == paper->nodes && budget->path.size() == paper->path.size();
      for (std::size_t i = 0; equal && i < budget->path.size(); ++i) {
        equal = (budget->path[i].array() == paper->path[i].array()).all();
      }
      same += equal ? 1 : 0;
    }
    MESSAGE("scenario 1: " << same << "/" << runs << " plans equal with and without the budget");
    CHECK(same == runs);
  }
  SUBCASE("scenario 2: fewer trials at the blocked layers of j = 1, the same j facts; j = 2 only with dims = 0") {
    REQUIRE(planner->init(s2.robot.get(), s2.scene.get()) == Status::Ok);
    int fewer = 0, budget_at_j2 = 0, budget_at_j1 = 0, same_j1 = 0, j2_differs = 0;
    for (int seed = 1; seed <= runs; ++seed) {
      PlanRequest req = request_for(s2, static_cast<std::uint64_t>(seed) + test::sweep_seed(0), EdgeMode::Lazy);
      planner->plan(req, *budget);
      req.params.layer_trial_budget = 0;
      planner->plan(req, *paper);
      fewer += budget->per_dim[0].samples < paper->per_dim[0].samples ? 1 : 0;
      budget_at_j1 += budget->solved && budget->dimension == 1 ? 1 : 0;
      budget_at_j2 += budget->solved && budget->dimension == 2 ? 1 : 0;
      // The dimension limit: a budget of 5 (small enough to stop trials at
      // j = 2 here, where 100 never does) up to j = 1 and at every j. j = 1
      // is budgeted in both, j = 2 only in the second.
      req.params.layer_trial_budget = 5;
      planner->plan(req, *budget_j1);
      req.params.layer_trial_budget_dims = 0;
      planner->plan(req, *every_j);
      same_j1 += budget_j1->per_dim[0].samples == every_j->per_dim[0].samples &&
                         budget_j1->per_dim[0].nodes_added == every_j->per_dim[0].nodes_added
                     ? 1
                     : 0;
      j2_differs += budget_j1->dims_tried >= 2 && budget_j1->per_dim[1].samples > every_j->per_dim[1].samples ? 1 : 0;
    }
    MESSAGE("scenario 2: j = 1 cheaper with the budget in " << fewer << "/" << runs << "; with the budget "
                                                           << budget_at_j2 << "/" << runs << " at j = 2; a budget of 5 at every j spares"
                                                           << " trials at j = 2 in " << j2_differs << "/" << runs);
    CHECK(fewer == runs);
    CHECK(budget_at_j1 == 0);
    CHECK(budget_at_j2 >= static_cast<int>(std::ceil(0.99 * runs)));
    CHECK(same_j1 == runs);
    CHECK(j2_differs == runs);
  }
}

TEST_CASE("the lazy edge order changes the checks, not the plans") {
  // docs/PLANNER.md, "Lazy edge order": a lazy search ends at the shortest
  // path of the roadmap whose edges are all valid, whichever order it checks
  // them in, so coarse to fine (the default) and edge by edge return the same
  // plan; coarse to fine finds the blocked edges of abandoned candidates with
  // fewer checks. Both also resumed over small steps.
  const int runs = test::sweep_count(20);
  auto planner = std::make_unique<PmdPlanner<>>();
  auto ctf = std::make_unique<PlanResult>();
  auto ebe = std::make_unique<PlanResult>();
  auto stepped = std::make_unique<PlanResult>();
  for (const char* name : {"iros09-scenario1", "tx90-scenario1"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    REQUIRE(s.params.lazy_order == LazyOrder::CoarseToFine);
    REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
    int same = 0, resumed_same = 0;
    std::int64_t checks_ctf = 0, checks_ebe = 0;
    for (int seed = 1; seed <= runs; ++seed) {
      PlanRequest req = request_for(s, static_cast<std::uint64_t>(seed) + test::sweep_seed(0), EdgeMode::Lazy);
      planner->plan(req, *ctf);
      // The same order over steps of 7 checks: the sweep pauses and resumes.
      Status st = planner->begin(req, *stepped);
      while (st == Status::InProgress) st = planner->step(*stepped, 7);
      resumed_same += stepped->collision_checks == ctf->collision_checks && stepped->path.size() == ctf->path.size() ? 1 : 0;
      req.params.lazy_order = LazyOrder::EdgeByEdge;
      planner->plan(req, *ebe);
      bool equal = ctf->solved && ebe->solved && ctf->dimension == ebe->dimension && ctf->nodes == ebe->nodes &&
                   ctf->edges == ebe->edges && ctf->path.size() == ebe->path.size();
      for (std::size_t i = 0; equal && i < ctf->path.size(); ++i) {
        equal = (ctf->path[i].array() == ebe->path[i].array()).all();
      }
      same += equal ? 1 : 0;
      checks_ctf += ctf->collision_checks;
      checks_ebe += ebe->collision_checks;
    }
    MESSAGE(std::string(name) << ": " << same << "/" << runs << " plans equal; checks " << checks_ctf << " coarse to fine, "
                 << checks_ebe << " edge by edge");
    CHECK(same == runs);
    CHECK(resumed_same == runs);
    CHECK(checks_ctf < checks_ebe);
  }
}

TEST_CASE("the layers' hands of S checked a batch at a time give the plans of one at a time (seeded sweep)") {
  // docs/PLANNER.md: under the batched check FIND PATH checks the hands of S
  // at a layer kBatchLanes at a time, ahead of their turn, and takes their
  // verdicts in the paper's order; the reference check takes them one at a
  // time. Every report field is compared, so a lane's reason must be the
  // single check's too (a hand known to collide with itself: HandSelf).
  const int runs = test::sweep_count(20);
  auto planner = std::make_unique<PmdPlanner<>>();
  auto batched = std::make_unique<PlanResult>();
  auto single = std::make_unique<PlanResult>();
  for (const char* name : {"iros09-scenario1", "iros09-scenario2", "tx90-scenario1"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
    int same = 0, solved = 0;
    std::int64_t checks_batched = 0, checks_single = 0, hand_self = 0;
    for (int seed = 1; seed <= runs; ++seed) {
      PlanRequest req = request_for(s, static_cast<std::uint64_t>(seed) + test::sweep_seed(0), EdgeMode::Lazy);
      REQUIRE(req.params.checker == CheckerKind::Batched);
      const Status st_batched = planner->plan(req, *batched);
      req.params.checker = CheckerKind::Reference;
      const Status st_single = planner->plan(req, *single);
      bool equal = st_batched == st_single && batched->solved == single->solved &&
                   batched->dimension == single->dimension && batched->dims_tried == single->dims_tried &&
                   batched->nodes == single->nodes && batched->edges == single->edges &&
                   batched->nodes_per_layer == single->nodes_per_layer && batched->path.size() == single->path.size();
      for (std::size_t i = 0; equal && i < batched->path.size(); ++i) {
        equal = (batched->path[i].array() == single->path[i].array()).all();
      }
      for (int d = 0; equal && d < batched->dims_tried; ++d) {
        const DimensionReport& a = batched->per_dim[static_cast<std::size_t>(d)];
        const DimensionReport& b = single->per_dim[static_cast<std::size_t>(d)];
        equal = a.samples == b.samples && a.rejected == b.rejected && a.set_size == b.set_size &&
                a.nodes_added == b.nodes_added && a.edges_added == b.edges_added;
        hand_self += a.rejected[static_cast<std::size_t>(Rejection::HandSelf)];
      }
      same += equal ? 1 : 0;
      solved += batched->solved ? 1 : 0;
      checks_batched += batched->collision_checks;
      checks_single += single->collision_checks;
    }
    MESSAGE(std::string(name) << ": " << same << "/" << runs << " plans equal (" << solved << " solved); checks " << checks_batched
                 << " batched, " << checks_single << " one at a time; " << hand_self << " HandSelf rejections");
    CHECK(same == runs);
    CHECK(solved > 0);
  }
}

TEST_CASE("the same seed gives the same path, bit for bit, step() equals plan()") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario2"));
  auto a = initialized<PmdPlanner<>>(s);
  auto b = initialized<PmdPlanner<>>(s);
  auto ra = std::make_unique<PlanResult>();
  auto rb = std::make_unique<PlanResult>();
  const PlanRequest req = request_for(s, 42, EdgeMode::Lazy);
  REQUIRE(a->plan(req, *ra) == Status::Ok);
  // The same query spread over many small steps (a controller's cycles).
  Status st = b->begin(req, *rb);
  int steps = 0;
  std::int64_t most_checks = 0, most_edges = 0;
  while (st == Status::InProgress) {
    const std::int64_t checks = b->checker().checks();
    const std::int64_t edges = b->roadmap().edge_count();
    st = b->step(*rb, 25);
    most_checks = std::max<std::int64_t>(most_checks, b->checker().checks() - checks);
    most_edges = std::max<std::int64_t>(most_edges, b->roadmap().edge_count() - edges);
    ++steps;
  }
  REQUIRE(st == Status::Ok);
  CHECK(steps > 10);
  // Lazy mode: a step spends at most its budget, overrun by less than one
  // batch of the batched checker (a batch is never split), and a unit without
  // checks (a node's connections) counts as one, so a step connects at most
  // 25 nodes of at most K edges each (not the whole layer set in one step).
  CHECK(most_checks <= 25 + kBatchLanes - 1);
  MESSAGE("most edges added in one step: " << most_edges);
  CHECK(most_edges <= 25 * req.params.k_neighbors);
  REQUIRE(ra->path.size() == rb->path.size());
  for (std::size_t i = 0; i < ra->path.size(); ++i) CHECK((ra->path[i].array() == rb->path[i].array()).all());
  CHECK(ra->collision_checks == rb->collision_checks);
  CHECK(ra->nodes == rb->nodes);
}

TEST_CASE("bad queries get their own status") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario1"));
  auto planner = initialized<PmdPlanner<>>(s);
  auto result = std::make_unique<PlanResult>();
  const RobotModel& r = *s.robot;
  const int a = r.arm_dofs;
  PlanRequest req = request_for(s, 1, EdgeMode::Lazy);

  SUBCASE("NaN") {
    req.start[0] = std::numeric_limits<double>::quiet_NaN();
    CHECK(planner->plan(req, *result) == Status::InvalidArgument);
  }
  SUBCASE("wrong size") {
    req.goal.resize(r.dof_count - 1);
    CHECK(planner->plan(req, *result) == Status::InvalidArgument);
  }
  SUBCASE("out of range") {
    req.goal[a + 5] = r.dofs[static_cast<std::size_t>(a + 5)].upper + 0.1;
    CHECK(planner->plan(req, *result) == Status::OutOfRange);
  }
  SUBCASE("outside the PMD map: middle abduction off centre") {
    req.start[a + 7] = deg_to_rad(5.0);
    CHECK(planner->plan(req, *result) == Status::NotInPmdMap);
  }
  SUBCASE("outside the PMD map: the thumb pair broken") {
    req.goal[a + 0] += deg_to_rad(3.0);
    CHECK(planner->plan(req, *result) == Status::NotInPmdMap);
  }
  SUBCASE("start in collision") {
    // The arm stretched out level: the hand lies on the table.
    req.start.head(a) << 0.0, 0.0, r.dofs[2].lower;
    const Status st = planner->plan(req, *result);
    CHECK(st == Status::StartInCollision);
  }
  SUBCASE("goal in collision: the thumb inside the index (the PMD mean posture)") {
    DofVector x;
    // b itself: glove = mean.
    HandVector hand;
    hand_from_glove(r.pmd, r.pmd.mean, hand);
    for (int d = 0; d < kHandDofs; ++d) req.goal[a + d] = denormalize(r.dofs[static_cast<std::size_t>(a + d)], hand[d]);
    CHECK(planner->plan(req, *result) == Status::GoalInCollision);
  }
  CHECK_FALSE(result->solved);
}

TEST_CASE("a roadmap too small for the query gives capacity_exhausted") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario2"));
  auto planner = initialized<PmdPlanner<>>(s);
  auto result = std::make_unique<PlanResult>();
  PlanRequest req = request_for(s, 1, EdgeMode::Lazy);
  req.params.max_nodes = 20;
  CHECK(planner->plan(req, *result) == Status::CapacityExhausted);
  // The cap is the query's: the same planner with the default (0) plans at full capacity.
  req.params.max_nodes = 0;
  CHECK(planner->plan(req, *result) == Status::Ok);
  CHECK(result->solved);
  // The template capacity too, not only the run-time cap.
  auto tiny = initialized<PmdPlanner<16, 64>>(s);
  req.params.max_nodes = 0;
  CHECK(tiny->plan(req, *result) == Status::CapacityExhausted);
}

TEST_CASE("planning allocates nothing (every planner, both scenarios)") {
  REQUIRE(test::allocation_counting_available());
  for (const char* name : {"iros09-scenario1", "iros09-scenario2"}) {
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    auto pmd = initialized<PmdPlanner<>>(s);
    auto prm = initialized<PrmPlanner<>>(s);
    auto rrt = initialized<RrtConnectPlanner<>>(s);
    auto result = std::make_unique<PlanResult>();
    const PlanRequest lazy = request_for(s, 3, EdgeMode::Lazy);
    const PlanRequest paper = request_for(s, 3, EdgeMode::Paper);
    PlanRequest budget = lazy;
    budget.params.max_checks = 20000;
    PlanRequest edge_by_edge = lazy;
    edge_by_edge.params.lazy_order = LazyOrder::EdgeByEdge;
    test::CountAllocations counter;
    pmd->plan(lazy, *result);
    pmd->plan(paper, *result);
    pmd->plan(edge_by_edge, *result);
    // In steps: every step of FIND PATH paused and resumed.
    for (Status st = pmd->begin(edge_by_edge, *result); st == Status::InProgress;) st = pmd->step(*result, 7);
    prm->plan(budget, *result);
    rrt->plan(budget, *result);
    CHECK(counter.count() == 0);
  }
}

TEST_CASE("every planner's path is valid and ends exactly at start and goal") {
  for (const char* name : {"iros09-scenario1", "iros09-scenario2"}) {
    CAPTURE(name);
    const io::ScenarioFile s = io::load_scenario(scenario_path(name));
    auto prm = initialized<PrmPlanner<>>(s);
    auto rrt = initialized<RrtConnectPlanner<>>(s);
    auto result = std::make_unique<PlanResult>();
    for (int seed = 1; seed <= std::max(2, test::sweep_count(100) / 20); ++seed) {
      if (rrt->plan(request_for(s, static_cast<std::uint64_t>(seed), EdgeMode::Lazy), *result) == Status::Ok) {
        expect_valid_path(s, rrt->checker().space(), *result);
      }
      if (prm->plan(request_for(s, static_cast<std::uint64_t>(seed), EdgeMode::Lazy), *result) == Status::Ok) {
        expect_valid_path(s, prm->checker().space(), *result);
      }
    }
  }
}

TEST_CASE("every planner refuses an edge resolution coarser than the robot's bound, and a negative smoothing count") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario1"));
  REQUIRE(s.robot->max_edge_resolution == 0.01);  // sah_arm3: its default edge resolution
  auto pmd = initialized<PmdPlanner<>>(s);
  auto prm = initialized<PrmPlanner<>>(s);
  auto rrt = initialized<RrtConnectPlanner<>>(s);
  auto result = std::make_unique<PlanResult>();
  for (double resolution : {10.0, 0.0100001, std::numeric_limits<double>::infinity(), -0.01, 0.0}) {
    CAPTURE(resolution);
    for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
      PlanRequest req = request_for(s, 1, mode);
      req.params.edge_resolution = resolution;
      CHECK(pmd->plan(req, *result) == Status::InvalidArgument);
      CHECK(prm->plan(req, *result) == Status::InvalidArgument);
      CHECK(rrt->plan(req, *result) == Status::InvalidArgument);
    }
  }
  PlanRequest at_bound = request_for(s, 1, EdgeMode::Lazy);
  at_bound.params.edge_resolution = 0.01;
  CHECK(pmd->plan(at_bound, *result) == Status::Ok);
  PlanRequest negative = request_for(s, 1, EdgeMode::Lazy);
  negative.params.smoothing_attempts = -5;
  CHECK(pmd->plan(negative, *result) == Status::InvalidArgument);
  CHECK(prm->plan(negative, *result) == Status::InvalidArgument);
  CHECK(rrt->plan(negative, *result) == Status::InvalidArgument);
}

TEST_CASE("max_checks bounds the smoothing too: the path is returned as smoothed so far") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario1"));
  auto pmd = initialized<PmdPlanner<>>(s);
  auto prm = initialized<PrmPlanner<>>(s);
  auto rrt = initialized<RrtConnectPlanner<>>(s);
  auto result = std::make_unique<PlanResult>();
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(std::max(2, test::sweep_count(10) / 3)); ++seed) {
    CAPTURE(seed);
    PlanRequest unbounded = request_for(s, seed, EdgeMode::Lazy);
    unbounded.params.smoothing_attempts = 100000;
    REQUIRE(pmd->plan(unbounded, *result) == Status::Ok);
    const std::int64_t unbounded_checks = result->collision_checks;
    PlanRequest bounded = unbounded;
    bounded.params.max_checks = 3000;  // above the ~1,200 checks scenario 1 needs to find a path
    REQUIRE(unbounded_checks > bounded.params.max_checks);  // the smoothing would have gone on
    const Status st_pmd = pmd->plan(bounded, *result);
    CHECK(st_pmd == Status::Ok);
    CHECK(result->collision_checks <= bounded.params.max_checks + kBatchLanes - 1);  // a batch is never split
    if (st_pmd == Status::Ok) expect_valid_path(s, pmd->checker().space(), *result);
    // The baselines may not find a path within the budget; when they do, the same holds.
    const Status st_prm = prm->plan(bounded, *result);
    if (st_prm == Status::Ok) {
      CHECK(result->collision_checks <= bounded.params.max_checks + kBatchLanes - 1);  // a batch is never split
      expect_valid_path(s, prm->checker().space(), *result);
    }
    const Status st_rrt = rrt->plan(bounded, *result);
    if (st_rrt == Status::Ok) {
      CHECK(result->collision_checks <= bounded.params.max_checks + kBatchLanes - 1);  // a batch is never split
      expect_valid_path(s, rrt->checker().space(), *result);
    }
  }
}
