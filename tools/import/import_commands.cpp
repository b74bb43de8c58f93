// handplan import-urdf ROBOT.urdf [--srdf F] [--base L] [--tip L]
//     [--mount-sah LINK --mount-xyz X Y Z --mount-rpy R P Y] [--package-path NAME=DIR]... -o ROBOT.json
// handplan import-moveit --robot ROBOT.json SCENE.yaml REQUEST.yaml -o SCENARIO.json
// Both write their output atomically (a temporary file, loaded back by the
// ordinary loader, then renamed): never a partial file. Exit 0, 2 bad input,
// 3 a capacity of the core (docs/FORMATS.md).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "moveit_import.hpp"
#include "robot_io.hpp"
#include "scenario_io.hpp"
#include "urdf_import.hpp"

namespace handplan::cli {
namespace {

struct UrdfOptions {
  import::UrdfImportOptions o;
  std::vector<double> mount_xyz, mount_rpy;
  std::vector<std::string> packages, joint_values;
  bool quiet = false;
};

bool split_assignment(const std::string& s, std::string& key, std::string& value) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  key = s.substr(0, eq);
  value = s.substr(eq + 1);
  return true;
}

int run_import_urdf(UrdfOptions& u) {
  import::UrdfImportOptions& o = u.o;
  try {
    for (const auto& p : u.packages) {
      std::string k, v;
      if (!split_assignment(p, k, v)) throw import::ImportError("--package-path: expected NAME=DIR, got '" + p + "'");
      o.package_paths[k] = v;
    }
    for (const auto& p : u.joint_values) {
      std::string k, v;
      char* end = nullptr;
      if (!split_assignment(p, k, v)) throw import::ImportError("--joint-value: expected JOINT=VALUE, got '" + p + "'");
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !std::isfinite(x)) throw import::ImportError("--joint-value " + p + ": not a number");
      o.joint_values[k] = x;
    }
    if (!u.mount_xyz.empty()) o.mount_xyz = Vec3(u.mount_xyz[0], u.mount_xyz[1], u.mount_xyz[2]);
    if (!u.mount_rpy.empty()) o.mount_rpy = Vec3(u.mount_rpy[0], u.mount_rpy[1], u.mount_rpy[2]);
    if (o.mount_link.empty() && (!u.mount_xyz.empty() || !u.mount_rpy.empty())) {
      throw import::ImportError("--mount-xyz / --mount-rpy: only with --mount-sah LINK");
    }
    if (o.sah_robot.empty()) o.sah_robot = std::string(HANDPLAN_IMPORT_CONFIG_DIR) + "/robots/sah_tx90.json";
    const import::UrdfImport result = import::import_urdf(o);
    if (!u.quiet) {
      for (const auto& line : result.report) std::cerr << "  " << line << "\n";
    }
    import::write_json_atomically(result.robot, o.output, [&](const std::string& tmp) {
      std::unique_ptr<RobotModel> robot;
      try {
        robot = io::load_robot(tmp);
      } catch (const io::LoadError& e) {
        throw import::ImportError(std::string("the imported robot does not load (a bug of the importer): ") + e.what());
      }
      auto world = std::make_unique<CollisionWorld>();
      Scene empty;
      const Status st = world->init(robot.get(), &empty);
      if (st == Status::CapacityExhausted) {
        throw import::ImportError(o.urdf + ": the robot has more self-collision pairs than kMaxSelfPairs (" +
                                      std::to_string(kMaxSelfPairs) + ") after the allowed pairs",
                                  import::kExitCapacity);
      }
      if (st != Status::Ok) throw import::ImportError(o.urdf + ": the collision world refuses the robot: " + status_name(st));
    });
    std::cout << "wrote " << o.output << ": robot " << result.robot.at("name").get<std::string>() << ", "
              << result.robot.at("arm_dofs").get<int>() << " arm DOF, " << result.robot.at("hand_dofs").get<int>()
              << " hand DOF, " << result.robot.at("frames").size() << " frames, " << result.robot.at("shapes").size()
              << " shapes" << (o.mount_link.empty() ? "" : " (+ the SAH's hulls)") << "\n";
    return kExitOk;
  } catch (const import::ImportError& e) {
    std::cerr << "handplan import-urdf: " << e.what() << "\n";
    return e.exit_code();
  }
}

