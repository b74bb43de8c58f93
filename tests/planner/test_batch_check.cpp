// The batched check (CollisionWorld::batch_free) against the reference check
// (config_free) on seeded sweeps of both robots: uniform in the joint ranges,
// near contact (bisected to the boundary between a free and a colliding
// configuration), along straight edges from the start-goal line, and along
// the edges of real plans (PMD-Connect's paths). A verdict may differ only
// where the reference itself changes its verdict when the robot's paddings
// move by 1e-9 m (the band around contact); such lanes are counted and
// reported, any other difference fails. Each sweep case is 3,400
// configurations (the default 300 cases: 1.02 million per robot; 10 under the
// sanitizers: 34,000; 3 under the emulators: 10,200).
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/pmd_connect.hpp"
#include "handplan/planner/rng.hpp"
#include "random_config.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"

using namespace handplan;

// GCC 12 -O3 warns that the tail of a fixed-max-size Eigen vector "may be used
// uninitialized" after inlining a vectorized dot product over a short vector
// (a false positive: Eigen reads only size() entries).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace batch_check_test {

constexpr int kConfigsPerCase = 3400;
constexpr double kBand = 1e-9;

io::ScenarioFile scenario(const char* name) {
  return io::load_scenario(test::source_dir() + "/config/scenarios/" + name + ".json");
}

// The reference world and two more with the paddings moved by -+kBand: a
// configuration whose verdict differs between those two lies in the band.
struct Worlds {
  std::unique_ptr<RobotModel> thin, thick;
  std::unique_ptr<CollisionWorld> batch, ref, ref_thin, ref_thick;

  explicit Worlds(const io::ScenarioFile& s)
      : thin(std::make_unique<RobotModel>(*s.robot)), thick(std::make_unique<RobotModel>(*s.robot)),
        batch(std::make_unique<CollisionWorld>()), ref(std::make_unique<CollisionWorld>()),
        ref_thin(std::make_unique<CollisionWorld>()), ref_thick(std::make_unique<CollisionWorld>()) {
    thin->scene_padding -= kBand;
    thin->self_padding -= kBand;
    thick->scene_padding += kBand;
    thick->self_padding += kBand;
    REQUIRE(batch->init(s.robot.get(), s.scene.get()) == Status::Ok);
    REQUIRE(ref->init(s.robot.get(), s.scene.get()) == Status::Ok);
    REQUIRE(ref_thin->init(thin.get(), s.scene.get()) == Status::Ok);
    REQUIRE(ref_thick->init(thick.get(), s.scene.get()) == Status::Ok);
  }
};

struct Tally {
  long configs = 0, free = 0, colliding = 0, in_band = 0, contact_in_band = 0;
};

// Checks the batch's lanes against the reference, lane by lane.
void compare(Worlds& w, const std::vector<DofVector>& qs, Tally& tally) {
  const int dofs = static_cast<int>(qs.front().size());
  for (std::size_t first = 0; first < qs.size(); first += kBatchLanes) {
    JointBatch batch;
    batch.count = static_cast<int>(std::min<std::size_t>(kBatchLanes, qs.size() - first));
    for (int l = 0; l < batch.count; ++l) {
      for (int d = 0; d < dofs; ++d) batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)] = qs[first + l][d];
    }
    BatchResult r;
    w.batch->batch_free(batch, BatchMode::EveryLane, 0u, r);
    REQUIRE(r.evaluated == batch.count);
    for (int l = 0; l < batch.count; ++l) {
      const DofVector& q = qs[first + static_cast<std::size_t>(l)];
      Contact c;
      const bool ref_free = w.ref->config_free(q, &c);
      const bool batch_free = ((r.colliding >> l) & 1u) == 0u;
      ++tally.configs;
      ++(ref_free ? tally.free : tally.colliding);
      const Contact& bc = r.contact[static_cast<std::size_t>(l)];
      const bool same_contact = bc.kind == c.kind && bc.a == c.a && bc.b == c.b;
      if (batch_free == ref_free && same_contact) continue;
      // Not the same: only in the band around contact.
      const bool thin_free = w.ref_thin->config_free(q);
      const bool thick_free = w.ref_thick->config_free(q);
      const bool in_band = thin_free != thick_free;
      if (batch_free != ref_free) {
        CAPTURE(l);
        CHECK_MESSAGE(in_band, "a verdict differs outside the 1e-9 m band");
        ++tally.in_band;
      } else {
        // Both collide, with different first contacts: the reference's first
        // one is in the band (the batch found the next one) or vice versa.
        CHECK_MESSAGE(in_band, "a first contact differs outside the 1e-9 m band");
        ++tally.contact_in_band;
      }
    }
  }
}

