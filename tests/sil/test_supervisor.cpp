// The tick's supervisor on its own (handplan/firmware/supervisor.hpp): each
// fault bit's code, the order of causes, the following-error count, at rest,
// and the state decisions, each rule also against a plain re-statement of it
// on seeded random readings (--sweep-count, --sweep-seed).
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/firmware/supervisor.hpp"
#include "handplan/handplan.h"
#include "test_support.hpp"

namespace supervisor_test {

namespace fw = handplan::firmware;
namespace hal = handplan::hal;

constexpr int kArm = 3;  // within every build's kMaxArmJoints
constexpr int kDofs = kArm + handplan::kHandDofs;

const std::array<hal::Fault, 11> kEveryFault = {
    hal::Fault::CommLost,    hal::Fault::Watchdog,        hal::Fault::Stall,       hal::Fault::EncoderJump,
    hal::Fault::OverCurrent, hal::Fault::OverTemperature, hal::Fault::DriverReset, hal::Fault::EStop,
    hal::Fault::Contact,     hal::Fault::InvalidCommand,  hal::Fault::PositionLimit};

// A healthy reading: both devices replied, no fault, finite values.
fw::Reading healthy_reading() {
  fw::Reading r;
  r.arm_dofs = kArm;
  r.dofs = kDofs;
  r.devices.arm.joint_count = kArm;
  return r;
}

// Sets `f` on configuration joint `joint` and its device.
void set_fault(fw::Reading& r, int joint, hal::Fault f) {
  const hal::FaultFlags b = hal::bit(f);
  if (joint < kArm) {
    r.devices.arm.joints[static_cast<std::size_t>(joint)].faults |= b;
    r.devices.arm.device.faults |= b;
  } else {
    r.devices.hand.joints[static_cast<std::size_t>(joint - kArm)].faults |= b;
    r.devices.hand.device.faults |= b;
  }
}

// The API code whose name is "fault_" + the HAL fault's name (status_names.cpp).
int code_named_after(hal::FaultFlags bit) {
  const std::string wanted = std::string("fault_") + hal::fault_name(static_cast<hal::Fault>(bit));
  for (int code = -100; code <= 0; ++code) {
    if (wanted == handplan_status_name(code)) return code;
  }
  return 1;  // no such code
}

// ---- the rules, stated plainly ------------------------------------------------

struct Expected {
  int code = HANDPLAN_OK;
  int joint = -1;
};

int first_joint_with(const fw::Reading& r, hal::FaultFlags b) {
  for (int j = 0; j < r.devices.arm.joint_count; ++j) {
    if (r.devices.arm.joints[static_cast<std::size_t>(j)].faults & b) return j;
  }
  for (int j = 0; j < handplan::kHandDofs; ++j) {
    if (r.devices.hand.joints[static_cast<std::size_t>(j)].faults & b) return kArm + j;
  }
  return -1;
}

Expected expected_fault(const fw::Reading& r, const fw::Liveness& live) {
  const hal::FaultFlags flags = r.devices.arm.device.faults | r.devices.hand.device.faults;
  if (r.status == hal::HalStatus::EStop || r.devices.estop || (flags & hal::bit(hal::Fault::EStop))) {
    return {HANDPLAN_FAULT_ESTOP, -1};
  }
  for (int b = 0; b < 32; ++b) {  // bits 0..15 are latched, 16..31 rejected commands: lowest first
    const hal::FaultFlags one = hal::FaultFlags{1} << b;
    if (flags & one) return {code_named_after(one), first_joint_with(r, one)};
  }
  if (r.status == hal::HalStatus::DriverFault || r.status == hal::HalStatus::WrongState ||
      r.status == hal::HalStatus::InvalidArgument) {
    return {HANDPLAN_ERR_HAL, -1};
  }
  if (!live.arm_alive || !live.hand_alive) return {HANDPLAN_FAULT_HEARTBEAT, -1};
  for (int i = 0; i < r.dofs; ++i) {
    if (std::isnan(r.q[static_cast<std::size_t>(i)]) || std::isinf(r.q[static_cast<std::size_t>(i)]) ||
        std::isnan(r.qd[static_cast<std::size_t>(i)]) || std::isinf(r.qd[static_cast<std::size_t>(i)])) {
      return {HANDPLAN_FAULT_BAD_MEASUREMENT, i};
    }
  }
  return {};
}

bool expected_at_rest(const fw::Reading& r, const fw::Liveness& live, double rest_velocity) {
  for (int i = 0; i < r.dofs; ++i) {
    const bool device_fresh = i < r.arm_dofs ? live.arm_fresh : live.hand_fresh;
    if (!device_fresh) continue;
    const double v = r.qd[static_cast<std::size_t>(i)];
    if (v > rest_velocity || v < -rest_velocity) return false;
  }
  return true;
}

constexpr std::array<hal::HalStatus, 8> kEveryHalStatus = {
    hal::HalStatus::Ok,           hal::HalStatus::NoReply,    hal::HalStatus::InvalidArgument,
    hal::HalStatus::WrongState,   hal::HalStatus::InvalidCommand, hal::HalStatus::OutOfLimits,
    hal::HalStatus::DriverFault,  hal::HalStatus::EStop};

// A random reading: each cause present with a small probability, so that
// readings with none, one and several causes all occur.
fw::Reading random_reading(std::mt19937_64& rng, fw::Liveness& live) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> joint(0, kDofs - 1);
  std::uniform_int_distribution<std::size_t> fault(0, kEveryFault.size() - 1);
  std::uniform_int_distribution<std::size_t> status(0, kEveryHalStatus.size() - 1);
  fw::Reading r = healthy_reading();
  r.status = unit(rng) < 0.3 ? kEveryHalStatus[status(rng)] : hal::HalStatus::Ok;
  r.devices.estop = unit(rng) < 0.05;
  const int faults = unit(rng) < 0.5 ? 0 : 1 + static_cast<int>(unit(rng) * 3.0);
  for (int k = 0; k < faults; ++k) {
    if (unit(rng) < 0.2) {  // a device-wide cause that names no joint
      (unit(rng) < 0.5 ? r.devices.arm.device.faults : r.devices.hand.device.faults) |= hal::bit(kEveryFault[fault(rng)]);
    } else {
      set_fault(r, joint(rng), kEveryFault[fault(rng)]);
    }
  }
  for (int i = 0; i < kDofs; ++i) {
    r.q[static_cast<std::size_t>(i)] = unit(rng) * 2.0 - 1.0;
    r.qd[static_cast<std::size_t>(i)] = (unit(rng) * 2.0 - 1.0) * 0.06;
  }
  if (unit(rng) < 0.15) {
    const double bad = unit(rng) < 0.5 ? std::numeric_limits<double>::quiet_NaN() : HUGE_VAL;
    (unit(rng) < 0.5 ? r.q : r.qd)[static_cast<std::size_t>(joint(rng))] = bad;
  }
  live.arm_alive = unit(rng) > 0.1;
  live.hand_alive = unit(rng) > 0.1;
  live.arm_fresh = unit(rng) > 0.2;
  live.hand_fresh = unit(rng) > 0.2;
  return r;
}

