// Robot files (handplan-robot/1): DOF, frames, shapes, the hand geometry file
// it names (relative to config/robots/), exemptions, paddings, the PMD block
// and the planner defaults.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  try {
    const std::string path = fuzz::config_dir() + "/robots/fuzz.json";
    io::RobotInfo info;
    (void)io::robot_from_json(io::parse_json_text(fuzz::text_of(data, size), path), path, &info);
  } catch (const io::LoadError&) {
  }
  return 0;
}