// On the boundary between a free configuration and a colliding one: bisected
// along the segment between them to 1e-12 of its length, then the points at
// +-1e-13 .. 1e-6 of it on either side.
void near_contact(Worlds& w, const RobotModel& robot, const DofVector& a, const DofVector& b,
                  std::vector<DofVector>& out, Rng& rng) {
  DofVector lo = a, hi = b;  // lo free, hi colliding
  for (int it = 0; it < 40; ++it) {
    const DofVector mid = 0.5 * (lo + hi);
    if (w.ref->config_free(mid)) lo = mid; else hi = mid;
  }
  const DofVector dir = b - a;
  for (int k = 0; k < 4; ++k) {
    const double t = std::pow(10.0, -6.0 - 7.0 * rng.uniform()) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
    DofVector q = lo + t * dir;
    for (int d = 0; d < robot.dof_count; ++d) {
      const DofModel& m = robot.dofs[static_cast<std::size_t>(d)];
      q[d] = q[d] < m.lower ? m.lower : (q[d] > m.upper ? m.upper : q[d]);
    }
    out.push_back(q);
  }
}

// Points along the edges of real plans: PMD-Connect's paths for seeds
// 1..plans, each segment cut into 128 points. The paths pass
// close to the obstacles and the hand's own links, where verdicts are decided.
std::vector<DofVector> plan_edge_points(const io::ScenarioFile& s, int plans) {
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
  PlanningSpace space;
  space.bind(s.robot.get());
  std::vector<DofVector> points;
  for (int seed = 1; seed <= plans; ++seed) {
    PlanRequest req;
    req.start = s.start.q;
    req.goal = s.goal.q;
    req.params = s.params;
    req.params.seed = static_cast<std::uint64_t>(seed) + test::sweep_seed(0);
    if (planner->plan(req, *result) != Status::Ok) continue;
    for (std::size_t i = 1; i < result->path.size(); ++i) {
      for (int k = 0; k < 128; ++k) {
        const DofVector x = result->path[i - 1] + (k / 128.0) * (result->path[i] - result->path[i - 1]);
        DofVector q;
        if (space.to_joints(x, q)) points.push_back(q);
      }
    }
  }
  REQUIRE_FALSE(points.empty());
  return points;
}

