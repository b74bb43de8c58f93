// The SIL mock's dynamics: step responses within the drive limits, tracking
// of a timed trajectory (joint and Cartesian error, against the planning
// padding), latency in whole cycles, seeded noise, modes, no allocation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/trajectory.hpp"
#include "handplan/sim/mock_robot.hpp"
#include "limits_io.hpp"
#include "sil_support.hpp"
#include "test_support.hpp"

using namespace handplan;
using hal::ControlMode;
using hal::HalStatus;
using sim::Device;

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace {

const sim::ServoParams& params(const sim::MockRobot& m, int dof) {
  const int na = m.arm_joints();
  return dof < na ? m.config().arm.joints[static_cast<std::size_t>(dof)]
                  : m.config().hand.joints[static_cast<std::size_t>(dof - na)];
}
const sim::ServoState& servo(const sim::MockRobot& m, int dof) {
  const int na = m.arm_joints();
  return dof < na ? m.joint(Device::Arm, dof) : m.joint(Device::Hand, dof - na);
}

// The true position of one DOF after each of `cycles` steps, holding `target` as the command.
std::vector<double> step_response(sim::MockRobot& m, const DofVector& target, int dof, int cycles) {
  hal::RobotCommand cmd;
  std::vector<double> x;
  for (int k = 0; k < cycles; ++k) {
    REQUIRE(test::command(m, cmd, target) == HalStatus::Ok);
    m.step();
    x.push_back(servo(m, dof).position);
  }
  return x;
}

}  // namespace

TEST_CASE("servo: a step on every joint is tracked within its velocity, acceleration and effort limits") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  test::activate(m);
  const double dt = m.config().period;
  for (int dof = 0; dof < m.dof_count(); ++dof) {
    CAPTURE(dof);
    const sim::ServoParams& p = params(m, dof);
    const DofVector start = test::true_q(m);
    // Most of the way to the far end of the range.
    const double far = (start[dof] - p.limits.lower > p.limits.upper - start[dof]) ? p.limits.lower : p.limits.upper;
    DofVector target = start;
    target[dof] = start[dof] + 0.8 * (far - start[dof]);
    const double dist = std::fabs(target[dof] - start[dof]);
    const double dir = target[dof] > start[dof] ? 1.0 : -1.0;
    // Time-optimal under v_max, a_max is dist/v + v/a at most; the shaped
    // approach decelerates at half the limit: allow twice that, plus settling.
    const double t_settle = 2.0 * (dist / p.limits.velocity + p.limits.velocity / p.limits.acceleration) + 0.4;
    const int cycles = static_cast<int>(t_settle / dt);
    hal::RobotCommand cmd;
    double v_peak = 0.0;
    double prev_v = servo(m, dof).velocity;
    double overshoot = 0.0;
    for (int k = 0; k < cycles; ++k) {
      REQUIRE(test::command(m, cmd, target) == HalStatus::Ok);
      m.step();
      const sim::ServoState& s = servo(m, dof);
      v_peak = std::max(v_peak, std::fabs(s.velocity));
      CHECK(std::fabs(s.velocity) <= p.limits.velocity * (1.0 + 1e-12));
      CHECK(std::fabs(s.acceleration) <= p.limits.acceleration * (1.0 + 1e-9));
      CHECK(std::fabs(s.velocity - prev_v) / dt <= p.limits.acceleration * (1.0 + 1e-9));
      CHECK(std::fabs(s.effort) <= p.limits.effort * (1.0 + 1e-12));
      CHECK_FALSE(s.hit_stop);
      overshoot = std::max(overshoot, dir * (s.position - target[dof]));
      prev_v = s.velocity;
    }
    const sim::ServoState& s = servo(m, dof);
    CHECK(std::fabs(s.position - target[dof]) < 1e-4);
    CHECK(std::fabs(s.velocity) < 1e-3);
    CHECK(overshoot <= 0.01 * dist);
    // A long step reaches the velocity limit.
    if (dist > 2.0 * p.limits.velocity * p.limits.velocity / p.limits.acceleration) {
      CHECK(v_peak >= 0.99 * p.limits.velocity);
    }
    CHECK(m.drive_faults(Device::Arm) == 0);
    CHECK(m.drive_faults(Device::Hand) == 0);
  }
}

