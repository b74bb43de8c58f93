// FIND PATH's arm-tube proof (prove_tube_layer in find_path/tube_proof.hpp, over
// geometry/arm_box_proof): proven only where the checker agrees, on samples
// of the whole box and of the whole glove cube; never on a committed scene
// FIND PATH solves; before any sample, so the status comes at once.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "handplan/geometry/arm_box_proof.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

std::string scenario_path(const std::string& name) { return test::source_dir() + "/config/scenarios/" + name + ".json"; }

// FIND PATH's arm layers of a scenario (pmd_planner.hpp, step 1).
std::vector<DofVector> arm_layers(const io::ScenarioFile& s, const ConfigChecker& checker) {
  DofVector xs, xg;
  REQUIRE(checker.space().from_joints(s.start.q, xs) == Status::Ok);
  REQUIRE(checker.space().from_joints(s.goal.q, xg) == Status::Ok);
  const int a = s.robot->arm_dofs;
  const DofVector as = xs.head(a), ag = xg.head(a);
  const int k_max = static_cast<int>(std::floor((ag - as).norm() / s.params.delta) + 2.0);
  std::vector<DofVector> layers;
  for (int k = 0; k < k_max; ++k) layers.push_back(as + (ag - as) * (static_cast<double>(k) / (k_max - 1)));
  return layers;
}

// Random configurations with the arm in the layer's box and, in turn, the
// start's hand, the goal's (postures free of self-collision) and a hand
// anywhere in the glove cube: how many the checker accepts.
int accepted_samples(ConfigChecker& checker, const io::ScenarioFile& s, const DofVector& centre, double rho,
                     int samples, Rng& rng) {
  const int a = checker.space().arm_dims();
  const int h = checker.space().hand_dims();
  DofVector xs, xg;
  REQUIRE(checker.space().from_joints(s.start.q, xs) == Status::Ok);
  REQUIRE(checker.space().from_joints(s.goal.q, xg) == Status::Ok);
  int accepted = 0;
  DofVector x(a + h);
  for (int n = 0; n < samples; ++n) {
    for (int i = 0; i < a; ++i) x[i] = std::fmin(1.0, std::fmax(0.0, centre[i] + rng.uniform(-rho, rho)));
    for (int i = 0; i < h; ++i) x[a + i] = n % 3 == 0 ? xs[a + i] : n % 3 == 1 ? xg[a + i] : rng.uniform();
    accepted += checker.valid(x) ? 1 : 0;
  }
  return accepted;
}

}  // namespace