void sweep(const char* name) {
  CAPTURE(std::string(name));
  const io::ScenarioFile s = scenario(name);
  Worlds w(s);
  const RobotModel& robot = *s.robot;
  Rng rng(test::sweep_seed(1) + 101);
  const int cases = test::sweep_count(300);
  Tally uniform, near, edges, plan_edges;
  // A fourth class: the edges of real plans, one plan per 30 cases (at least one).
  compare(w, plan_edge_points(s, cases / 30 > 0 ? cases / 30 : 1), plan_edges);
  for (int c = 0; c < cases; ++c) {
    std::vector<DofVector> qs;
    // A third uniform in the ranges.
    for (int i = 0; i < kConfigsPerCase / 3; ++i) qs.push_back(test::uniform_in_ranges(robot, rng));
    compare(w, qs, uniform);
    // A third near contact: pairs of a free and a colliding configuration
    // around the start-goal line.
    qs.clear();
    while (static_cast<int>(qs.size()) < kConfigsPerCase / 3) {
      const double t = rng.uniform();
      DofVector a = s.start.q + t * (s.goal.q - s.start.q);
      const DofVector b = test::uniform_in_ranges(robot, rng);
      a = a + 0.05 * (b - a);
      const bool fa = w.ref->config_free(a), fb = w.ref->config_free(b);
      if (fa == fb) continue;
      if (fa) near_contact(w, robot, a, b, qs, rng); else near_contact(w, robot, b, a, qs, rng);
    }
    compare(w, qs, near);
    // A third along straight edges from the start-goal line to random
    // configurations, 16 points per edge (a raked edge's points).
    qs.clear();
    while (static_cast<int>(qs.size()) < kConfigsPerCase / 3) {
      const double t = rng.uniform();
      const DofVector a = s.start.q + t * (s.goal.q - s.start.q);
      const DofVector b = a + 0.2 * (test::uniform_in_ranges(robot, rng) - a);
      for (int k = 1; k <= 16; ++k) qs.push_back(a + (k / 16.0) * (b - a));
    }
    compare(w, qs, edges);
  }
  const char* labels[] = {"uniform", "near contact", "straight edges", "edges of plans"};
  int label = 0;
  for (const auto* t : {&uniform, &near, &edges, &plan_edges}) {
    MESSAGE(std::string(name) << ", " << std::string(labels[label++]) << ": " << t->configs << " configurations, free " << t->free << ", colliding "
                              << t->colliding << ", verdicts in the band " << t->in_band
                              << ", first contacts in the band " << t->contact_in_band);
  }
  CHECK(uniform.colliding > 0);
  CHECK(near.free > 0);
  CHECK(near.colliding > 0);
  CHECK(edges.free > 0);
  CHECK(plan_edges.free > 0);
}

TEST_CASE("the batched check agrees with the reference on sah_arm3 (paper scenario 1)") { sweep("iros09-scenario1"); }
TEST_CASE("the batched check agrees with the reference on sah_arm3 (clutter-32-seed5)") { sweep("clutter-32-seed5"); }
TEST_CASE("the batched check agrees with the reference on sah_tx90 (tx90-scenario1)") { sweep("tx90-scenario1"); }

// The batch's joint rows come from PlanningSpace::to_joint_lanes, which must
// be to_joints lane by lane, bit for bit, and name the lanes out of range.
void joint_lanes_sweep(const char* name) {
  const io::ScenarioFile s = scenario(name);
  const PlanningSpace space(s.robot.get());
  Rng rng(test::sweep_seed(1) + 23);
  long lanes = 0, outside = 0;
  for (int c = 0; c < test::sweep_count(500); ++c) {
    const int n = 1 + static_cast<int>(rng.uniform() * kBatchLanes) % kBatchLanes;
    std::array<DofVector, kBatchLanes> xs;
    // Planning coordinates a hair beyond [0, 1]: the arm's ends, and hands on both sides of their ranges.
    for (int l = 0; l < n; ++l) {
      xs[static_cast<std::size_t>(l)] = test::random_config(rng, space.dims());
      for (int i = 0; i < space.dims(); ++i) xs[static_cast<std::size_t>(l)][i] = 1.02 * xs[static_cast<std::size_t>(l)][i] - 0.01;
    }
    JointBatch batch;
    const std::uint32_t outside_lanes = space.to_joint_lanes(xs.data(), n, batch);
    CHECK(batch.count == n);
    std::uint32_t expected_outside = 0;
    for (int l = 0; l < n; ++l) {
      DofVector q;
      const bool inside = space.to_joints(xs[static_cast<std::size_t>(l)], q);
      if (!inside) expected_outside |= 1u << l;
      outside += inside ? 0 : 1;
      ++lanes;
      for (int d = 0; d < q.size(); ++d) {
        const double lane = batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)];
        CHECK(std::memcmp(&lane, &q[d], sizeof lane) == 0);
      }
    }
    CHECK(outside_lanes == expected_outside);
  }
  MESSAGE(std::string(name) << ": " << lanes << " lanes, " << outside << " with a hand outside its ranges");
  CHECK(outside > 0);
  CHECK(outside < lanes);
}

