// Developer tool: search a bar that blocks every hand posture of SC^1 (the
// line P through the start and goal postures) at some arm layer, for arms
// within ρ of the line, while leaving postures of SC^2 free there: the
// property that makes the paper's scenario 2 (docs/SCENARIOS.md). Each
// candidate that passes the grid test is confirmed with FIND PATH.
//   place_blocking_bar BASE.json --out2 S2.json --out1 S1.json [--tries N] [--seeds K] [--seed S]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>

#include "handplan/planner/hand_motion.hpp"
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
    p.max_checks = 300000;
    const io::PlanRun& run = io::run_planner(s, "pmd", p);
    if (is_error(run.result.status)) return -1;
    solved += run.result.solved ? 1 : 0;
  }
  return solved;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Search a blocking bar for scenario 2"};
  std::string base, out1, out2;
  int tries = 2000, seeds = 10;
  std::uint64_t seed = 1;
  app.add_option("base", base)->required();
  app.add_option("--out1", out1)->required();
  app.add_option("--out2", out2)->required();
  app.add_option("--tries", tries);
  app.add_option("--seeds", seeds);
  app.add_option("--seed", seed);
  CLI11_PARSE(app, argc, argv);

  const nlohmann::json base_json = io::read_json_file(base);
  io::ScenarioFile s = io::load_scenario(base);
  ConfigChecker checker;
  if (checker.init(s.robot.get(), s.scene.get()) != Status::Ok) return 2;
  const PlanningSpace& space = checker.space();
  DofVector xs, xg;
  space.from_joints(s.start.q, xs);
  space.from_joints(s.goal.q, xg);
  const int a = space.arm_dims(), h = space.hand_dims();
  HandMotion hm;
  if (prepare_hand_motion(s.robot->pmd, xs.segment(a, h), xg.segment(a, h), HandMotionOptions{}, hm) != Status::Ok) return 2;
  std::fprintf(stderr, "order:");
  for (int i = 0; i < h; ++i) std::fprintf(stderr, " %d", hm.order[static_cast<std::size_t>(i)]);
  std::fprintf(stderr, "\n");
  auto hand_at = [&](int j, double s0, double s1, PmdVector& glove) {
    PmdVector sv(j), e;
    sv[0] = s0;
    if (j > 1) sv[1] = s1;
    hand_motion_point(hm, j, sv, e);
    hand_motion_glove_of(hm, e, glove);
  };
  const DofVector arm0 = xs.head(a), arm1 = xg.head(a);
  Rng rng(seed);
  Scene scene;
  for (int t = 0; t < tries; ++t) {
    const double tk = rng.uniform(0.3, 0.7);
    const DofVector arm = arm0 + tk * (arm1 - arm0);
    // A point of the hand on P at this layer, as the bar's centre.
    PmdVector g;
    hand_at(1, rng.uniform(), 0.0, g);
    DofVector x(a + h), q;
    x.head(a) = arm;
    x.segment(a, h) = g;
    space.to_joints(x, q);
    FramePoses fp;
    forward_kinematics(*s.robot, q, fp);
    const char* frames[] = {"index_distal", "index_medial", "index_proximal", "middle_distal", "middle_medial", "ring_distal", "ring_medial", "thumb_distal"};
    const Vec3 anchor = fp.world[static_cast<std::size_t>(find_frame(*s.robot, frames[rng.below(8)]))].apply(Vec3(0.01, 0.01, 0));
    Vec3 dir(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    dir.normalize();
    const double r = rng.uniform(0.012, 0.035);
    const Vec3 c = anchor + Vec3(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02));
    scene = *s.scene;
    Obstacle& bar = scene.obstacles[static_cast<std::size_t>(scene.count++)];
    bar.name.assign("thin_bar");
    bar.shape.type = ShapeType::Cylinder;
    bar.shape.radius = r;
    bar.shape.half_length = 0.3;
    bar.shape.local.R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), dir).toRotationMatrix();
    bar.shape.local.t = c;
    checker.set_scene(&scene);
    if (!checker.valid(xs) || !checker.valid(xg)) continue;
    // C1: every posture of P collides at this layer, for arms near it.
    bool all_blocked = true;
    for (int arm_try = 0; arm_try < 10 && all_blocked; ++arm_try) {
      DofVector arm_k = arm;
      if (arm_try > 0) for (int i = 0; i < a; ++i) arm_k[i] += rng.uniform(-0.05, 0.05) / 1.8;
      for (int i = 0; i <= 40 && all_blocked; ++i) {
        hand_at(1, i / 40.0, 0.0, g);
        x.head(a) = arm_k;
        x.segment(a, h) = g;
        Rejection why;
        if (checker.valid(x, &why)) all_blocked = false;
      }
    }
    if (!all_blocked) continue;
    // C2: some posture of SC^2 is free there.
    int free2 = 0;
    for (int i = 0; i <= 20; ++i) {
      for (int k = 0; k <= 20; ++k) {
        hand_at(2, k / 20.0, i / 20.0, g);  // s[0] along ê_1, s[1] along p^2
        x.head(a) = arm;
        x.segment(a, h) = g;
        free2 += checker.valid(x) ? 1 : 0;
      }
    }
    std::fprintf(stderr, "try %d: layer %.2f r %.3f: P blocked, %d/441 of SC^2 free\n", t, tk, r, free2);
    if (free2 < 5) continue;
    // Confirm with the planner.
    nlohmann::json j2 = base_json;
    const Eigen::AngleAxisd aa(bar.shape.local.R);
    // rpy from the rotation (R = Rz Ry Rx).
    const Mat3& R = bar.shape.local.R;
    const double pitch = std::asin(-R(2, 0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    nlohmann::json jb = {{"name", "thin_bar"}, {"type", "cylinder"}, {"xyz", {c.x(), c.y(), c.z()}},
                         {"rpy", {rad_to_deg(roll), rad_to_deg(pitch), rad_to_deg(yaw)}}, {"radius", r}, {"length", 0.6}};
    j2["obstacles"].push_back(jb);
    std::ofstream(out2) << j2.dump(2) << "\n";
    io::ScenarioFile s2 = io::load_scenario(out2);
    const int b1 = solved_count(s2, 1, seeds);
    const int b2 = b1 == 0 ? solved_count(s2, 2, seeds) : -1;
    std::fprintf(stderr, "   planner: j=1 %d/%d, j<=2 %d/%d\n", b1, seeds, b2, seeds);
    if (b1 != 0 || b2 != seeds) continue;
    nlohmann::json j1 = base_json;
    jb["radius"] = 0.010;
    j1["obstacles"].push_back(jb);
    std::ofstream(out1) << j1.dump(2) << "\n";
    io::ScenarioFile s1 = io::load_scenario(out1);
    std::vector<DofVector> line{s1.start.q, s1.goal.q};
    const bool direct_hits = !io::validate_path(*s1.robot, *s1.scene, line, 0.005).valid;
    const int c1 = solved_count(s1, 1, seeds);
    std::fprintf(stderr, "   scenario 1 (r 10 mm): direct collides %d, j=1 %d/%d\n", direct_hits ? 1 : 0, c1, seeds);
    if (direct_hits && c1 == seeds) {
      std::printf("found (try %d): bar centre %.4f %.4f %.4f rpy %.2f %.2f %.2f r2 %.4f\n", t, c.x(), c.y(), c.z(),
                  rad_to_deg(roll), rad_to_deg(pitch), rad_to_deg(yaw), r);
      return 0;
    }
  }
  std::printf("nothing found\n");
  return 1;
}
