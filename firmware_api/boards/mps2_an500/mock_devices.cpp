// The SIL mock (sim/MockRobot) as the image's devices, sensing the embedded
// scene. Its RAM (the mock and its scene) goes to an output section of its
// own, .bss.sil_mock (image_sections.ld), so that the image's size reports
// it apart: a board has real drivers instead.
#include <new>

#include "embedded_scenario.hpp"
#include "handplan/sim/mock_robot.hpp"
#include "image_devices.hpp"

namespace handplan::board {
namespace {

#define HANDPLAN_SIL_MOCK_SECTION __attribute__((section(".bss.sil_mock")))

// Constructed in place at run time, never destroyed.
HANDPLAN_SIL_MOCK_SECTION alignas(sim::MockRobot) unsigned char g_mock_bytes[sizeof(sim::MockRobot)];
HANDPLAN_SIL_MOCK_SECTION alignas(Scene) unsigned char g_scene_bytes[sizeof(Scene)];
sim::MockRobot* g_mock = nullptr;

}  // namespace

Status make_devices(const RobotModel& robot, const double* start, int dof_count, hal::RobotHal* hal,
                    double* period, const char** failed) noexcept {
  sim::MockConfig mc;
  if (const Status st = sim::default_mock_config(robot, &mc); st != Status::Ok) {
    *failed = "sim::default_mock_config";
    return st;
  }
  Scene& scene = *new (g_scene_bytes) Scene();
  embedded::fill_scene(scene);
  sim::MockRobot& mock = *new (g_mock_bytes) sim::MockRobot();
  if (const Status st = mock.init(mc, &robot, &scene, start, dof_count); st != Status::Ok) {
    *failed = "sim::MockRobot::init";
    return st;
  }
  g_mock = &mock;
  *hal = mock.robot_hal();
  *period = mc.period;
  *failed = nullptr;
  return Status::Ok;
}

bool step_devices() noexcept {
  if (g_mock == nullptr) return false;
  g_mock->step();
  return g_mock->contact_cycle() < 0;
}

}  // namespace handplan::board
