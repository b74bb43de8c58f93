// Developer tool: search for bar placements that make the paper's two
// scenarios (docs/SCENARIOS.md). Given a base scenario (robot, start, goal,
// fixed obstacles such as the floor), it places one extra bar along a random
// axis at a random point of the region the fingers sweep on the direct motion,
// with radius r1 (scenario 1) and the same bar made larger, r2 (scenario 2),
// and keeps the first placement where
//   scenario 1: start and goal free, the direct motion collides, and FIND PATH
//               restricted to j = 1 solves every seed tried;
//   scenario 2: start and goal free, j = 1 solves no seed, j <= 2 solves every seed.
//   scenario_lab BASE.json --out1 S1.json --out2 S2.json [--tries N] [--seeds K] [--seed S]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>

#include "handplan/planner/rng.hpp"
#include "run_planner.hpp"
#include "scenario_io.hpp"
#include "validate_path.hpp"

using namespace handplan;

namespace {

int solved_count(const io::ScenarioFile& s, int max_dim, int seeds) {
  int solved = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    PlannerParams p = s.params;
    p.seed = static_cast<std::uint64_t>(seed);
    p.max_dimension = max_dim;
    p.smoothing = false;
    p.max_checks = 200000;
    const io::PlanRun& run = io::run_planner(s, "pmd", p);
    if (is_error(run.result.status)) return -1;
    solved += run.result.solved ? 1 : 0;
  }
  return solved;
}

bool ends_free(const io::ScenarioFile& s) {
  CollisionWorld world;
  if (world.init(s.robot.get(), s.scene.get()) != Status::Ok) return false;
  return world.config_free(s.start.q) && world.config_free(s.goal.q);
}