// The test cases stand in the namespace too: the suite is a unity build, and
// its other files' helpers must not meet these.

TEST_CASE("supervisor: each fault bit maps to its own status") {
  std::set<int> codes;
  for (const hal::Fault f : kEveryFault) {
    CAPTURE(hal::fault_name(f));
    const handplan_status code = fw::code_of_fault_bit(hal::bit(f));
    CHECK(code == code_named_after(hal::bit(f)));
    CHECK(code != HANDPLAN_ERR_HAL);
    codes.insert(code);
    // Found on the joint that carries it, arm or hand.
    for (const int joint : {0, kArm - 1, kArm, kDofs - 1}) {
      fw::Reading r = healthy_reading();
      set_fault(r, joint, f);
      const fw::FaultReport report = fw::detect_fault(r, fw::Liveness{});
      CHECK(report.code == code);
      CHECK(report.flags == hal::bit(f));
      CHECK(report.joint == (f == hal::Fault::EStop ? -1 : joint));
    }
  }
  CHECK(codes.size() == kEveryFault.size());
  CHECK(fw::code_of_fault_bit(0) == HANDPLAN_ERR_HAL);
  CHECK(fw::code_of_fault_bit(hal::bit(hal::Fault::Stall) | hal::bit(hal::Fault::OverCurrent)) == HANDPLAN_ERR_HAL);
  CHECK(fw::detect_fault(healthy_reading(), fw::Liveness{}).code == HANDPLAN_OK);
}