int run_import_moveit(const import::MoveitImportOptions& o, bool quiet) {
  try {
    const import::MoveitImport result = import::import_moveit(o);
    if (!quiet) {
      for (const auto& line : result.report) std::cerr << "  note: " << line << "\n";
    }
    import::write_json_atomically(result.scenario, o.output, [&](const std::string& tmp) {
      try {
        io::load_scenario(tmp);
      } catch (const io::LoadError& e) {
        throw import::ImportError(std::string("the imported scenario does not load: ") + e.what());
      }
    });
    std::cout << "wrote " << o.output << ": " << result.scenario.at("obstacles").size() << " obstacles\n";
    return kExitOk;
  } catch (const import::ImportError& e) {
    std::cerr << "handplan import-moveit: " << e.what() << "\n";
    return e.exit_code();
  }
}

}  // namespace

void add_import_commands(CLI::App& app) {
  auto u = std::make_shared<UrdfOptions>();
  CLI::App* cmd = app.add_subcommand("import-urdf", "Import a URDF (+ SRDF) robot as a handplan-robot/1 file (docs/URDF.md)");
  cmd->add_option("urdf", u->o.urdf, "The URDF file")->required();
  cmd->add_option("--srdf", u->o.srdf, "The SRDF: disabled collision pairs, the chain group for --tip");
  cmd->add_option("--base", u->o.base, "The base link (the world frame; default: the URDF's root link)");
  cmd->add_option("--tip", u->o.tip, "The planned chain's tip link (default: the SRDF's only chain group's tip)");
  cmd->add_option("--mount-sah", u->o.mount_link, "Mount the SAH at this link, in place of what hangs below it");
  cmd->add_option("--mount-xyz", u->mount_xyz, "The SAH flange frame's position in the mount link (m)")->expected(3);
  cmd->add_option("--mount-rpy", u->mount_rpy, "... and its roll, pitch, yaw (rad)")->expected(3);
  cmd->add_option("--sah-robot", u->o.sah_robot, "The robot file whose 'palm' subtree is the SAH (default: config/robots/sah_tx90.json)");
  cmd->add_option("--package-path", u->packages, "package://NAME/... resolves to DIR/... (NAME=DIR; repeatable)");
  cmd->add_option("--joint-value", u->joint_values, "A joint outside the chain fixed at this value (JOINT=VALUE, rad or m; repeatable)");
  cmd->add_option("--name", u->o.name, "The robot's name (default: the URDF's)");
  cmd->add_option("--tolerance-mm", u->o.tolerance, "Hull fit: the reduced hull's distance before it is grown to contain the mesh (mm)")
      ->transform([](std::string s) { return std::to_string(std::stod(s) * 1e-3); })
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--max-vertices", u->o.max_vertices, "Vertices per hull (4 .. 48)")->check(CLI::Range(4, kMaxHullVertices));
  cmd->add_option("--max-pieces", u->o.max_pieces, "Convex pieces per mesh")->check(CLI::Range(1, kMaxRobotShapes));
  cmd->add_option("--scene-padding", u->o.scene_padding, "The robot's scene padding (m; default 0.002, the SAH's with --mount-sah)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--self-padding", u->o.self_padding, "The robot's self padding (m; default 0, the SAH's with --mount-sah)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--edge-resolution", u->o.edge_resolution, "The planner default (normalized units; default: derived)")
      ->check(CLI::Range(1e-9, 1.0));
  cmd->add_option("-o,--out", u->o.output, "The robot file to write")->required();
  cmd->add_flag("--quiet", u->quiet, "Do not print the import's report");
  cmd->callback([u] { set_exit_code(run_import_urdf(*u)); });

  auto m = std::make_shared<import::MoveitImportOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* mc = app.add_subcommand("import-moveit", "Import a MoveIt planning scene and request as a handplan-scenario/1 file");
  mc->add_option("--robot", m->robot, "The robot file (handplan-robot/1, e.g. from import-urdf)")->required();
  mc->add_option("scene", m->scene, "The PlanningScene YAML")->required();
  mc->add_option("request", m->request, "The MotionPlanRequest YAML")->required();
  mc->add_option("--name", m->name, "The scenario's name (default: the scene file's name)");
  mc->add_option("-o,--out", m->output, "The scenario file to write")->required();
  mc->add_flag("--quiet", *quiet, "Do not print the notes");
  mc->callback([m, quiet] { set_exit_code(run_import_moveit(*m, *quiet)); });
}

}  // namespace handplan::cli
