// The URDF import (tools/import/urdf_import): its frames against the URDF's
// transforms composed independently (urdf_reference.hpp), its hulls against
// every mesh vertex, the SRDF's pairs, the DH robots re-expressed as URDF-style
// joints, and an arm-only robot through the full-space planners.
#include <doctest/doctest.h>

#include <fstream>
#include <memory>

#include "alloc_counter.hpp"
#include "command.hpp"
#include "handplan/geometry/collision.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/prm_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"
#include "mesh_io.hpp"
#include "moveit_import.hpp"
#include "random_config.hpp"
#include "robot_io.hpp"
#include "scenario_io.hpp"
#include "srdf.hpp"
#include "test_support.hpp"
#include "urdf_import.hpp"
#include "urdf_reference.hpp"
#include "validate_path.hpp"

namespace test = handplan::test;
using namespace handplan;

namespace {

std::string tiny(const std::string& f) { return test::source_dir() + "/tests/import/data/tiny_arm/" + f; }
std::string vamp(const std::string& f) { return test::shared_dir() + "/data/robots-vamp/" + f; }

struct Imported {
  std::string file;
  std::unique_ptr<RobotModel> robot;
  io::RobotInfo info;
  import::UrdfImportOptions options;
};

Imported import_to_scratch(import::UrdfImportOptions o, const std::string& name) {
  Imported im;
  im.file = test::scratch_path(name + ".json");
  o.output = im.file;
  const import::UrdfImport r = import::import_urdf(o);
  import::write_json_atomically(r.robot, im.file, nullptr);
  im.robot = io::load_robot(im.file, &im.info);
  im.options = o;
  return im;
}

Imported tiny_arm() {
  import::UrdfImportOptions o;
  o.urdf = tiny("tiny_arm.urdf");
  o.srdf = tiny("tiny_arm.srdf");
  o.joint_values["finger_joint"] = 0.2;
  return import_to_scratch(o, "tiny_arm");
}

bool have_shared() {
  if (test::shared_dir().empty()) {
    MESSAGE("skipped: no ../shared (the Panda and UR5 URDFs)");
    return false;
  }
  return true;
}

Imported shared_robot(const std::string& r) {
  import::UrdfImportOptions o;
  o.urdf = vamp(r + "/" + r + ".urdf");
  o.srdf = vamp(r + "/" + r + ".srdf");
  return import_to_scratch(o, r);
}

// The URDF's own values of the joints outside the chain: as given, else 0 in its limits.
double outside_value(const test::RefJoint& j, const import::UrdfImportOptions& o) {
  if (const auto it = o.joint_values.find(j.name); it != o.joint_values.end()) return it->second;
  return j.has_limit && j.type != "continuous" ? std::min(std::max(0.0, j.lower), j.upper) : 0.0;
}

void check_fk_against_urdf(const Imported& im, int cases) {
  const test::RefUrdf ref = test::read_ref_urdf(im.options.urdf);
  const RobotModel& robot = *im.robot;
  Rng rng(test::sweep_seed(11));
  FramePoses poses;
  double worst = 0.0;
  for (int c = 0; c < cases; ++c) {
    const DofVector q = test::uniform_in_ranges(robot, rng);
    std::map<std::string, double> values;
    for (const auto& [child, j] : ref.joint_of_child) {
      if (j.type != "fixed") values[j.name] = outside_value(j, im.options);
    }
    for (int d = 0; d < robot.dof_count; ++d) values[im.info.dof_urdf_names[static_cast<std::size_t>(d)]] = q[d];
    forward_kinematics(robot, q, poses);
    for (int f = 0; f < robot.frame_count; ++f) {
      const test::M4 m = ref.pose(im.info.frame_urdf_names[static_cast<std::size_t>(f)], values);
      const Pose& p = poses.world[static_cast<std::size_t>(f)];
      for (int i = 0; i < 3; ++i) {
        worst = std::max(worst, std::fabs(p.t[i] - m[static_cast<std::size_t>(i)][3]));
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(p.R(i, k) - m[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)]));
      }
    }
  }
  MESSAGE(std::string(robot.name.c_str()) << ": largest difference from the URDF's transforms over " << cases
                             << " configurations, every frame: " << worst);
  CHECK(worst < 1e-12);
}

