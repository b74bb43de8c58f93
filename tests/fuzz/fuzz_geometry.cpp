// Geometry files (handplan-geometry/1): the convex pieces and their bound
// capsules, added to sah_arm3's arm (its hand_geometry.links).
#include "fuzz_support.hpp"
#include "handplan/geometry/collision_world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  static const nlohmann::json robot_doc = io::read_json_file(fuzz::config_dir() + "/robots/sah_arm3.json");
  static const int arm_shapes = static_cast<int>(robot_doc.at("shapes").size());
  const auto& base = fuzz::committed_robot("sah_arm3");
  try {
    auto robot = std::make_unique<RobotModel>(*base.model);
    robot->shape_count = arm_shapes;  // the arm's shapes come first, the hand's pieces after them
    io::JsonObject links(robot_doc.at("hand_geometry").at("links"), "sah_arm3.json", "hand_geometry.links");
    const std::string path = fuzz::config_dir() + "/robots/fuzz_geometry.json";
    io::add_hand_geometry(io::parse_json_text(fuzz::text_of(data, size), path), path, links, *robot);
  } catch (const io::LoadError&) {
  }
  return 0;
}