TEST_CASE("supervisor: the first cause wins") {
  // The causes in their order; each pair present at once reports the earlier.
  using Apply = void (*)(fw::Reading&, fw::Liveness&);
  struct Cause {
    const char* name;
    Apply apply;
    int code;
  };
  const std::vector<Cause> causes = {
      {"estop", [](fw::Reading& r, fw::Liveness&) { r.devices.estop = true; }, HANDPLAN_FAULT_ESTOP},
      {"stall", [](fw::Reading& r, fw::Liveness&) { set_fault(r, 5, hal::Fault::Stall); }, HANDPLAN_FAULT_STALL},
      {"over_current", [](fw::Reading& r, fw::Liveness&) { set_fault(r, 1, hal::Fault::OverCurrent); },
       HANDPLAN_FAULT_OVER_CURRENT},
      {"invalid_command", [](fw::Reading& r, fw::Liveness&) { set_fault(r, 2, hal::Fault::InvalidCommand); },
       HANDPLAN_FAULT_INVALID_COMMAND},
      {"position_limit", [](fw::Reading& r, fw::Liveness&) { set_fault(r, 0, hal::Fault::PositionLimit); },
       HANDPLAN_FAULT_POSITION_LIMIT},
      {"wrong_state", [](fw::Reading& r, fw::Liveness&) { r.status = hal::HalStatus::WrongState; }, HANDPLAN_ERR_HAL},
      {"heartbeat", [](fw::Reading&, fw::Liveness& l) { l.hand_alive = false; }, HANDPLAN_FAULT_HEARTBEAT},
      {"nan", [](fw::Reading& r, fw::Liveness&) { r.qd[7] = std::numeric_limits<double>::quiet_NaN(); },
       HANDPLAN_FAULT_BAD_MEASUREMENT},
  };
  for (std::size_t i = 0; i < causes.size(); ++i) {
    for (std::size_t j = i; j < causes.size(); ++j) {
      CAPTURE(causes[i].name);
      CAPTURE(causes[j].name);
      fw::Reading r = healthy_reading();
      fw::Liveness live;
      causes[j].apply(r, live);
      causes[i].apply(r, live);
      CHECK(fw::detect_fault(r, live).code == causes[i].code);
    }
  }
  SUBCASE("the lowest latched bit names its joint") {
    fw::Reading r = healthy_reading();
    set_fault(r, 9, hal::Fault::OverCurrent);
    set_fault(r, 4, hal::Fault::Stall);
    set_fault(r, 12, hal::Fault::Stall);
    const fw::FaultReport report = fw::detect_fault(r, fw::Liveness{});
    CHECK(report.code == HANDPLAN_FAULT_STALL);
    CHECK(report.joint == 4);
    CHECK(report.flags == (hal::bit(hal::Fault::Stall) | hal::bit(hal::Fault::OverCurrent)));
  }
  SUBCASE("a bad measurement names its joint") {
    fw::Reading r = healthy_reading();
    r.q[11] = -HUGE_VAL;
    const fw::FaultReport report = fw::detect_fault(r, fw::Liveness{});
    CHECK(report.code == HANDPLAN_FAULT_BAD_MEASUREMENT);
    CHECK(report.joint == 11);
  }
  SUBCASE("no reply alone is no fault") {
    fw::Reading r = healthy_reading();
    r.status = hal::HalStatus::NoReply;
    CHECK(fw::detect_fault(r, fw::Liveness{}).code == HANDPLAN_OK);
  }
}