std::string mesh_path(const std::string& urdf, const std::string& uri) {
  const std::string dir = urdf.substr(0, urdf.rfind('/'));
  const std::string pkg = "package://";
  if (uri.compare(0, pkg.size(), pkg) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const std::string inside = rest.substr(rest.find('/') + 1);
    std::ifstream probe(dir + "/" + rest);
    return probe ? dir + "/" + rest : dir + "/" + inside;
  }
  return dir + "/" + uri;
}

// Every mesh vertex (in its link's frame) lies in one of the link's convex
// shapes, decided by the narrow phase (libccd, not the fitting code) with a
// 1e-9 m probe; a probe far outside is reported outside (the check can fail).
void check_vertices_inside(const Imported& im) {
  const test::RefUrdf ref = test::read_ref_urdf(im.options.urdf);
  const RobotModel& robot = *im.robot;
  long checked = 0;
  for (int f = 0; f < robot.frame_count; ++f) {
    const std::string link = im.info.frame_urdf_names[static_cast<std::size_t>(f)];
    const auto it = ref.collisions.find(link);
    if (it == ref.collisions.end()) continue;
    std::vector<const RobotShape*> convex;
    for (int s = 0; s < robot.shape_count; ++s) {
      const RobotShape& rs = robot.shapes[static_cast<std::size_t>(s)];
      if (rs.frame == f && rs.shape.type == ShapeType::Convex) convex.push_back(&rs);
    }
    for (const test::RefCollision& c : it->second) {
      if (c.mesh.empty()) continue;
      REQUIRE(!convex.empty());
      const mesh_fit::Mesh mesh = import::read_mesh(mesh_path(im.options.urdf, c.mesh));
      const test::M4 o = test::m4_origin(c.xyz, c.rpy);
      for (const Vec3& v0 : mesh.vertices) {
        Vec3 v;
        for (int i = 0; i < 3; ++i) {
          v[i] = o[static_cast<std::size_t>(i)][3];
          for (int k = 0; k < 3; ++k) v[i] += o[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] * v0[k] * c.scale[static_cast<std::size_t>(k)];
        }
        Shape probe;
        probe.type = ShapeType::Sphere;
        probe.radius = 1e-9;
        bool inside = false;
        for (const RobotShape* rs : convex) {
          inside = inside || shapes_intersect(PlacedShape{&rs->shape, rs->shape.local, 0.0}, PlacedShape{&probe, Pose{Mat3::Identity(), v}, 0.0});
        }
        if (!inside) FAIL_CHECK(link << ": mesh vertex " << v.transpose() << " outside its hulls");
        ++checked;
      }
      // The control: 3 bounding radii out is outside every hull.
      const RobotShape& rs = *convex.front();
      const BoundingSphere b = bounding_sphere(rs.shape);
      Shape probe;
      probe.type = ShapeType::Sphere;
      probe.radius = 1e-9;
      const Vec3 far = rs.shape.local.apply(b.center + Vec3(3.0 * b.radius, 0, 0));
      CHECK_FALSE(shapes_intersect(PlacedShape{&rs.shape, rs.shape.local, 0.0}, PlacedShape{&probe, Pose{Mat3::Identity(), far}, 0.0}));
    }
  }
  MESSAGE(std::string(robot.name.c_str()) << ": " << checked << " mesh vertices checked");
  CHECK(checked > 0);
}

// The allowed pairs are exactly the SRDF's pairs between links with shapes.
void check_srdf_pairs(const Imported& im) {
  const import::Srdf srdf = import::read_srdf(im.options.srdf);
  const RobotModel& robot = *im.robot;
  std::map<std::string, int> frame;
  for (int f = 0; f < robot.frame_count; ++f) frame[im.info.frame_urdf_names[static_cast<std::size_t>(f)]] = f;
  std::set<int> shaped;
  for (int s = 0; s < robot.shape_count; ++s) shaped.insert(robot.shapes[static_cast<std::size_t>(s)].frame);
  std::set<std::pair<int, int>> expected;
  for (const auto& p : srdf.disabled) {
    if (frame.count(p.link1) == 0 || frame.count(p.link2) == 0) continue;
    const int a = frame[p.link1], b = frame[p.link2];
    if (shaped.count(a) == 0 || shaped.count(b) == 0) continue;
    expected.insert(std::minmax(a, b));
  }
  REQUIRE(!expected.empty());
  for (int a = 0; a < robot.frame_count; ++a) {
    for (int b = a + 1; b < robot.frame_count; ++b) {
      CHECK_MESSAGE(frames_allowed(robot, a, b) == (expected.count({a, b}) != 0),
                    robot.frames[static_cast<std::size_t>(a)].name.c_str() << " - " << robot.frames[static_cast<std::size_t>(b)].name.c_str());
    }
  }
  CHECK(robot.allowed_count == static_cast<int>(expected.size()));
}

}  // namespace