TEST_CASE("servo: a jerk-limited trajectory is tracked closely, the Cartesian error stays far below the scene padding") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  const RobotModel& robot = *rig.robot;
  const MotionLimits limits =
      io::load_limits(test::source_dir() + "/config/robots/sah_arm3_limits.json", robot);
  const int n = robot.dof_count;
  Rng rng(test::sweep_seed(11));
  const int runs = test::sweep_count(3);
  double worst_joint = 0.0;
  double worst_cartesian = 0.0;
  double worst_path = 0.0;
  for (int run = 0; run < runs; ++run) {
    CAPTURE(run);
    REQUIRE(m.init(rig.config, rig.robot.get(), nullptr, rig.start.data(), n) == Status::Ok);
    test::activate(m);
    // Random waypoints inside the inner 80 % of every range.
    std::vector<DofVector> wps{rig.start};
    for (int w = 0; w < 3; ++w) {
      DofVector q(n);
      for (int i = 0; i < n; ++i) {
        const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
        const double span = d.upper - d.lower;
        q[i] = rng.uniform(d.lower + 0.1 * span, d.upper - 0.1 * span);
      }
      wps.push_back(q);
    }
    auto traj = std::make_unique<Trajectory<8>>();
    REQUIRE(traj->compute(wps.data(), wps.size(), limits, m.config().period) == Status::Ok);
    TrajectoryCursor cursor;
    REQUIRE(cursor.start(traj->view(), m.config().period) == Status::Ok);
    // Planned and executed points: every frame origin and the fingertips.
    auto points = [&](const DofVector& q, std::vector<Vec3>& out) {
      FramePoses poses;
      forward_kinematics(robot, q, poses);
      out.clear();
      for (int f = 0; f < robot.frame_count; ++f) {
        const Pose& P = poses.world[static_cast<std::size_t>(f)];
        out.push_back(P.t);
        const std::string name = robot.frames[static_cast<std::size_t>(f)].name.c_str();
        if (name.size() > 7 && name.compare(name.size() - 7, 7, "_distal") == 0) {
          out.push_back(P.apply(Vec3(0.0, 0.0295, 0.0)));
        }
      }
    };
    std::vector<std::vector<Vec3>> planned;
    std::vector<std::vector<Vec3>> executed;
    std::vector<Vec3> pts;
    hal::RobotCommand cmd;
    TrajectorySample s;
    Status st = Status::InProgress;
    while (st == Status::InProgress) {
      st = cursor.next(&s);
      REQUIRE(test::command(m, cmd, s.position, &s.velocity) == HalStatus::Ok);
      points(s.position, pts);
      planned.push_back(pts);
      m.step();
      // The command of cycle k acts over [t_k, t_k + dt]: compare with the plan at t_k + dt.
      TrajectorySample next;
      REQUIRE(traj->evaluate(s.time + m.config().period, &next) == Status::Ok);
      const DofVector q = test::true_q(m);
      worst_joint = std::max(worst_joint, (q - next.position).cwiseAbs().maxCoeff());
      points(q, pts);
      executed.push_back(pts);
    }
    REQUIRE(st == Status::Ok);
    // Cartesian: the same instant, and the nearest planned instant (how far
    // the executed body gets from the planned path, whatever the timing).
    for (std::size_t k = 0; k + 1 < planned.size(); ++k) {
      auto dist = [&](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
        double d = 0.0;
        for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
        return d;
      };
      worst_cartesian = std::max(worst_cartesian, dist(executed[k], planned[k + 1]));
      double best = 1e9;
      const std::size_t lo = k >= 50 ? k - 50 : 0;
      const std::size_t hi = std::min(planned.size() - 1, k + 50);
      for (std::size_t i = lo; i <= hi; ++i) best = std::min(best, dist(executed[k], planned[i]));
      worst_path = std::max(worst_path, best);
    }
    CHECK(m.drive_faults(Device::Arm) == 0);
    CHECK(m.drive_faults(Device::Hand) == 0);
  }
  MESSAGE("tracking: worst joint error " << worst_joint << " rad; worst Cartesian error (same instant) "
                                         << worst_cartesian * 1e3 << " mm; worst distance from the planned path "
                                         << worst_path * 1e3 << " mm; scene padding " << robot.scene_padding * 1e3
                                         << " mm");
  CHECK(worst_joint < 2e-3);
  CHECK(worst_path <= worst_cartesian);
  CHECK(worst_cartesian < 0.2 * robot.scene_padding);
}

