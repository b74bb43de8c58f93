// The C++ side of the firmware API's opaque types: what a handplan_robot and
// a handplan_hal are. The controller's C++ start-up code (or an image's
// generated configuration) fills them; C code only passes pointers along.
#pragma once

#include "handplan/geometry/robot_model.hpp"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/handplan_firmware.h"

struct handplan_robot {
  handplan::RobotModel model;
};

struct handplan_hal {
  handplan::hal::RobotHal devices;
};

static_assert(HANDPLAN_MAX_DOFS == handplan::kMaxDofs, "the C API's DOF bound is the core's");