TEST_CASE("supervisor: the following error faults after N consecutive cycles, not N - 1") {
  fw::SupervisorLimits limits;
  limits.following_error_limit = 0.02;
  limits.rest_velocity = 0.03;
  for (const int n : {1, 2, 3, 7}) {
    CAPTURE(n);
    limits.following_error_cycles = n;
    fw::Reading r = healthy_reading();
    std::array<double, handplan::kMaxDofs> commanded{};
    commanded[6] = 0.025;  // joint 6 lags by 25 mrad, joint 2 by 21 mrad
    commanded[2] = -0.021;
    int count = 0;
    for (int cycle = 1; cycle < n; ++cycle) {
      const fw::Supervision s = fw::supervise(r, fw::Liveness{}, &commanded, true, count, limits);
      CHECK(s.fault.code == HANDPLAN_OK);
      CHECK(s.over_limit_cycles == cycle);
      CHECK(s.following.joint == 6);
      CHECK(s.following.error == doctest::Approx(0.025));
      count = s.over_limit_cycles;
    }
    // One tick under the limit starts the count again.
    std::array<double, handplan::kMaxDofs> close{};
    close[6] = 0.019;
    const fw::Supervision reset = fw::supervise(r, fw::Liveness{}, &close, true, count, limits);
    CHECK(reset.fault.code == HANDPLAN_OK);
    CHECK(reset.over_limit_cycles == 0);
    count = 0;
    for (int cycle = 1; cycle < n; ++cycle) count = fw::supervise(r, fw::Liveness{}, &commanded, true, count, limits).over_limit_cycles;
    const fw::Supervision last = fw::supervise(r, fw::Liveness{}, &commanded, true, count, limits);
    CHECK(last.fault.code == HANDPLAN_FAULT_FOLLOWING_ERROR);
    CHECK(last.fault.joint == 6);
    CHECK(last.over_limit_cycles == n);
  }
  SUBCASE("not watched (holding, or a fault active): the count stands still") {
    limits.following_error_cycles = 2;
    std::array<double, handplan::kMaxDofs> commanded{};
    commanded[0] = 1.0;
    const fw::Supervision s = fw::supervise(healthy_reading(), fw::Liveness{}, &commanded, false, 1, limits);
    CHECK(s.fault.code == HANDPLAN_OK);
    CHECK(s.over_limit_cycles == 1);
    CHECK(s.following.error == doctest::Approx(1.0));  // measured all the same
  }
  SUBCASE("a reading's fault comes first and leaves the count") {
    limits.following_error_cycles = 1;
    std::array<double, handplan::kMaxDofs> commanded{};
    commanded[0] = 1.0;
    fw::Reading r = healthy_reading();
    set_fault(r, 3, hal::Fault::EncoderJump);
    const fw::Supervision s = fw::supervise(r, fw::Liveness{}, &commanded, true, 0, limits);
    CHECK(s.fault.code == HANDPLAN_FAULT_ENCODER_JUMP);
    CHECK(s.over_limit_cycles == 0);
  }
  SUBCASE("nothing commanded yet: no following error") {
    limits.following_error_cycles = 1;
    const fw::Supervision s = fw::supervise(healthy_reading(), fw::Liveness{}, nullptr, true, 0, limits);
    CHECK(s.fault.code == HANDPLAN_OK);
    CHECK(s.following.joint == -1);
    CHECK(s.following.error == 0.0);
  }
}

TEST_CASE("supervisor: at rest needs every fresh joint under the rest velocity") {
  const double rest = 0.03;
  fw::Reading r = healthy_reading();
  for (int i = 0; i < kDofs; ++i) r.qd[static_cast<std::size_t>(i)] = (i % 2 == 0 ? 1.0 : -1.0) * 0.029;
  CHECK(fw::at_rest(r, fw::Liveness{}, rest));
  for (const int joint : {0, kArm - 1, kArm, kDofs - 1}) {
    for (const double v : {0.031, -0.031}) {
      CAPTURE(joint);
      CAPTURE(v);
      fw::Reading moving = r;
      moving.qd[static_cast<std::size_t>(joint)] = v;
      CHECK_FALSE(fw::at_rest(moving, fw::Liveness{}, rest));
      // A silent device's joints say nothing of now.
      fw::Liveness silent;
      (joint < kArm ? silent.arm_fresh : silent.hand_fresh) = false;
      CHECK(fw::at_rest(moving, silent, rest));
      fw::Liveness other_silent;
      (joint < kArm ? other_silent.hand_fresh : other_silent.arm_fresh) = false;
      CHECK_FALSE(fw::at_rest(moving, other_silent, rest));
    }
  }
}

TEST_CASE("supervisor: heartbeats expire after their timeout, fresh only on a new counter") {
  fw::Heartbeats beats{hal::HeartbeatMonitor(3), hal::HeartbeatMonitor(3)};
  hal::RobotState devices;
  devices.arm.device.heartbeat = 1;
  devices.hand.device.heartbeat = 1;
  fw::Liveness live = fw::watch_heartbeats(beats, devices);
  CHECK(live.arm_fresh);
  CHECK(live.hand_fresh);
  devices.hand_status = hal::HalStatus::NoReply;  // the hand falls silent, the arm keeps counting
  for (int cycle = 1; cycle <= 3; ++cycle) {
    CAPTURE(cycle);
    devices.arm.device.heartbeat += 1;
    live = fw::watch_heartbeats(beats, devices);
    CHECK(live.arm_alive);
    CHECK(live.arm_fresh);
    CHECK_FALSE(live.hand_fresh);
    CHECK(live.hand_alive == (cycle < 3));
  }
  // A device in fault still reports its counter; one that stopped counting expires too.
  devices.arm_status = hal::HalStatus::DriverFault;
  for (int cycle = 1; cycle <= 3; ++cycle) live = fw::watch_heartbeats(beats, devices);
  CHECK_FALSE(live.arm_alive);
}