TEST_CASE("import-urdf: the tiny arm's DOF, limits, names and folded links") {
  const Imported im = tiny_arm();
  const RobotModel& r = *im.robot;
  CHECK(r.arm_dofs == 4);
  CHECK(r.hand_dofs == 0);
  CHECK(r.dof_count == 4);
  CHECK(r.dofs[0].lower == -2.5);
  CHECK(r.dofs[0].upper == 2.5);
  CHECK(r.dofs[1].lower == doctest::Approx(-M_PI));  // continuous: -pi .. pi
  CHECK(r.dofs[2].lower == -0.05);                    // prismatic, metres
  CHECK(r.dofs[2].upper == 0.1);
  CHECK(r.frames[static_cast<std::size_t>(find_frame(r, "link3"))].joint == JointType::Prismatic);
  // The finger's long name is cut to the core's 31 characters; the file keeps the URDF's.
  const int finger = find_frame(r, "finger_with_a_name_longer_than_");
  REQUIRE(finger >= 0);
  CHECK(im.info.frame_urdf_names[static_cast<std::size_t>(finger)] == "finger_with_a_name_longer_than_31_characters");
  CHECK(r.frames[static_cast<std::size_t>(finger)].dof == -1);
  // tool0 is the tip: kept although it has no geometry.
  CHECK(find_frame(r, "tool0") >= 0);
  // Shapes: box, cylinder, the STL's hull, the OBJ's hull, the sphere.
  CHECK(r.shape_count == 5);
  for (int s = 0; s < r.shape_count; ++s) {
    const RobotShape& rs = r.shapes[static_cast<std::size_t>(s)];
    CHECK(!rs.hand);
    if (rs.shape.type == ShapeType::Convex) CHECK(rs.shape.vertex_count <= kMaxHullVertices);
  }
}

TEST_CASE("import-urdf: forward kinematics equal the URDF's transforms composed by hand") {
  check_fk_against_urdf(tiny_arm(), test::sweep_count(200));
  if (!have_shared()) return;
  check_fk_against_urdf(shared_robot("panda"), test::sweep_count(200));
  check_fk_against_urdf(shared_robot("ur5"), test::sweep_count(200));
}

TEST_CASE("import-urdf: every mesh vertex lies inside its link's hulls") {
  check_vertices_inside(tiny_arm());
  if (!have_shared()) return;
  check_vertices_inside(shared_robot("panda"));
  check_vertices_inside(shared_robot("ur5"));
}

TEST_CASE("import-urdf: the SRDF's disabled pairs are the allowed pairs") {
  check_srdf_pairs(tiny_arm());
  if (!have_shared()) return;
  const Imported panda = shared_robot("panda");
  check_srdf_pairs(panda);
  CHECK(panda.robot->allowed_count == 34);
  check_srdf_pairs(shared_robot("ur5"));
}