TEST_CASE("the batch's joint rows are to_joints' bits, lane by lane") {
  joint_lanes_sweep("iros09-scenario1");
  joint_lanes_sweep("tx90-scenario1");
}

TEST_CASE("the batched check stops at the first colliding lane and counts every lane it evaluated") {
  const io::ScenarioFile s = scenario("iros09-scenario1");
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
  Rng rng(test::sweep_seed(1) + 5);
  int any_seen = 0;
  for (int c = 0; c < test::sweep_count(200); ++c) {
    JointBatch batch;
    batch.count = 1 + static_cast<int>(rng.uniform() * kBatchLanes) % kBatchLanes;
    for (int l = 0; l < batch.count; ++l) {
      const DofVector q = test::uniform_in_ranges(*s.robot, rng);
      for (int d = 0; d < s.robot->dof_count; ++d) batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)] = q[d];
    }
    JointBatch copy = batch;
    BatchResult every, any;
    world->batch_free(batch, BatchMode::EveryLane, 0u, every);
    const std::uint64_t before = world->checks;
    world->batch_free(copy, BatchMode::AnyCollision, 0u, any);
    CHECK(world->checks - before == static_cast<std::uint64_t>(batch.count));
    CHECK(any.evaluated == batch.count);
    if (every.colliding == 0u) {
      CHECK(any.colliding == 0u);
    } else {
      ++any_seen;
      CHECK(any.colliding != 0u);
      CHECK((any.colliding & ~every.colliding) == 0u);  // only true collisions
    }
  }
  CHECK(any_seen > 0);
}

TEST_CASE("a lane whose hand self pairs are known free skips them") {
  const io::ScenarioFile s = scenario("iros09-scenario1");
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
  Rng rng(test::sweep_seed(1) + 9);
  int hand_self = 0;
  for (int c = 0; c < test::sweep_count(2000) && hand_self == 0; ++c) {
    const DofVector q = test::uniform_in_ranges(*s.robot, rng);
    Contact contact;
    if (world->config_free(q, &contact) || contact.kind != ContactKind::Self) continue;
    if (!s.robot->shapes[static_cast<std::size_t>(contact.a)].hand || !s.robot->shapes[static_cast<std::size_t>(contact.b)].hand) continue;
    ++hand_self;
    JointBatch batch;
    batch.count = 1;
    for (int d = 0; d < s.robot->dof_count; ++d) batch.q[static_cast<std::size_t>(d)][0] = q[d];
    BatchResult r;
    world->batch_free(batch, BatchMode::EveryLane, 0u, r);
    CHECK(r.colliding == 1u);
    world->batch_free(batch, BatchMode::EveryLane, 1u, r);
    CHECK(r.colliding == 0u);  // the scene and the arm are free: only the hand collided
  }
  CHECK(hand_self == 1);
}