TEST_CASE("supervisor: entering a fault brakes a motion, holds a held robot") {
  fw::MotionState following;
  following.state = HANDPLAN_STATE_EXECUTING;
  following.motion = fw::Motion::Follow;
  following.stop_requested = true;
  const fw::FaultEntry a = fw::enter_fault(following, HANDPLAN_FAULT_STALL);
  CHECK(a.brake);
  CHECK(a.next.motion == fw::Motion::Stop);
  CHECK(a.next.state == HANDPLAN_STATE_STOPPING);
  CHECK(a.next.fault == HANDPLAN_FAULT_STALL);
  CHECK_FALSE(a.next.stop_requested);

  fw::MotionState holding;
  const fw::FaultEntry b = fw::enter_fault(holding, HANDPLAN_FAULT_ESTOP);
  CHECK_FALSE(b.brake);
  CHECK(b.next.motion == fw::Motion::Hold);
  CHECK(b.next.state == HANDPLAN_STATE_STOPPING);

  fw::MotionState stopping = following;
  stopping.motion = fw::Motion::Stop;  // the caller's stop already brakes
  const fw::FaultEntry c = fw::enter_fault(stopping, HANDPLAN_FAULT_COMM_LOST);
  CHECK_FALSE(c.brake);
  CHECK(c.next.motion == fw::Motion::Stop);
}

TEST_CASE("supervisor: a tick settles in idle or faulted only at rest") {
  fw::MotionState s;
  s.state = HANDPLAN_STATE_EXECUTING;
  s.motion = fw::Motion::Follow;
  SUBCASE("the trajectory is not over") {
    s.trajectory_done = false;
    const fw::Settled out = fw::settle(s, true);
    CHECK(out.result == HANDPLAN_IN_PROGRESS);
    CHECK_FALSE(out.rested);
    CHECK(out.next.state == HANDPLAN_STATE_EXECUTING);
  }
  SUBCASE("over, still moving") {
    s.trajectory_done = true;
    const fw::Settled out = fw::settle(s, false);
    CHECK(out.result == HANDPLAN_IN_PROGRESS);
    CHECK_FALSE(out.rested);
  }
  SUBCASE("the goal, at rest") {
    s.trajectory_done = true;
    const fw::Settled out = fw::settle(s, true);
    CHECK(out.result == HANDPLAN_OK);
    CHECK(out.rested);
    CHECK(out.next.state == HANDPLAN_STATE_IDLE);
    CHECK(out.next.motion == fw::Motion::Hold);
  }
  SUBCASE("the caller's stop, at rest") {
    s.state = HANDPLAN_STATE_STOPPING;
    s.motion = fw::Motion::Stop;
    s.stop_requested = true;
    s.trajectory_done = true;
    const fw::Settled out = fw::settle(s, true);
    CHECK(out.result == HANDPLAN_STOPPED);
    CHECK(out.rested);
    CHECK(out.next.state == HANDPLAN_STATE_IDLE);
    CHECK_FALSE(out.next.stop_requested);
  }
  SUBCASE("a fault: its code on every tick, faulted at rest") {
    s = fw::enter_fault(s, HANDPLAN_FAULT_OVER_CURRENT).next;
    fw::Settled out = fw::settle(s, true);  // braking: the trajectory is not over
    CHECK(out.result == HANDPLAN_FAULT_OVER_CURRENT);
    CHECK(out.next.state == HANDPLAN_STATE_STOPPING);
    CHECK_FALSE(out.rested);
    s.trajectory_done = true;
    out = fw::settle(s, false);
    CHECK(out.result == HANDPLAN_FAULT_OVER_CURRENT);
    CHECK(out.next.state == HANDPLAN_STATE_STOPPING);
    out = fw::settle(s, true);
    CHECK(out.result == HANDPLAN_FAULT_OVER_CURRENT);
    CHECK(out.rested);
    CHECK(out.next.state == HANDPLAN_STATE_FAULTED);
    CHECK(out.next.motion == fw::Motion::Hold);
    out = fw::settle(out.next, true);  // faulted stays faulted
    CHECK(out.result == HANDPLAN_FAULT_OVER_CURRENT);
    CHECK_FALSE(out.rested);
  }
  SUBCASE("holding") {
    const fw::Settled out = fw::settle(fw::MotionState{}, false);
    CHECK(out.result == HANDPLAN_OK);
    CHECK_FALSE(out.rested);
  }
}