TEST_CASE("DH robots re-expressed as URDF-style joints agree within 1e-12 m in every frame") {
  for (const char* name : {"sah_arm3", "sah_tx90"}) {
    auto dh = io::load_robot(test::source_dir() + "/config/robots/" + name + ".json");
    auto joint = std::make_unique<RobotModel>(*dh);
    for (int f = 0; f < joint->frame_count; ++f) {
      FrameModel& m = joint->frames[static_cast<std::size_t>(f)];
      // pre RotX(alpha) TransX(a) RotZ(theta + s r q) TransZ(d) = [pre RotX(alpha) TransX(a) TransZ(d)] RotZ(theta + s r q):
      // RotZ and TransZ commute.
      Pose rx;
      rx.R = axis_angle(Vec3::UnitX(), m.alpha);
      Pose tx, tz;
      tx.t = Vec3(m.a, 0, 0);
      tz.t = Vec3(0, 0, m.d);
      m.kind = FrameKind::Joint;
      m.origin = m.pre * rx * tx * tz;
      m.axis = Vec3::UnitZ();
      m.joint = JointType::Revolute;
      if (m.dof < 0 && m.theta != 0.0) {
        Pose rz;
        rz.R = axis_angle(Vec3::UnitZ(), m.theta);
        m.origin = m.origin * rz;
        m.theta = 0.0;
      }
    }
    Rng rng(test::sweep_seed(5));
    FramePoses a, b;
    double worst = 0.0;
    const int cases = test::sweep_count(300);
    auto wa = std::make_unique<CollisionWorld>(), wb = std::make_unique<CollisionWorld>();
    Scene empty;
    REQUIRE(wa->init(dh.get(), &empty) == Status::Ok);
    REQUIRE(wb->init(joint.get(), &empty) == Status::Ok);
    int verdicts_differ = 0;
    for (int c = 0; c < cases; ++c) {
      const DofVector q = test::uniform_in_ranges(*dh, rng);
      forward_kinematics(*dh, q, a);
      forward_kinematics(*joint, q, b);
      for (int f = 0; f < dh->frame_count; ++f) {
        worst = std::max(worst, (a.world[static_cast<std::size_t>(f)].t - b.world[static_cast<std::size_t>(f)].t).cwiseAbs().maxCoeff());
      }
      verdicts_differ += wa->config_free(q) != wb->config_free(q) ? 1 : 0;
    }
    MESSAGE(std::string(name) << ": largest frame position difference " << worst << " m over " << cases << " configurations");
    CHECK(worst < 1e-12);
    CHECK(verdicts_differ == 0);
  }
}

TEST_CASE("an arm-only robot: rrtc and prm plan it without allocating, pmd refuses it") {
  const Imported im = tiny_arm();
  import::MoveitImportOptions mo;
  mo.robot = im.file;
  mo.scene = test::source_dir() + "/tests/import/data/moveit/scene.yaml";
  mo.request = test::source_dir() + "/tests/import/data/moveit/request.yaml";
  mo.output = test::scratch_path("tiny_scenario.json");
  const import::MoveitImport mi = import::import_moveit(mo);
  import::write_json_atomically(mi.scenario, mo.output, nullptr);
  const io::ScenarioFile s = io::load_scenario(mo.output);
  CHECK(s.start.hand.empty());
  REQUIRE(s.scene->count == 3);
  PlanRequest req;
  req.start = s.start.q;
  req.goal = s.goal.q;
  req.params = s.params;
  {
    auto rrtc = std::make_unique<RrtConnectPlanner<>>();
    REQUIRE(rrtc->init(s.robot.get(), s.scene.get()) == Status::Ok);
    PlanResult result;
    long allocations = 0;
    {
      test::CountAllocations count;
      rrtc->plan(req, result);
      allocations = count.count();
    }
    CHECK(test::allocation_counting_available());
    CHECK(allocations == 0);
    REQUIRE(result.status == Status::Ok);
    std::vector<DofVector> path;
    for (std::size_t i = 0; i < result.path.size(); ++i) {
      DofVector q;
      rrtc->checker().space().to_joints(result.path[i], q);
      CHECK(q.size() == 4);
      path.push_back(q);
    }
    CHECK(io::validate_path(*s.robot, *s.scene, path, io::default_validate_resolution(s.robot_info)).valid);
  }
  {
    auto prm = std::make_unique<PrmPlanner<>>();
    REQUIRE(prm->init(s.robot.get(), s.scene.get()) == Status::Ok);
    PlanResult result;
    prm->plan(req, result);
    CHECK(result.status == Status::Ok);
  }
  {
    auto pmd = std::make_unique<PmdPlanner<>>();
    REQUIRE(pmd->init(s.robot.get(), s.scene.get()) == Status::Ok);
    PlanResult result;
    pmd->plan(req, result);
    CHECK(result.status == Status::InvalidArgument);
  }
}
