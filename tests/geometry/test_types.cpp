#include <doctest/doctest.h>

#include <cstdlib>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/config/fixed.hpp"
#include "handplan/geometry/types.hpp"

using namespace handplan;

TEST_CASE("rpy follows R = Rz(yaw) Ry(pitch) Rx(roll)") {
  const Mat3 r = rpy(0.3, -0.2, 1.1);
  const Mat3 expect = (Eigen::AngleAxisd(1.1, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
                       Eigen::AngleAxisd(0.3, Vec3::UnitX())).toRotationMatrix();
  CHECK((r - expect).norm() < 1e-14);
  CHECK((rpy(0, 0, M_PI / 2) * Vec3::UnitX() - Vec3::UnitY()).norm() < 1e-14);
}

TEST_CASE("Pose composes and inverts") {
  Pose a{axis_angle(Vec3(1, 2, 3), 0.7), Vec3(0.1, -0.2, 0.3)};
  Pose b{axis_angle(Vec3(-1, 0, 2), -1.3), Vec3(-0.4, 0.5, 0.6)};
  const Vec3 x(0.3, 0.2, -0.1);
  CHECK(((a * b).apply(x) - a.apply(b.apply(x))).norm() < 1e-14);
  CHECK(((a.inverse() * a).apply(x) - x).norm() < 1e-14);
}

TEST_CASE("FixedVector never writes past its end") {
  FixedVector<int, 3> v;
  CHECK(v.push_back(1));
  CHECK(v.push_back(2));
  CHECK(v.push_back(3));
  CHECK_FALSE(v.push_back(4));
  CHECK(v.size() == 3);
  CHECK(v.back() == 3);
  CHECK_FALSE(v.resize(4));
  FixedName<8> n("a-long-name");
  CHECK(std::string(n.c_str()) == "a-long-");
}

TEST_CASE("the allocation counter sees new and malloc") {
  REQUIRE(test::allocation_counting_available());
  test::CountAllocations counter;
  void* volatile p = std::malloc(32);
  std::free(p);
  CHECK(counter.count() == 1);
  std::vector<int>* v = new std::vector<int>(10);
  delete v;
  CHECK(counter.count() == 3);
}