TEST_CASE("supervisor: random readings decide as the rules say") {
  std::mt19937_64 rng(handplan::test::sweep_seed(1));
  const int n = handplan::test::sweep_count(2000);
  fw::SupervisorLimits limits;
  limits.following_error_limit = 0.02;
  limits.following_error_cycles = 3;
  limits.rest_velocity = 0.03;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int count = 0, expected_count = 0;
  std::array<int, 4> seen{};  // readings with no fault, a fault, a following-error fault, at rest
  for (int t = 0; t < n; ++t) {
    CAPTURE(t);
    fw::Liveness live;
    const fw::Reading r = random_reading(rng, live);
    const Expected e = expected_fault(r, live);
    const fw::FaultReport report = fw::detect_fault(r, live);
    CHECK(report.code == e.code);
    CHECK(report.joint == e.joint);
    CHECK(report.flags == (r.devices.arm.device.faults | r.devices.hand.device.faults));

    // The following-error count over a sequence of random setpoints.
    std::array<double, handplan::kMaxDofs> commanded = r.q;
    for (int i = 0; i < kDofs; ++i) commanded[static_cast<std::size_t>(i)] += (unit(rng) * 2.0 - 1.0) * 0.021;
    const bool watched = unit(rng) < 0.9;
    const fw::Supervision s = fw::supervise(r, live, &commanded, watched, count, limits);
    double worst = 0.0;
    int worst_joint = -1;
    for (int i = 0; i < kDofs; ++i) {
      const double err = std::fabs(commanded[static_cast<std::size_t>(i)] - r.q[static_cast<std::size_t>(i)]);
      if (err > worst) {
        worst = err;
        worst_joint = i;
      }
    }
    int expected_code = e.code;
    int expected_joint = e.joint;
    if (watched && e.code == HANDPLAN_OK) {
      expected_count = worst > limits.following_error_limit ? expected_count + 1 : 0;
      if (expected_count >= limits.following_error_cycles) {
        expected_code = HANDPLAN_FAULT_FOLLOWING_ERROR;
        expected_joint = worst_joint;
      }
    }
    CHECK(s.over_limit_cycles == expected_count);
    CHECK(s.fault.code == expected_code);
    CHECK(s.fault.joint == expected_joint);
    if (!std::isnan(worst)) CHECK(s.following.error == worst);
    count = s.over_limit_cycles;
    if (expected_code != HANDPLAN_OK) count = expected_count = 0;  // as after recovery

    const bool rest = fw::at_rest(r, live, limits.rest_velocity);
    CHECK(rest == expected_at_rest(r, live, limits.rest_velocity));
    seen[0] += e.code == HANDPLAN_OK ? 1 : 0;
    seen[1] += e.code != HANDPLAN_OK ? 1 : 0;
    seen[2] += expected_code == HANDPLAN_FAULT_FOLLOWING_ERROR ? 1 : 0;
    seen[3] += rest ? 1 : 0;
  }
  if (n >= 500) {  // the sweep reaches every branch
    for (const int k : seen) CHECK(k > 0);
  }
}

TEST_CASE("supervisor: a tick's decisions allocate nothing") {
  REQUIRE(handplan::test::allocation_counting_available());
  fw::Heartbeats beats;
  fw::Reading r = healthy_reading();
  set_fault(r, 4, hal::Fault::Stall);
  std::array<double, handplan::kMaxDofs> commanded{};
  fw::SupervisorLimits limits{0.02, 3, 0.03};
  handplan::test::CountAllocations counter;
  const fw::Liveness live = fw::watch_heartbeats(beats, r.devices);
  const fw::Supervision s = fw::supervise(r, live, &commanded, true, 0, limits);
  const fw::FaultEntry entry = fw::enter_fault(fw::MotionState{}, s.fault.code);
  const fw::Settled settled = fw::settle(entry.next, fw::at_rest(r, live, limits.rest_velocity));
  const bool finite = fw::command_finite(commanded, commanded, kDofs);
  CHECK(counter.count() == 0);
  CHECK(s.fault.code == HANDPLAN_FAULT_STALL);
  CHECK(settled.next.state == HANDPLAN_STATE_FAULTED);
  CHECK(finite);
}

}  // namespace supervisor_test