TEST_CASE("latency: a command latency of N cycles delays the response by exactly N cycles") {
  const int dof = 1;
  std::vector<double> reference;
  for (int latency : {0, 1, 2, 5, 13, sim::kMaxLatencyCycles}) {
    CAPTURE(latency);
    auto rig = test::make_rig([&](sim::MockConfig& c) {
      c.arm.command_latency = latency;
      c.hand.command_latency = latency;
    });
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    DofVector target = rig.start;
    target[dof] += 0.3;
    target[m.arm_joints() + 6] += 0.3;
    const std::vector<double> x = step_response(m, target, dof, 400);
    if (latency == 0) {
      reference = x;
      CHECK(x[0] != rig.start[dof]);  // moves in the first step
      continue;
    }
    for (int k = 0; k < latency; ++k) CHECK(x[static_cast<std::size_t>(k)] == rig.start[dof]);
    for (std::size_t k = static_cast<std::size_t>(latency); k < x.size(); ++k) {
      CHECK(x[k] == reference[k - static_cast<std::size_t>(latency)]);
    }
  }
  CHECK(reference.size() == 400);
}

TEST_CASE("latency: a state latency of N cycles returns the measurement of N cycles ago") {
  for (int latency : {0, 1, 4, 9}) {
    CAPTURE(latency);
    auto rig = test::make_rig([&](sim::MockConfig& c) {
      c.arm.state_latency = latency;
      c.hand.state_latency = latency;
    });
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    DofVector target = rig.start;
    target[0] += 0.2;
    target[m.arm_joints() + 2] += 0.2;
    std::vector<DofVector> truth{test::true_q(m)};
    hal::RobotCommand cmd;
    for (int k = 0; k < 60; ++k) {
      REQUIRE(test::command(m, cmd, target) == HalStatus::Ok);
      m.step();
      truth.push_back(test::true_q(m));
      hal::ArmState as;
      hal::HandState hs;
      REQUIRE(m.arm().read(&as) == HalStatus::Ok);
      REQUIRE(m.hand().read(&hs) == HalStatus::Ok);
      const std::int64_t c = m.clock().cycles();
      const std::int64_t want = std::max<std::int64_t>(0, c - latency);
      CHECK(static_cast<std::int64_t>(as.device.stamp) == want);
      CHECK(static_cast<std::int64_t>(hs.device.stamp) == want);
      const DofVector& q = truth[static_cast<std::size_t>(want)];
      CHECK(as.joints[0].position == q[0]);
      CHECK(hs.joints[2].position == q[m.arm_joints() + 2]);
    }
  }
}

TEST_CASE("noise: seeded and deterministic, with the configured spread, off means the truth") {
  auto run = [](std::uint64_t seed, bool noise, std::vector<double>& pos, std::vector<double>& truth) {
    auto rig = test::make_rig([&](sim::MockConfig& c) {
      c.noise = noise;
      c.noise_seed = seed;
    });
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    hal::RobotCommand cmd;
    pos.clear();
    truth.clear();
    for (int k = 0; k < 4000; ++k) {
      REQUIRE(test::command(m, cmd, rig.start) == HalStatus::Ok);
      m.step();
      hal::ArmState as;
      hal::HandState hs;
      REQUIRE(m.arm().read(&as) == HalStatus::Ok);
      REQUIRE(m.hand().read(&hs) == HalStatus::Ok);
      pos.push_back(as.joints[1].position);
      pos.push_back(hs.joints[5].position);
      truth.push_back(m.joint(Device::Arm, 1).position);
      truth.push_back(m.joint(Device::Hand, 5).position);
    }
    return m.config().arm.joints[1].position_noise;
  };
  std::vector<double> a, b, c, off, ta, tb, tc, toff;
  const std::uint64_t seed = test::sweep_seed(5);
  const double sigma = run(seed, true, a, ta);
  run(seed, true, b, tb);
  run(seed + 1, true, c, tc);
  run(seed, false, off, toff);
  CHECK(a == b);
  CHECK(a != c);
  CHECK(off == toff);
  // Arm joint 1: reading minus truth has mean ~0 and standard deviation ~sigma
  // (the servo runs on the true position, so the truth barely moves).
  double sum = 0.0, sq = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < a.size(); k += 2) {
    const double e = a[k] - ta[k];
    sum += e;
    sq += e * e;
    ++count;
  }
  const double mean = sum / count;
  const double sd = std::sqrt(sq / count - mean * mean);
  CHECK(std::fabs(mean) < 4.0 * sigma / std::sqrt(static_cast<double>(count)));
  CHECK(sd > 0.9 * sigma);
  CHECK(sd < 1.1 * sigma);
}