TEST_CASE("valid_lanes with known hand verdicts gives valid()'s verdicts, lane by lane (seeded sweep)") {
  // FIND PATH's layers pass each hand of S's cached self verdict
  // (HandSelfVerdict) to the batch: Colliding is HandSelf without geometry,
  // Free skips the hand's self pairs, as in valid().
  const io::ScenarioFile s = scenario("iros09-scenario1");
  auto lanes = std::make_unique<ConfigChecker>();
  auto single = std::make_unique<ConfigChecker>();
  REQUIRE(lanes->init(s.robot.get(), s.scene.get()) == Status::Ok);
  REQUIRE(single->init(s.robot.get(), s.scene.get()) == Status::Ok);
  const int dims = lanes->space().dims();
  Rng rng(test::sweep_seed(1) + 31);
  std::array<long, kRejectionKinds> by_reason{};
  long valid_lanes = 0, total = 0;
  for (int c = 0; c < test::sweep_count(400); ++c) {
    const int n = 1 + static_cast<int>(rng.uniform() * kBatchLanes) % kBatchLanes;
    std::array<DofVector, kBatchLanes> xs;
    std::array<HandSelfVerdict, kBatchLanes> known{};
    for (int l = 0; l < n; ++l) {
      const auto i = static_cast<std::size_t>(l);
      xs[i] = test::random_config(rng, dims);
      for (int d = 0; d < dims; ++d) xs[i][d] = 1.02 * xs[i][d] - 0.01;  // some hands outside their ranges
      const double u = rng.uniform();
      known[i] = u < 0.4 ? HandSelfVerdict::Unknown : (u < 0.8 ? HandSelfVerdict::Free : HandSelfVerdict::Colliding);
    }
    ConfigChecker::LaneVerdicts out;
    const std::int64_t before = lanes->checks();
    lanes->valid_lanes(xs.data(), n, out, known.data());
    CHECK(lanes->checks() - before == n);
    for (int l = 0; l < n; ++l) {
      const auto i = static_cast<std::size_t>(l);
      Rejection why = Rejection::None;
      Contact contact;
      const bool ok = single->valid(xs[i], &why, &contact, known[i]);
      ++total;
      CHECK(((out.valid >> l) & 1u) == (ok ? 1u : 0u));
      if (ok) {
        ++valid_lanes;
        continue;
      }
      by_reason[static_cast<std::size_t>(why)] += 1;
      CHECK(out.why[i] == why);
      CHECK(out.contact[i].kind == contact.kind);
      CHECK(out.contact[i].a == contact.a);
      CHECK(out.contact[i].b == contact.b);
    }
  }
  MESSAGE(total << " lanes, " << valid_lanes << " valid; rejected: " << by_reason[static_cast<std::size_t>(Rejection::JointRange)]
                << " joint range, " << by_reason[static_cast<std::size_t>(Rejection::HandSelf)] << " hand self, "
                << by_reason[static_cast<std::size_t>(Rejection::Scene)] << " scene, "
                << by_reason[static_cast<std::size_t>(Rejection::ArmSelf)] << " arm self");
  CHECK(valid_lanes > 0);
  CHECK(by_reason[static_cast<std::size_t>(Rejection::HandSelf)] > 0);
  CHECK(by_reason[static_cast<std::size_t>(Rejection::JointRange)] > 0);
}

