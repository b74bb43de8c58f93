// handplan view SCENARIO [RESULT.json] -o plan.html [--three-dir DIR]: one
// self-contained page that shows the scene and the robot's collision shapes
// and animates the result's path (docs/VIEWER.md).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "result_io.hpp"
#include "view_page.hpp"

namespace handplan::cli {
namespace {

struct ViewOptions {
  std::string scenario;
  std::string result;
  std::string out;
  std::string three_dir;
};

int run_view(const ViewOptions& opt) {
  io::ScenarioFile s;
  view::ViewRequest req;
  try {
    s = io::load_scenario(opt.scenario);
    req.scenario = &s;
    if (!opt.result.empty()) {
      req.path = io::read_result_path(opt.result, s);
      req.has_run = true;
      req.run = view::run_info_from_result(opt.result);
    }
  } catch (const io::LoadError& e) {
    std::cerr << "handplan view: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!opt.result.empty() && req.path.empty()) {
    std::cerr << "handplan view: " << opt.result << ": the path is empty\n";
    return kExitBadInput;
  }
  try {
    const std::string three = view::find_three_dir(opt.three_dir);
    const nlohmann::json data = view::view_data(req);
    view::write_page(opt.out, data, three);
    std::cout << "wrote " << opt.out << ": " << data["frames"]["t"].size() << " frames over " << data["duration"]
              << " s (" << data["timing"].get<std::string>() << " timing)";
    if (data["validation"].is_object() && !data["validation"]["valid"].get<bool>()) {
      std::cout << "; invalid path, first contact shown: " << data["validation"]["reason"].get<std::string>();
    }
    std::cout << "\n";
  } catch (const view::ViewError& e) {
    std::cerr << "handplan view: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const io::LoadError& e) {
    std::cerr << "handplan view: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto opt = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Write a self-contained HTML page that shows the scene and animates a path");
  cmd->add_option("scenario", opt->scenario, "Scenario file (handplan-scenario/1 JSON)")->required();
  cmd->add_option("result", opt->result, "Result JSON (handplan plan --json); without it the page shows start and goal");
  cmd->add_option("-o,--out", opt->out, "The HTML file to write")->required();
  cmd->add_option("--three-dir", opt->three_dir,
                  "The three npm package's folder (default: $HANDPLAN_THREE_DIR, else tools/viewer/node_modules/three)");
  cmd->callback([opt] { set_exit_code(run_view(*opt)); });
}

}  // namespace handplan::cli
