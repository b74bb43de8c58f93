// handplan check SCENARIO [--json]: load and validate a scenario, then report
// whether start and goal are free (with the colliding pair's names if not).
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "contact_text.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "scenario_io.hpp"

namespace handplan::cli {
namespace {

int g_exit_code = kExitOk;

struct CheckOptions {
  std::string scenario;
  bool json = false;
};

int run_check(const CheckOptions& opt) {
  io::ScenarioFile s;
  try {
    s = io::load_scenario(opt.scenario);
  } catch (const io::LoadError& e) {
    std::cerr << "handplan check: " << e.what() << "\n";
    return exit_for_load_error(e);
  }
  for (const auto& [which, cfg] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
    std::string problem = io::range_violation(s, *cfg, which);
    if (problem.empty()) problem = io::pmd_map_violation(s, *cfg, which);
    if (!problem.empty()) {
      std::cerr << "handplan check: " << s.path << ": " << problem << "\n";
      return kExitBadInput;
    }
  }
  auto world = std::make_unique<CollisionWorld>();
  const Status st = world->init(s.robot.get(), s.scene.get());
  if (st != Status::Ok) {
    std::cerr << "handplan check: " << s.path << ": the collision world rejected the robot/scene: " << status_name(st)
              << (st == Status::CapacityExhausted
                      ? " (more than kMaxSelfPairs = " + std::to_string(kMaxSelfPairs) + " self pairs of one kind)"
                      : std::string(" (a frame of the hand not below the hand root?)"))
              << "\n";
    return st == Status::CapacityExhausted ? kExitCapacity : kExitBadInput;
  }
  Contact start_contact, goal_contact;
  const bool start_free = world->config_free(s.start.q, &start_contact);
  const bool goal_free = world->config_free(s.goal.q, &goal_contact);

  if (opt.json) {
    nlohmann::json out;
    out["scenario"] = s.name;
    out["robot"] = s.robot->name.c_str();
    out["obstacles"] = s.scene->count;
    out["start"] = {{"free", start_free}, {"contact", contact_json(*world, start_contact)}};
    out["goal"] = {{"free", goal_free}, {"contact", contact_json(*world, goal_contact)}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "scenario " << s.name << " (" << s.path << "), robot " << s.robot->name.c_str() << ", "
              << s.scene->count << " obstacles\n";
    std::cout << "  start: " << (start_free ? "free" : "in collision: " + contact_text(*world, start_contact)) << "\n";
    std::cout << "  goal:  " << (goal_free ? "free" : "in collision: " + contact_text(*world, goal_contact)) << "\n";
  }
  return start_free && goal_free ? kExitOk : kExitNoPath;
}

}  // namespace

void set_exit_code(int code) { g_exit_code = code; }
int exit_code() { return g_exit_code; }

void add_check_command(CLI::App& app) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("check", "Load and validate a scenario; report whether start and goal are free");
  cmd->add_option("scenario", opt->scenario, "Scenario file (handplan-scenario/1 JSON)")->required();
  cmd->add_flag("--json", opt->json, "Print only JSON on stdout (messages go to stderr)");
  cmd->callback([opt] { set_exit_code(run_check(*opt)); });
}

}  // namespace handplan::cli
