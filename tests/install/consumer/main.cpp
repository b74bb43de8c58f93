// A downstream project: links the installed libraries and uses one call of
// each of the firmware API and the geometry module.
#include <cstdio>
#include <cstring>
#include <fstream>

#include "handplan/geometry/types.hpp"
#include "handplan/handplan.h"

int main() {
  if (handplan_abi_version() != HANDPLAN_ABI_VERSION) return 1;
  const handplan::Mat3 r = handplan::rpy(0.0, 0.0, handplan::deg_to_rad(90.0));
  if ((r * handplan::Vec3::UnitX() - handplan::Vec3::UnitY()).norm() > 1e-12) return 2;
  std::ifstream robot(std::string(HANDPLAN_DATA_DIR) + "/robots/sah_arm3.json");
  if (!robot) return 3;
  std::printf("handplan %s, ABI %d\n", handplan_version(), handplan_abi_version());
  return 0;
}