TEST_CASE("the arm-tube proof: a box around an arm link at a layer is proven, the checker agrees, a free line is not") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("iros09-scenario1"));
  auto scene = std::make_unique<Scene>(*s.scene);
  auto checker = std::make_unique<ConfigChecker>();
  REQUIRE(checker->init(s.robot.get(), scene.get()) == Status::Ok);
  const std::vector<DofVector> layers = arm_layers(s, *checker);
  const std::size_t mid = layers.size() / 2;
  // The paper's scene: the arm's line is free at every inner layer.
  for (std::size_t k = 1; k + 1 < layers.size(); ++k) CHECK_FALSE(prove_tube_layer(*s.robot, *scene, layers[k], s.params.rho).proven);

  // A box around the point of the palm link ("arm" capsule) at the middle layer.
  const int link = [&] {
    for (int i = 0; i < s.robot->shape_count; ++i) {
      if (std::string(s.robot->shapes[static_cast<std::size_t>(i)].name.c_str()) == "arm") return i;
    }
    return -1;
  }();
  REQUIRE(link >= 0);
  REQUIRE(rigid_shape(*s.robot, link));
  DofVector q = s.start.q;
  for (int i = 0; i < s.robot->arm_dofs; ++i) q[i] = denormalize(s.robot->dofs[static_cast<std::size_t>(i)], layers[mid][i]);
  FramePoses poses;
  forward_kinematics(*s.robot, q, poses);
  const RobotShape& rs = s.robot->shapes[static_cast<std::size_t>(link)];
  const Vec3 p = poses.world[static_cast<std::size_t>(rs.frame)].apply(rs.shape.local.t);
  Obstacle& box = scene->obstacles[static_cast<std::size_t>(scene->count++)];
  box.name.assign("test_blocker");
  box.shape.type = ShapeType::Box;
  box.shape.local.t = p;
  for (double half : {0.1, 0.004}) {
    CAPTURE(half);
    box.shape.half_extents = Vec3::Constant(half);
    REQUIRE(checker->set_scene(scene.get()) == Status::Ok);
    const ArmBoxProof proof = prove_tube_layer(*s.robot, *scene, layers[mid], s.params.rho);
    Rng rng(11);
    const int accepted = accepted_samples(*checker, s, layers[mid], s.params.rho, 2000, rng);
    MESSAGE("half side " << half << ": proven " << proof.proven << " after " << proof.boxes << " boxes; "
                         << accepted << " of 2000 samples of the box accepted");
    if (half > 0.05) {
      CHECK(proof.proven);
      CHECK(proof.obstacle == scene->count - 1);
      CHECK(rigid_shape(*s.robot, proof.shape));
      CHECK(accepted == 0);  // what is proven, no sample contradicts
    } else {
      // A box smaller than the link's sweep over the tube box proves nothing:
      // the proof needs the box to cover the link's whole interval bound.
      // (Samples still hit it: it sits on the link's axis, which every
      // configuration of the tube box passes.)
      CHECK_FALSE(proof.proven);
    }
  }
  {
    // Without the blocker the same samples pass: the zero above is the box's.
    --scene->count;
    REQUIRE(checker->set_scene(scene.get()) == Status::Ok);
    Rng rng(11);
    CHECK(accepted_samples(*checker, s, layers[mid], s.params.rho, 2000, rng) > 0);
    ++scene->count;
  }
  // A convex obstacle covers nothing (no facets to test against): not proven.
  box.shape = Shape{};
  box.shape.type = ShapeType::Convex;
  box.shape.local.t = p;
  box.shape.vertex_count = 8;
  for (int c = 0; c < 8; ++c) {
    box.shape.vertices[static_cast<std::size_t>(c)] = Vec3((c & 1) ? 0.1 : -0.1, (c & 2) ? 0.1 : -0.1, (c & 4) ? 0.1 : -0.1);
  }
  finalize_shape(box.shape);
  CHECK_FALSE(prove_tube_layer(*s.robot, *scene, layers[mid], s.params.rho).proven);
}

TEST_CASE("the arm-tube proof never fires on the committed scenes FIND PATH solves") {
  // Every committed scene outside config/scenarios/detour/: no inner layer is
  // proven blocked, so FIND PATH plans exactly as the paper's.
  namespace fs = std::filesystem;
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(test::source_dir() + "/config/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    const io::ScenarioFile s = io::load_scenario(entry.path().string());
    CAPTURE(s.name);
    auto checker = std::make_unique<ConfigChecker>();
    REQUIRE(checker->init(s.robot.get(), s.scene.get()) == Status::Ok);
    const std::vector<DofVector> layers = arm_layers(s, *checker);
    for (std::size_t k = 1; k + 1 < layers.size(); ++k) {
      CAPTURE(k);
      CHECK_FALSE(prove_tube_layer(*s.robot, *s.scene, layers[k], s.params.rho).proven);
    }
    ++scenes;
  }
  CHECK(scenes >= 9);
}

TEST_CASE("FIND PATH reports the blocked tube before its first sample, in every step size") {
  const io::ScenarioFile s = io::load_scenario(scenario_path("detour/detour-02"));
  auto planner = std::make_unique<PmdPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  REQUIRE(planner->init(s.robot.get(), s.scene.get()) == Status::Ok);
  PlanRequest req;
  req.start = s.start.q;
  req.goal = s.goal.q;
  req.params = s.params;
  for (EdgeMode mode : {EdgeMode::Lazy, EdgeMode::Paper}) {
    req.params.mode = mode;
    REQUIRE(planner->plan(req, *result) == Status::ArmTubeBlocked);
    CHECK(result->collision_checks == 2);  // start and goal only
    CHECK(result->nodes == 2);
    const int layer = result->blocked_layer;
    // A step of one unit at a time: the same layer, still no sample.
    Status st = planner->begin(req, *result);
    int steps = 0;
    while (st == Status::InProgress) {
      st = planner->step(*result, 1);
      ++steps;
    }
    CHECK(st == Status::ArmTubeBlocked);
    CHECK(result->blocked_layer == layer);
    CHECK(steps == layer);  // one inner layer per unit
    CHECK(result->collision_checks == 2);
  }
}
