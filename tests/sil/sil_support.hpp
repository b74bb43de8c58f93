// Helpers of the SIL suite: the real robot (with or without the generated hand
// geometry), a mock robot on it, commands in configuration order.
#pragma once

#include <unistd.h>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "handplan/hal/robot_hal.hpp"
#include "handplan/sim/mock_robot.hpp"
#include "robot_io.hpp"
#include "test_support.hpp"

namespace handplan::test {

// config/robots/sah_arm3.json. While config/robots/sah_hand_geometry.json is
// not there yet, a copy of the robot file without "hand_geometry" (arm shapes
// only) in a temporary folder.
inline std::unique_ptr<RobotModel> load_test_robot(bool* with_hand_geometry = nullptr) {
  const std::string path = source_dir() + "/config/robots/sah_arm3.json";
  const bool geo = std::filesystem::exists(source_dir() + "/config/robots/sah_hand_geometry.json");
  if (with_hand_geometry != nullptr) *with_hand_geometry = geo;
  if (geo) return io::load_robot(path);
  nlohmann::json j;
  {
    std::ifstream in(path);
    in >> j;
  }
  j.erase("hand_geometry");
  const auto dir = std::filesystem::temp_directory_path() / ("handplan_sil_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto copy = dir / "sah_arm3.json";
  {
    std::ofstream out(copy);
    out << j.dump(2);
  }
  return io::load_robot(copy.string());
}

// A posture at rest, away from the joint limits: arm bent, hand open (thumb
// not opposed, fingers slightly flexed), in radians, configuration order.
inline DofVector rest_posture(const RobotModel& robot) {
  DofVector q(robot.dof_count);
  const double arm[3] = {0.0, deg_to_rad(30.0), deg_to_rad(-45.0)};
  for (int i = 0; i < robot.arm_dofs; ++i) q[i] = i < 3 ? arm[i] : 0.0;
  for (int i = 0; i < kHandDofs; ++i) {
    const int kind = i < 4 ? i : (i - 4) % 3 + 1;  // 0 rotation, 1 abduction, 2 proximal, 3 medial
    q[robot.arm_dofs + i] = kind == 0 ? deg_to_rad(5.0) : kind == 1 ? 0.0 : deg_to_rad(10.0);
  }
  return q;
}

// A mock on the real robot: noise and contact checks off unless asked, no scene.
struct Rig {
  std::unique_ptr<RobotModel> robot;
  std::unique_ptr<Scene> scene;
  std::unique_ptr<sim::MockRobot> mock;
  sim::MockConfig config;
  DofVector start;
};

// Noise off, and no contact checks: the tests of the dynamics move single
// joints far, which can bring the fingers' hulls together; the contact tests
// switch the check on.
inline sim::MockConfig quiet_config(const RobotModel& robot) {
  sim::MockConfig c;
  REQUIRE(sim::default_mock_config(robot, &c) == Status::Ok);
  c.noise = false;
  c.contact_check_every = 0;
  return c;
}

// Builds the rig; `tweak` may change the configuration first.
template <class Tweak>
Rig make_rig(Tweak tweak, const Scene* scene = nullptr) {
  Rig r;
  r.robot = load_test_robot();
  r.config = quiet_config(*r.robot);
  tweak(r.config);
  r.start = rest_posture(*r.robot);
  if (scene != nullptr) r.scene = std::make_unique<Scene>(*scene);
  r.mock = std::make_unique<sim::MockRobot>();
  REQUIRE(r.mock->init(r.config, r.robot.get(), r.scene.get(), r.start.data(), r.robot->dof_count) == Status::Ok);
  return r;
}
inline Rig make_rig() {
  return make_rig([](sim::MockConfig&) {});
}

// Configure and activate both devices.
inline void activate(sim::MockRobot& m) {
  REQUIRE(m.arm().transition(hal::Transition::Configure) == hal::HalStatus::Ok);
  REQUIRE(m.hand().transition(hal::Transition::Configure) == hal::HalStatus::Ok);
  REQUIRE(m.arm().transition(hal::Transition::Activate) == hal::HalStatus::Ok);
  REQUIRE(m.hand().transition(hal::Transition::Activate) == hal::HalStatus::Ok);
}

// Position commands for both devices from a configuration-order vector (the
// feed-forward may be null); heartbeats advance.
inline hal::HalStatus command(sim::MockRobot& m, hal::RobotCommand& cmd, const DofVector& q,
                              const DofVector* qd = nullptr,
                              hal::ControlMode mode = hal::ControlMode::Position) {
  const bool ok = hal::set_robot_command(&cmd, m.arm_joints(), q.data(), qd != nullptr ? qd->data() : nullptr,
                                         static_cast<int>(q.size()), mode);
  REQUIRE(ok);
  const hal::HalStatus a = m.arm().write(&cmd.arm);
  const hal::HalStatus h = m.hand().write(&cmd.hand);
  return hal::worse(a, h);
}

inline DofVector true_q(const sim::MockRobot& m) {
  DofVector q(m.dof_count());
  REQUIRE(m.true_positions(q.data(), m.dof_count()));
  return q;
}

}  // namespace handplan::test
