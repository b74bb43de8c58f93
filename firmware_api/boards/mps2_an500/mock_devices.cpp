// The SIL mock (sim/MockRobot) as the image's devices. Its RAM goes to an
// output section of its own, .bss.sil_mock (mps2_an500.ld), so that the
// image's size reports it apart: a board has real drivers instead.
#include <new>

#include "handplan/sim/mock_robot.hpp"
#include "image_devices.hpp"

namespace handplan::board {
namespace {

#define HANDPLAN_SIL_MOCK_SECTION __attribute__((section(".bss.sil_mock")))

// Constructed in place at run time, never destroyed.
HANDPLAN_SIL_MOCK_SECTION alignas(sim::MockRobot) unsigned char g_mock_bytes[sizeof(sim::MockRobot)];

}  // namespace

Status make_devices(const RobotModel& robot, const Scene& scene, const double* start, int dof_count,
                    hal::RobotHal* hal, double* period, const char** failed) noexcept {
  sim::MockConfig mc;
  if (const Status st = sim::default_mock_config(robot, &mc); st != Status::Ok) {
    *failed = "sim::default_mock_config";
    return st;
  }
  sim::MockRobot& mock = *new (g_mock_bytes) sim::MockRobot();
  if (const Status st = mock.init(mc, &robot, &scene, start, dof_count); st != Status::Ok) {
    *failed = "sim::MockRobot::init";
    return st;
  }
  *hal = mock.robot_hal();
  *period = mc.period;
  *failed = nullptr;
  return Status::Ok;
}

}  // namespace handplan::board