bool direct_collides(const io::ScenarioFile& s) {
  std::vector<DofVector> line{s.start.q, s.goal.q};
  auto robot = std::make_unique<RobotModel>(*s.robot);
  return !io::validate_path(*robot, *s.scene, line, 0.005).valid;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Search bar placements for the paper's scenarios"};
  std::string base, out1, out2;
  int tries = 200, seeds = 10;
  std::uint64_t seed = 1;
  double r1 = 0.010, r2 = 0.025;
  app.add_option("base", base)->required();
  app.add_option("--out1", out1)->required();
  app.add_option("--out2", out2)->required();
  app.add_option("--tries", tries);
  app.add_option("--seeds", seeds);
  app.add_option("--seed", seed);
  app.add_option("--r1", r1);
  app.add_option("--r2", r2);
  CLI11_PARSE(app, argc, argv);

  const nlohmann::json base_json = io::read_json_file(base);
  io::ScenarioFile s = io::load_scenario(base);
  // The region the fingers sweep on the direct motion.
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  FramePoses poses;
  for (int i = 0; i <= 20; ++i) {
    const DofVector q = s.start.q + (i / 20.0) * (s.goal.q - s.start.q);
    forward_kinematics(*s.robot, q, poses);
    for (const char* f : {"thumb_distal", "index_distal", "middle_distal", "ring_distal", "index_medial", "middle_medial"}) {
      const Vec3 p = poses.world[static_cast<std::size_t>(find_frame(*s.robot, f))].apply(s.robot_info.fingertip);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  std::fprintf(stderr, "finger sweep box: [%.3f %.3f %.3f] .. [%.3f %.3f %.3f]\n", lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  Rng rng(seed);
  const double axes[3][3] = {{90, 0, 0}, {0, 90, 0}, {0, 0, 0}};  // bar along y, x, z
  // A point on a finger at arm fraction t and hand fraction u of the direct motion.
  auto finger_point = [&](const char* frame, double t, double u) {
    DofVector q = s.start.q + t * (s.goal.q - s.start.q);
    const int a = s.robot->arm_dofs;
    q.tail(kHandDofs) = s.start.q.tail(kHandDofs) + u * (s.goal.q.tail(kHandDofs) - s.start.q.tail(kHandDofs));
    FramePoses fp;
    forward_kinematics(*s.robot, q, fp);
    (void)a;
    return Vec3(fp.world[static_cast<std::size_t>(find_frame(*s.robot, frame))].apply(s.robot_info.fingertip));
  };
  int rejected_ends = 0, rejected_direct = 0, rejected_ends2 = 0, rejected_s2_j1 = 0;
  for (int t = 0; t < tries; ++t) {
    // Bar A (the one that grows) near the index fingertip of an open-ish hand,
    // bar B (r 25 mm) near the ring finger of a closed-ish hand, both mid-motion.
    const double tm = rng.uniform(0.3, 0.7);
    const Vec3 ca = finger_point(rng.below(2) ? "index_distal" : "index_medial", tm, rng.uniform(-0.2, 0.5)) +
                    Vec3(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03));
    const Vec3 cb = finger_point(rng.below(2) ? "ring_distal" : "ring_medial", tm, rng.uniform(0.5, 1.2)) +
                    Vec3(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03));
    const int axis_a = static_cast<int>(rng.below(3));
    const int axis_b = static_cast<int>(rng.below(3));
    const int axis = axis_a;
    const Vec3 c = ca;
    const double r_big = r2 * rng.uniform(0.8, 1.6);
    nlohmann::json bar = {{"name", "thin_bar"}, {"type", "cylinder"}, {"xyz", {ca.x(), ca.y(), ca.z()}},
                          {"rpy", {axes[axis_a][0], axes[axis_a][1], axes[axis_a][2]}}, {"radius", r1}, {"length", 0.6}};
    nlohmann::json thick = {{"name", "thick_bar"}, {"type", "cylinder"}, {"xyz", {cb.x(), cb.y(), cb.z()}},
                            {"rpy", {axes[axis_b][0], axes[axis_b][1], axes[axis_b][2]}}, {"radius", 0.025}, {"length", 0.6}};
    nlohmann::json j1 = base_json;
    j1["obstacles"].push_back(bar);
    j1["obstacles"].push_back(thick);
    nlohmann::json j2 = base_json;
    bar["radius"] = r_big;
    j2["obstacles"].push_back(bar);
    j2["obstacles"].push_back(thick);
    std::ofstream(out1) << j1.dump(2) << "\n";
    std::ofstream(out2) << j2.dump(2) << "\n";
    // Scenario 2 first (the rarer property): the larger bar blocks j = 1 but not j = 2.
    io::ScenarioFile s2 = io::load_scenario(out2);
    if (!ends_free(s2)) { ++rejected_ends2; continue; }
    const int b1 = solved_count(s2, 1, seeds);
    if (b1 != 0) { ++rejected_s2_j1; continue; }
    const int b2 = solved_count(s2, 2, seeds);
    std::fprintf(stderr, "try %d: axis %d at [%.3f %.3f %.3f]: s2 j=1 0/%d, j<=2 %d/%d", t, axis, c.x(), c.y(), c.z(),
                 seeds, b2, seeds);
    if (b2 != seeds) { std::fprintf(stderr, "\n"); continue; }
    io::ScenarioFile s1 = io::load_scenario(out1);
    if (!ends_free(s1)) { ++rejected_ends; std::fprintf(stderr, ", s1 ends hit\n"); continue; }
    if (!direct_collides(s1)) { ++rejected_direct; std::fprintf(stderr, ", s1 direct free\n"); continue; }
    const int a = solved_count(s1, 1, seeds);
    std::fprintf(stderr, ", s1 j=1 %d/%d\n", a, seeds);
    if (a == seeds) {
      std::printf("found: thin bar axis %d centre %.4f %.4f %.4f r2 %.4f; thick bar axis %d centre %.4f %.4f %.4f\n",
                  axis, c.x(), c.y(), c.z(), r_big, axis_b, cb.x(), cb.y(), cb.z());
      return 0;
    }
  }
  std::printf("nothing found (s2 ends hit %d, s2 j=1 solvable %d, s1 ends hit %d, s1 direct free %d)\n",
              rejected_ends2, rejected_s2_j1, rejected_ends, rejected_direct);
  return 1;
}