TEST_CASE("modes: impedance is softer than position, a disabled finger holds and reports off") {
  auto response = [](ControlMode mode, bool disable_index, double* index_move) {
    auto rig = test::make_rig();
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    const int na = m.arm_joints();
    const int prox = hal::finger_first_dof(hal::Finger::Middle) + 1;
    const int index_prox = hal::finger_first_dof(hal::Finger::Index) + 1;
    DofVector target = rig.start;
    target[na + prox] += 0.02;
    target[na + index_prox] += 0.02;
    hal::RobotCommand cmd;
    for (int k = 0; k < 60; ++k) {
      REQUIRE(hal::set_robot_command(&cmd, na, target.data(), nullptr, static_cast<int>(target.size()),
                                     ControlMode::Position));
      hal::set_finger(cmd.hand, hal::Finger::Middle, true, mode);
      if (disable_index) cmd.hand.finger_enabled[static_cast<std::size_t>(hal::Finger::Index)] = false;
      REQUIRE(m.arm().write(&cmd.arm) == HalStatus::Ok);
      REQUIRE(m.hand().write(&cmd.hand) == HalStatus::Ok);
      m.step();
    }
    hal::HandState hs;
    REQUIRE(m.hand().read(&hs) == HalStatus::Ok);
    CHECK(hs.fingers[static_cast<std::size_t>(hal::Finger::Middle)].mode == mode);
    CHECK(hs.fingers[static_cast<std::size_t>(hal::Finger::Index)].enabled == !disable_index);
    if (disable_index) CHECK(hs.fingers[static_cast<std::size_t>(hal::Finger::Index)].mode == ControlMode::Off);
    *index_move = std::fabs(m.joint(Device::Hand, index_prox).position - rig.start[na + index_prox]);
    return std::fabs(target[na + prox] - m.joint(Device::Hand, prox).position);
  };
  double moved_enabled = 0.0, moved_disabled = 0.0;
  const double err_position = response(ControlMode::Position, false, &moved_enabled);
  const double err_impedance = response(ControlMode::Impedance, true, &moved_disabled);
  CHECK(err_position < 0.1 * 0.02);
  CHECK(err_impedance > 2.0 * err_position);
  CHECK(moved_enabled > 0.9 * 0.02);
  CHECK(moved_disabled == 0.0);
}

TEST_CASE("no allocation in read, write and step (contact checks included)") {
  REQUIRE(test::allocation_counting_available());
  Scene scene;
  scene.count = 1;
  scene.obstacles[0].shape.type = ShapeType::Sphere;
  scene.obstacles[0].shape.radius = 0.05;
  scene.obstacles[0].shape.local.t = Vec3(0.0, -0.5, 0.1);
  auto rig = test::make_rig(
      [](sim::MockConfig& c) {
        c.noise = true;
        c.contact_check_every = 1;
      },
      &scene);
  sim::MockRobot& m = *rig.mock;
  hal::RobotHal hal = m.robot_hal();
  REQUIRE(hal::robot_transition(hal, hal::Transition::Configure) == HalStatus::Ok);
  REQUIRE(hal::robot_transition(hal, hal::Transition::Activate) == HalStatus::Ok);
  hal::RobotState st;
  hal::RobotCommand cmd;
  DofVector q = rig.start;
  long allocations = 0;
  {
    test::CountAllocations count;
    for (int k = 0; k < 300; ++k) {
      (void)hal::robot_read(hal, &st);
      q[0] = rig.start[0] + 0.1 * std::sin(0.01 * k);
      hal::set_robot_command(&cmd, m.arm_joints(), q.data(), nullptr, static_cast<int>(q.size()),
                             ControlMode::Position);
      (void)hal::robot_write(hal, &cmd);
      m.step();
    }
    allocations = count.count();
  }
  CHECK(allocations == 0);
  CHECK(m.contact_checks() == 300);
  CHECK(m.contact_cycle() < 0);
}
