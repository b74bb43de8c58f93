// Forward kinematics of sah_arm3 against an independent evaluation: Kautham's
// own numbers (3DOFCy_RHand_5PMD.rob, Kautham's sign convention: flexion and
// thumb rotation negative) chained with 4x4 homogeneous matrices here, not
// through the loader or geometry/kinematics.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>

#include "alloc_counter.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "homogeneous.hpp"
#include "random_config.hpp"
#include "robot_io.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

using namespace test::homogeneous;

// Kautham's modified DH step (lengths mm, angles deg), q in Kautham's convention.
M4 dh(double alpha, double a, double theta, double d, double q) {
  return rot_x(rad(alpha)) * trans(a, 0, 0) * rot_z(rad(theta + q)) * trans(0, 0, d);
}

struct KauthamPose {
  double shoulder, forearm, palm;                 // arm, deg
  double thumb, thumb_base, t_prox, t_med;        // Kautham's signs
  double base[3], prox[3], med[3];                // index, middle, ring
};

// Fingertips (mm, world) of thumb, index, middle, ring for a Kautham-convention pose.
std::array<Eigen::Vector3d, 4> kautham_fingertips(const KauthamPose& k) {
  const M4 palm = dh(0, 0, 0, 100, k.shoulder) * dh(90, 0, 90, 0, k.forearm) * dh(0, 250, 0, 0, k.palm);
  auto finger = [&](const M4& base_frame, double prox, double med) {
    const M4 tip_frame = base_frame * dh(-90, 0, 0, 0, prox) * dh(0, 67.8, 0, 0, med) * dh(0, 30.0, -90, 0, med);
    const Eigen::Vector4d tip = tip_frame * Eigen::Vector4d(0, 29.5, 0, 1);
    return Eigen::Vector3d(tip.head<3>());
  };
  std::array<Eigen::Vector3d, 4> out;
  const M4 thumb = palm * trans(250, 3, -27.1) * axis_angle_m4(-0.5774, 0.5774, -0.5774, 120.0) * rot_z(rad(k.thumb));
  const M4 thumb_base = thumb * trans(-6.0, 86.9, 97.0) * axis_angle_m4(0.419, -0.419, 0.805, 102.31) * rot_z(rad(k.thumb_base));
  out[0] = finger(thumb_base, k.t_prox, k.t_med);
  const M4 index = palm * trans(395.43, 4.3, -40.165) * axis_angle_m4(0.9997, 0.0177, -0.0177, 90.018) * rot_z(rad(k.base[0]));
  const M4 middle = palm * trans(400.15, 4.3, 0) * axis_angle_m4(1, 0, 0, 90) * rot_z(rad(k.base[1]));
  const M4 ring = palm * trans(395.43, 4.3, 40.165) * axis_angle_m4(0.9997, -0.0172, 0.0172, 90.0169) * rot_z(rad(k.base[2]));
  out[1] = finger(index, k.prox[0], k.med[0]);
  out[2] = finger(middle, k.prox[1], k.med[1]);
  out[3] = finger(ring, k.prox[2], k.med[2]);
  return out;
}

const char* kDistal[4] = {"thumb_distal", "index_distal", "middle_distal", "ring_distal"};
const char* kBase[4] = {"thumb_abduction", "index_abduction", "middle_abduction", "ring_abduction"};

std::unique_ptr<RobotModel> load_sah(io::RobotInfo& info) {
  return io::load_robot(test::source_dir() + "/config/robots/sah_arm3.json", &info);
}

}  // namespace

TEST_CASE("fingertip 127.09 mm from the finger base at proximal 0, medial 4 deg") {
  io::RobotInfo info;
  auto robot = load_sah(info);
  DofVector q = DofVector::Zero(robot->dof_count);
  for (int f = 0; f < 4; ++f) {
    const std::string finger = std::string(kBase[f]).substr(0, std::string(kBase[f]).find('_'));
    q[find_dof(*robot, (finger + "_medial").c_str())] = rad(4.0);
  }
  q[find_dof(*robot, "thumb_rotation")] = rad(45.0);
  FramePoses poses;
  forward_kinematics(*robot, q, poses);
  for (int f = 0; f < 4; ++f) {
    const Vec3 tip = poses.world[static_cast<std::size_t>(find_frame(*robot, kDistal[f]))].apply(info.fingertip);
    const Vec3 base = poses.world[static_cast<std::size_t>(find_frame(*robot, kBase[f]))].t;
    CHECK((tip - base).norm() * 1000.0 == doctest::Approx(127.09).epsilon(1e-4));
  }
}

TEST_CASE("fingertips agree with Kautham's DH chain evaluated independently (seeded sweep)") {
  io::RobotInfo info;
  auto robot = load_sah(info);
  Rng rng(test::sweep_seed(7));
  const int n = test::sweep_count(200);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    // A random posture in handplan's convention (degrees)...
    const DofVector q = test::uniform_in_ranges(*robot, rng);
    auto deg = [&](const char* name) { return q[find_dof(*robot, name)] * 180.0 / M_PI; };
    // ... and the same physical pose in Kautham's: flexion and thumb rotation negated.
    KauthamPose k{};
    k.shoulder = deg("shoulder");
    k.forearm = deg("forearm");
    k.palm = deg("palm");
    k.thumb = -deg("thumb_rotation");
    k.thumb_base = deg("thumb_abduction");
    k.t_prox = -deg("thumb_proximal");
    k.t_med = -deg("thumb_medial");
    const char* fingers[3] = {"index", "middle", "ring"};
    for (int f = 0; f < 3; ++f) {
      const std::string n0 = fingers[f];
      k.base[f] = deg((n0 + "_abduction").c_str());
      k.prox[f] = -deg((n0 + "_proximal").c_str());
      k.med[f] = -deg((n0 + "_medial").c_str());
    }
    const auto expect = kautham_fingertips(k);
    FramePoses poses;
    forward_kinematics(*robot, q, poses);
    for (int f = 0; f < 4; ++f) {
      const Vec3 tip = poses.world[static_cast<std::size_t>(find_frame(*robot, kDistal[f]))].apply(info.fingertip) * 1000.0;
      worst = std::max(worst, (tip - expect[static_cast<std::size_t>(f)]).norm());
    }
  }
  MESSAGE("worst fingertip difference over " << n << " postures: " << worst << " mm");
  CHECK(worst < 1e-9);
}

TEST_CASE("the hand sits where the data README says it reaches") {
  io::RobotInfo info;
  auto robot = load_sah(info);
  DofVector q = DofVector::Zero(robot->dof_count);
  FramePoses poses;
  forward_kinematics(*robot, q, poses);
  // Arm straight up: finger bases at z = 0.1 + 0.25 + 0.3954.. (the palm's x axis points up).
  const Vec3 middle = poses.world[static_cast<std::size_t>(find_frame(*robot, "middle_abduction"))].t;
  CHECK(middle.z() == doctest::Approx(0.1 + 0.25 + 0.40015).epsilon(1e-9));
}

TEST_CASE("forward kinematics allocates nothing") {
  io::RobotInfo info;
  auto robot = load_sah(info);
  REQUIRE(test::allocation_counting_available());
  DofVector q = DofVector::Constant(robot->dof_count, 0.1);
  FramePoses poses;
  test::CountAllocations counter;
  for (int i = 0; i < 100; ++i) {
    q[0] = 0.001 * i;
    forward_kinematics(*robot, q, poses);
    forward_kinematics_from(*robot, q, 4, poses);
  }
  CHECK(counter.count() == 0);
}
