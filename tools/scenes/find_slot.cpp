// find_slot: search a narrow passage for a scenario (docs/SCENARIOS.md): two
// parallel bars forming a slot across the hand's way, somewhere along the
// direct motion, that the palm and the arm pass between (their direct sweep
// stays clear) but the fingers in most postures do not. Each try draws the
// slot in the palm's frame at an arm layer t of the straight line: bars along
// the palm's finger axis (tilted a little), on both sides of the palm's
// thickness, a gap g between their surfaces. A try is kept when
//   1. start and goal stay valid, the arm and palm sweep is clear,
//   2. the direct motion collides,
//   3. at layer t, at most --max-free of the PMD box's hand postures (uniform
//      in W^H, λ-scaled) that are free without the slot are free with it,
//      and at least one is: the passage is narrow in the hand's space,
//   4. FIND PATH solves it for at least --min-rate of --seeds seeds.
//   find_slot BASE.json --out OUT.json --name NAME [--keep NAMES] [--seed S] [--tries N] [--seeds K]
// --keep: the base obstacles to keep (names separated by commas; default all).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "clutter.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "run_planner.hpp"
#include "scene_checks.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  CLI::App app{"Search a narrow slot (two bars) across a scenario's direct motion"};
  std::string base, out, name, keep;
  std::uint64_t seed = 1;
  int tries = 2000, seeds = 10, postures = 400;
  double max_free = 0.15, min_rate = 0.8;
  long max_checks = 400000;
  app.add_option("base", base, "Base scenario")->required();
  app.add_option("--out", out, "Output scenario")->required();
  app.add_option("--name", name, "Output scenario name")->required();
  app.add_option("--keep", keep, "Base obstacles to keep, by name, separated by commas (default: all)");
  app.add_option("--seed", seed, "Seed of the search")->capture_default_str();
  app.add_option("--tries", tries, "Slots drawn")->capture_default_str();
  app.add_option("--seeds", seeds, "Planner seeds per candidate")->capture_default_str();
  app.add_option("--postures", postures, "Hand postures sampled for the narrowness test")->capture_default_str();
  app.add_option("--max-free", max_free, "Largest fraction of free postures kept at the slot")->capture_default_str();
  app.add_option("--min-rate", min_rate, "Smallest FIND PATH success rate kept")->capture_default_str();
  app.add_option("--max-checks", max_checks, "Collision-check budget per planner run")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::string command = "find_slot";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

  try {
    // The base, with only the kept obstacles: written out and loaded back (the
    // output scenario lives beside the base, so its robot reference holds).
    std::ifstream in(base);
    nlohmann::ordered_json base_json = nlohmann::ordered_json::parse(in);
    if (!keep.empty()) {
      nlohmann::ordered_json kept = nlohmann::ordered_json::array();
      for (const auto& o : base_json["obstacles"]) {
        const auto it = o.find("name");
        const std::string n = it != o.end() && it->is_string() ? it->get_ref<const std::string&>() : std::string();
        if (!n.empty() && ("," + keep + ",").find("," + n + ",") != std::string::npos) kept.push_back(o);
      }
      base_json["obstacles"] = kept;
    }
    base_json["name"] = name;
    std::ofstream(out) << base_json.dump(2) << "\n";
    const io::ScenarioFile s = io::load_scenario(out);
    const double to_rad = io::angle_to_rad(s);
    scenes::SceneProbe probe(s);
    if (!probe.start().valid || !probe.goal().valid) throw io::LoadError(base + ": start or goal not valid");
    auto checker = std::make_unique<ConfigChecker>();
    if (checker->init(s.robot.get(), s.scene.get()) != Status::Ok) return 2;
    const PlanningSpace& space = checker->space();
    const int a = space.arm_dims(), h = space.hand_dims();
    const PmdModel& pmd = s.robot->pmd;
    const DofVector& xs = probe.start_x();
    const DofVector& xg = probe.goal_x();
    Rng rng(seed);
    auto scene = std::make_unique<Scene>();
    auto slot_only = std::make_unique<Scene>();
    FramePoses fp;
    const int palm = find_frame(*s.robot, "palm");
    for (int t_i = 0; t_i < tries; ++t_i) {
      const double t = rng.uniform(0.3, 0.7);
      const DofVector x_t = xs + t * (xg - xs);
      DofVector q;
      space.to_joints(x_t, q);
      forward_kinematics(*s.robot, q, fp);
      const Pose& P = fp.world[static_cast<std::size_t>(palm)];
      // The slot's frame: bars along the palm's x (fingers), tilted up to 15 deg
      // about the palm's y; apart along the palm's y (its thickness).
      const Mat3 tilt = Eigen::AngleAxisd(deg_to_rad(rng.uniform(-15, 15)), Vec3::UnitY()).toRotationMatrix() *
                        Eigen::AngleAxisd(deg_to_rad(rng.uniform(-15, 15)), Vec3::UnitZ()).toRotationMatrix();
      const Mat3 R = P.R * tilt;
      const Vec3 along = R.col(0), apart = R.col(1);
      const Vec3 centre = P.apply(Vec3(rng.uniform(0.36, 0.46), rng.uniform(-0.01, 0.02), rng.uniform(-0.02, 0.02)));
      const double gap = rng.uniform(0.095, 0.13), radius = rng.uniform(0.008, 0.02), length = rng.uniform(0.2, 0.35);
      const Mat3 Rbar = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), along).toRotationMatrix();
      const auto bar_a = scenes::cylinder_obstacle("slot_bar_a", centre + (0.5 * gap + radius) * apart, Rbar, radius, length, to_rad);
      const auto bar_b = scenes::cylinder_obstacle("slot_bar_b", centre - (0.5 * gap + radius) * apart, Rbar, radius, length, to_rad);
      *scene = *s.scene;
      scene->obstacles[static_cast<std::size_t>(scene->count++)] = bar_a.obstacle;
      scene->obstacles[static_cast<std::size_t>(scene->count++)] = bar_b.obstacle;
      slot_only->count = 2;
      slot_only->obstacles[0] = bar_a.obstacle;
      slot_only->obstacles[1] = bar_b.obstacle;
      // 1, 2.
      if (!probe.start(scene.get()).valid || !probe.goal(scene.get()).valid) continue;
      if (probe.rigid_direct(scene.get()).collides) continue;
      const scenes::DirectVerdict direct = probe.direct(slot_only.get());
      if (!direct.collides) continue;
      // 3. Narrow at layer t: postures uniform in W^H.
      int free_without = 0, free_with = 0;
      DofVector x = x_t;
      for (int k = 0; k < postures; ++k) {
        PmdVector e(h);
        for (int i = 0; i < h; ++i) e[i] = rng.uniform(-1, 1) * pmd.half_side[i];
        x.segment(a, h) = pmd.mean + pmd.basis * e;
        checker->set_scene(s.scene.get());
        if (!checker->valid(x)) continue;
        ++free_without;
        checker->set_scene(scene.get());
        free_with += checker->valid(x) ? 1 : 0;
      }
      const double frac = free_without > 0 ? static_cast<double>(free_with) / free_without : 0.0;
      std::fprintf(stderr, "try %d: t %.2f gap %.1f mm r %.1f mm: %d/%d postures free (%.3f)\n", t_i, t, gap * 1e3,
                   radius * 1e3, free_with, free_without, frac);
      if (free_with == 0 || frac > max_free) continue;
      // 4. Planners.
      nlohmann::ordered_json j = base_json;
      j["name"] = name;
      j["obstacles"].push_back(bar_a.json);
      j["obstacles"].push_back(bar_b.json);
      std::ofstream(out) << j.dump(2) << "\n";
      const io::ScenarioFile cand = io::load_scenario(out);
      int solved = 0, max_dim = 0;
      for (int k = 1; k <= seeds; ++k) {
        PlannerParams p = cand.params;
        p.seed = static_cast<std::uint64_t>(k);
        p.max_checks = max_checks;
        const io::PlanRun& run = io::run_planner(cand, "pmd", p);
        if (run.result.solved) {
          ++solved;
          max_dim = std::max(max_dim, run.result.dimension);
        }
      }
      const double rate = static_cast<double>(solved) / seeds;
      std::fprintf(stderr, "   FIND PATH: %d/%d solved (largest j %d)\n", solved, seeds, max_dim);
      if (rate < min_rate) continue;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "A narrow passage: two parallel bars (r %.1f mm, %.0f mm long) %.1f mm apart across the hand's way "
                    "at arm layer t = %.2f of the straight line; the palm and the arm pass between them, only %.1f%% of the "
                    "PMD box's free hand postures do there (docs/SCENARIOS.md). Found by: ",
                    radius * 1e3, length * 1e3, gap * 1e3, t, 100.0 * frac);
      j["description"] = std::string(buf) + command + " (try " + std::to_string(t_i) + ").";
      std::ofstream(out) << j.dump(2) << "\n";
      std::printf("found (try %d): %s, %.1f%% of free postures pass at the slot, FIND PATH %d/%d\n", t_i, out.c_str(),
                  100.0 * frac, solved, seeds);
      return 0;
    }
    std::printf("nothing found\n");
    return 1;
  } catch (const io::LoadError& e) {
    std::cerr << "find_slot: " << e.what() << "\n";
    return 2;
  }
}