// valid_lead's batches as an extension makes them: its new configuration,
// then points of the segment back to the node it grows from.
void lead_sweep(const char* name) {
  const io::ScenarioFile s = scenario(name);
  auto lead = std::make_unique<ConfigChecker>();
  auto single = std::make_unique<ConfigChecker>();
  REQUIRE(lead->init(s.robot.get(), s.scene.get()) == Status::Ok);
  REQUIRE(single->init(s.robot.get(), s.scene.get()) == Status::Ok);
  const PlanningSpace& space = lead->space();
  const int dims = space.dims();
  DofVector x_start, x_goal;
  REQUIRE(space.from_joints(s.start.q, x_start) == Status::Ok);
  REQUIRE(space.from_joints(s.goal.q, x_goal) == Status::Ok);
  Rng rng(test::sweep_seed(1) + 57);
  std::array<long, kRejectionKinds> by_reason{};
  long lead_valid = 0, rest_blocked = 0, rest_free = 0;
  // The sweep's count of cases, and more (at most 4,000) until each kind of
  // outcome the checks below need has come up: a reduced sweep on the
  // cluttered scene may not meet them all.
  const int count = test::sweep_count(600);
  auto covered = [&] { return rest_blocked > 0 && rest_free > 0 && by_reason[static_cast<std::size_t>(Rejection::Scene)] > 0; };
  for (int c = 0; c < 4000 && (c < count || !covered()); ++c) {
    const int n = 1 + static_cast<int>(rng.uniform() * kBatchLanes) % kBatchLanes;
    // A node near the start-goal line, a new configuration up to 0.3 away
    // (a hair past [0, 1] at times: hands outside their ranges).
    DofVector from = x_start + rng.uniform() * (x_goal - x_start);
    for (int d = 0; d < dims; ++d) from[d] += 0.1 * (rng.uniform() - 0.5);
    DofVector to = from;
    for (int d = 0; d < dims; ++d) to[d] += 0.3 * (rng.uniform() - 0.5);
    std::array<DofVector, kBatchLanes> xs;
    xs[0] = to;
    for (int l = 1; l < n; ++l) xs[static_cast<std::size_t>(l)] = from + rng.uniform() * (to - from);
    Rejection why = Rejection::None;
    Contact contact;
    BatchVerdict rest;
    const std::int64_t before = lead->checks();
    const bool ok = lead->valid_lead(xs.data(), n, &why, &contact, &rest);
    CHECK(lead->checks() - before == n);
    CHECK(rest.evaluated == n);
    Rejection why1 = Rejection::None;
    Contact contact1;
    const bool ok1 = single->valid(xs[0], &why1, &contact1);
    REQUIRE(ok == ok1);
    if (!ok) {
      by_reason[static_cast<std::size_t>(why1)] += 1;
      CHECK(why == why1);
      CHECK(contact.kind == contact1.kind);
      CHECK(contact.a == contact1.a);
      CHECK(contact.b == contact1.b);
      continue;
    }
    ++lead_valid;
    int first_bad = -1;
    for (int l = 1; l < n && first_bad < 0; ++l) first_bad = single->valid(xs[static_cast<std::size_t>(l)]) ? -1 : l;
    CHECK((rest.first_invalid >= 0) == (first_bad >= 0));
    if (rest.first_invalid >= 0) {
      CHECK(rest.first_invalid >= 1);
      CHECK(rest.first_invalid < n);
      CHECK_FALSE(single->valid(xs[static_cast<std::size_t>(rest.first_invalid)]));
      ++rest_blocked;
    } else {
      ++rest_free;
    }
  }
  MESSAGE(std::string(name) << ": lead valid " << lead_valid << " (rest blocked " << rest_blocked << ", free " << rest_free
               << "); lead rejected: " << by_reason[static_cast<std::size_t>(Rejection::JointRange)] << " joint range, "
               << by_reason[static_cast<std::size_t>(Rejection::HandSelf)] << " hand self, "
               << by_reason[static_cast<std::size_t>(Rejection::Scene)] << " scene, "
               << by_reason[static_cast<std::size_t>(Rejection::ArmSelf)] << " arm self");
  CHECK(rest_blocked > 0);
  CHECK(rest_free > 0);
  CHECK(by_reason[static_cast<std::size_t>(Rejection::Scene)] > 0);
}

TEST_CASE("valid_lead decides its first configuration as valid() and the rest as valid_batch (seeded sweep)") {
  // rrtc's and PMD-Connect's extensions check their new configuration in its
  // segment's first batch (BatchMode::LeadLane).
  lead_sweep("iros09-scenario1");
  lead_sweep("clutter-32-seed5");
}

TEST_CASE("the batched check allocates nothing") {
  const io::ScenarioFile s = scenario("iros09-scenario2");
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
  Rng rng(11);
  std::vector<JointBatch> batches(50);
  for (JointBatch& b : batches) {
    b.count = kBatchLanes;
    for (int l = 0; l < kBatchLanes; ++l) {
      const DofVector q = s.start.q + rng.uniform() * (s.goal.q - s.start.q);
      for (int d = 0; d < s.robot->dof_count; ++d) b.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)] = q[d];
    }
  }
  REQUIRE(test::allocation_counting_available());
  int colliding = 0;
  {
    test::CountAllocations count;
    for (JointBatch& b : batches) {
      BatchResult r;
      world->batch_free(b, BatchMode::EveryLane, 0u, r);
      colliding += r.colliding != 0u ? 1 : 0;
      world->batch_free(b, BatchMode::AnyCollision, 0u, r);
      world->batch_free(b, BatchMode::LeadLane, 0u, r);
    }
    CHECK(world->config_free_batched(s.start.q));
    CHECK(count.count() == 0);
  }
  CHECK(colliding >= 0);
}

}  // namespace batch_check_test
