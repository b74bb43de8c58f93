// sah_tx90 (the SAH on the Staubli TX90): its kinematics against Kautham's
// TX90_RHand.dh (shared data, parsed and chained here with 4x4 matrices, not
// through the loader or geometry/kinematics), the same hand as sah_arm3, the
// robot file's planner defaults and how a scenario overrides them, and its
// self-collision exemptions.
#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "homogeneous.hpp"
#include "random_config.hpp"
#include "robot_io.hpp"
#include "scenario_io.hpp"
#include "command.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

using namespace test::homogeneous;

// One joint of a Kautham .dh file (mm, deg).
struct KJoint {
  std::string parent;
  double alpha = 0, a = 0, theta = 0, d = 0;
  M4 pre = M4::Identity();
  double low = 0, hi = 0;
};

// The value of attribute `name` in one XML tag; the name must start a word
// ("a" does not match inside "theta").
double attr(const std::string& tag, const char* name) {
  const std::string key = std::string(name) + "=\"";
  for (std::size_t at = tag.find(key); at != std::string::npos; at = tag.find(key, at + 1)) {
    if (at > 0 && std::isalnum(static_cast<unsigned char>(tag[at - 1]))) continue;
    const std::size_t begin = at + key.size();
    const std::size_t end = tag.find('"', begin);
    REQUIRE_MESSAGE(end != std::string::npos, "unterminated attribute " << name << " in " << tag);
    return std::stod(tag.substr(begin, end - begin));
  }
  FAIL("attribute " << name << " missing in " << tag);
  return 0.0;
}

// The first tag of `body` that opens with `open` ("<DHPars"), through its '>'; empty if none.
std::string find_tag(const std::string& body, const std::string& open) {
  const std::size_t begin = body.find(open);
  if (begin == std::string::npos) return std::string();
  const std::size_t end = body.find('>', begin);
  return end == std::string::npos ? std::string() : body.substr(begin, end - begin + 1);
}

// Joint name -> joint, in file order (parents first).
std::vector<std::pair<std::string, KJoint>> read_dh(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::pair<std::string, KJoint>> out;
  const std::string open = "<Joint name=\"";
  const std::string close = "</Joint>";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const std::size_t name_begin = at + open.size();
    const std::size_t name_end = text.find('"', name_begin);
    const std::size_t body_begin = text.find('>', name_end);
    const std::size_t body_end = text.find(close, body_begin);
    REQUIRE_MESSAGE(body_end != std::string::npos, "unterminated <Joint> in " << path);
    const std::string name = text.substr(name_begin, name_end - name_begin);
    const std::string body = text.substr(body_begin + 1, body_end - body_begin - 1);
    KJoint j;
    const std::string dh = find_tag(body, "<DHPars");
    REQUIRE_MESSAGE(!dh.empty(), "joint " << name << " has no <DHPars>");
    j.alpha = attr(dh, "alpha");
    j.a = attr(dh, "a");
    j.theta = attr(dh, "theta");
    j.d = attr(dh, "d");
    const std::string p = find_tag(body, "<PreTrans");
    if (!p.empty()) {
      j.pre = trans(attr(p, "X"), attr(p, "Y"), attr(p, "Z")) * axis_angle_m4(attr(p, "WX"), attr(p, "WY"), attr(p, "WZ"), attr(p, "TH"));
    }
    const std::string limits = find_tag(body, "<Limits");
    REQUIRE_MESSAGE(!limits.empty(), "joint " << name << " has no <Limits>");
    j.low = attr(limits, "Low");
    j.hi = attr(limits, "Hi");
    const std::string parent = find_tag(body, "<Parent name=\"");
    if (!parent.empty()) {
      const std::size_t begin = parent.find('"') + 1;
      j.parent = parent.substr(begin, parent.find('"', begin) - begin);
    }
    out.emplace_back(name, j);
    at = body_end;
  }
  return out;
}

std::string dh_path() {
  const std::string shared = test::shared_dir();
  return shared.empty() ? std::string() : shared + "/data/kautham-sah/TX90_RHand.dh";
}
bool have_dh() {
  const std::string p = dh_path();
  return !p.empty() && std::ifstream(p).good();
}

std::unique_ptr<RobotModel> load(const char* name, io::RobotInfo* info = nullptr) {
  return io::load_robot(test::source_dir() + "/config/robots/" + name + ".json", info);
}

// handplan DOF -> Kautham joint, and the sign between their conventions.
const std::map<std::string, std::pair<std::string, double>> kJointOf = {
    {"shoulder", {"Shoulder", 1}}, {"forearm", {"ForeArm", 1}}, {"elbow", {"Elbow", 1}},
    {"arm", {"Arm", 1}}, {"wrist", {"Wrist", 1}}, {"tcp", {"Tcp", 1}},
    {"thumb_rotation", {"Thumb", -1}}, {"thumb_abduction", {"Thumb-Base", 1}},
    {"thumb_proximal", {"Thumb-Prox", -1}}, {"thumb_medial", {"Thumb-Med", -1}},
    {"index_abduction", {"Index-Base", 1}}, {"index_proximal", {"Index-Prox", -1}}, {"index_medial", {"Index-Med", -1}},
    {"middle_abduction", {"Mid-Base", 1}}, {"middle_proximal", {"Mid-Prox", -1}}, {"middle_medial", {"Mid-Med", -1}},
    {"ring_abduction", {"Ring-Base", 1}}, {"ring_proximal", {"Ring-Prox", -1}}, {"ring_medial", {"Ring-Med", -1}}};

}  // namespace

TEST_CASE("sah_tx90: arm joint ranges are TX90_RHand.dh's") {
  if (!have_dh()) {
    MESSAGE("shared data not found: skipped");
    return;
  }
  const auto joints = read_dh(dh_path());
  std::map<std::string, KJoint> by_name(joints.begin(), joints.end());
  auto robot = load("sah_tx90");
  REQUIRE(robot->arm_dofs == 6);
  for (int d = 0; d < robot->dof_count; ++d) {
    const DofModel& m = robot->dofs[static_cast<std::size_t>(d)];
    const auto& [kname, sign] = kJointOf.at(m.name.c_str());
    const KJoint& k = by_name.at(kname);
    INFO(m.name.c_str() << " <- " << kname);
    const double lo = sign > 0 ? k.low : -k.hi, hi = sign > 0 ? k.hi : -k.low;
    CHECK(m.lower == doctest::Approx(rad(lo)).epsilon(1e-12));
    CHECK(m.upper == doctest::Approx(rad(hi)).epsilon(1e-12));
  }
}

TEST_CASE("sah_tx90: fingertips agree with TX90_RHand.dh chained independently (seeded sweep)") {
  if (!have_dh()) {
    MESSAGE("shared data not found: skipped");
    return;
  }
  const auto joints = read_dh(dh_path());
  io::RobotInfo info;
  auto robot = load("sah_tx90", &info);
  // Kautham's medial and distal joints are coupled 1:1 in handplan (Dist follows Med).
  auto kautham_q = [&](const std::string& kname, const DofVector& q) {
    for (const auto& [dof, kj] : kJointOf) {
      if (kj.first == kname) return rad(kj.second * q[find_dof(*robot, dof.c_str())] * 180.0 / M_PI);
    }
    const std::string med = kname.substr(0, kname.find('-')) + "-Med";
    if (kname.size() > 5 && kname.compare(kname.size() - 5, 5, "-Dist") == 0) {
      for (const auto& [dof, kj] : kJointOf) {
        if (kj.first == med) return rad(kj.second * q[find_dof(*robot, dof.c_str())] * 180.0 / M_PI);
      }
    }
    return 0.0;  // Base, Palm: fixed
  };
  Rng rng(test::sweep_seed(11));
  const int n = test::sweep_count(100);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const DofVector q = test::uniform_in_ranges(*robot, rng);
    std::map<std::string, M4> world;
    for (const auto& [name, k] : joints) {
      const M4 parent = k.parent.empty() ? M4::Identity() : world.at(k.parent);
      world[name] = parent * k.pre * rot_x(rad(k.alpha)) * trans(k.a, 0, 0) * rot_z(rad(k.theta) + kautham_q(name, q)) *
                    trans(0, 0, k.d);
    }
    FramePoses poses;
    forward_kinematics(*robot, q, poses);
    for (const auto& [frame, kname] : {std::pair{"thumb_distal", "Thumb-Dist"}, std::pair{"index_distal", "Index-Dist"},
                                       std::pair{"middle_distal", "Mid-Dist"}, std::pair{"ring_distal", "Ring-Dist"}}) {
      const Vec3 tip = poses.world[static_cast<std::size_t>(find_frame(*robot, frame))].apply(info.fingertip) * 1000.0;
      const Eigen::Vector4d expect = world.at(kname) * Eigen::Vector4d(0, 29.5, 0, 1);
      worst = std::max(worst, (tip - expect.head<3>()).norm());
    }
  }
  MESSAGE("worst fingertip difference over " << n << " configurations: " << worst << " mm");
  // Kautham's TX90 file writes the finger placements rounded (axes to 3-4 digits,
  // Mid-Base at 150.143 mm where the IROS09 model says 150.15): sub-0.1 mm.
  CHECK(worst < 0.1);
}

TEST_CASE("sah_tx90 carries sah_arm3's hand: the same hand shapes, PMD model and hand kinematics") {
  auto arm3 = load("sah_arm3");
  auto tx90 = load("sah_tx90");
  REQUIRE(arm3->pmd.dims == tx90->pmd.dims);
  CHECK((arm3->pmd.basis - tx90->pmd.basis).cwiseAbs().maxCoeff() == 0.0);
  CHECK((arm3->pmd.mean - tx90->pmd.mean).cwiseAbs().maxCoeff() == 0.0);
  // Hand frames relative to the palm, at random hand postures.
  Rng rng(test::sweep_seed(5));
  FramePoses pa, pt;
  for (int i = 0; i < test::sweep_count(20); ++i) {
    DofVector qa = DofVector::Zero(arm3->dof_count), qt = DofVector::Zero(tx90->dof_count);
    for (int d = 0; d < kHandDofs; ++d) {
      const DofModel& m = arm3->dofs[static_cast<std::size_t>(arm3->arm_dofs + d)];
      qa[arm3->arm_dofs + d] = qt[tx90->arm_dofs + d] = rng.uniform(m.lower, m.upper);
    }
    for (int d = 0; d < tx90->arm_dofs; ++d) qt[d] = rng.uniform(-1, 1);
    forward_kinematics(*arm3, qa, pa);
    forward_kinematics(*tx90, qt, pt);
    const Pose palm_a = pa.world[static_cast<std::size_t>(find_frame(*arm3, "palm"))].inverse();
    const Pose palm_t = pt.world[static_cast<std::size_t>(find_frame(*tx90, "palm"))].inverse();
    for (int f = find_frame(*arm3, "thumb_rotation"); f < arm3->frame_count; ++f) {
      const char* name = arm3->frames[static_cast<std::size_t>(f)].name.c_str();
      const Pose a = palm_a * pa.world[static_cast<std::size_t>(f)];
      const Pose t = palm_t * pt.world[static_cast<std::size_t>(find_frame(*tx90, name))];
      INFO(name);
      CHECK((a.t - t.t).norm() < 1e-12);
      CHECK((a.R - t.R).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
  int hand_a = 0, hand_t = 0;
  for (int s = 0; s < arm3->shape_count; ++s) hand_a += arm3->shapes[static_cast<std::size_t>(s)].hand ? 1 : 0;
  for (int s = 0; s < tx90->shape_count; ++s) hand_t += tx90->shapes[static_cast<std::size_t>(s)].hand ? 1 : 0;
  // sah_arm3's "arm" capsule hangs in its palm frame, so it counts as hand there.
  CHECK(hand_t == hand_a - 1);
}

TEST_CASE("sah_tx90: the upright arm and the paper-like tasks' arms are free of self-collision, a folded wrist is not") {
  auto robot = load("sah_tx90");
  Scene empty;
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(robot.get(), &empty) == Status::Ok);
  DofVector q = DofVector::Zero(robot->dof_count);
  for (const char* f : {"thumb_medial", "index_medial", "middle_medial", "ring_medial"}) q[find_dof(*robot, f)] = rad(4.0);
  q[find_dof(*robot, "thumb_rotation")] = rad(45.0);
  Contact c;
  CHECK(world->config_free(q, &c));
  for (const auto& arm : {std::array<double, 6>{0, 30, 90, 0, 60, 0}, std::array<double, 6>{60, 30, 90, 0, -30, 0},
                          std::array<double, 6>{-30, 10, 100, 0, 50, 0}}) {
    for (int d = 0; d < 6; ++d) q[d] = rad(arm[static_cast<std::size_t>(d)]);
    CHECK(world->config_free(q, &c));
  }
  // The wrist folded back onto the forearm: the palm meets the forearm.
  for (int d = 0; d < 6; ++d) q[d] = 0.0;
  q[find_dof(*robot, "wrist")] = rad(140.0);
  q[find_dof(*robot, "tcp")] = rad(90.0);
  const bool free_folded = world->config_free(q, &c);
  CHECK_FALSE(free_folded);
  if (!free_folded) CHECK(c.kind == ContactKind::Self);
}

TEST_CASE("robot planner defaults: sah_tx90's block is read, a scenario's block overrides it key by key") {
  io::RobotInfo info;
  load("sah_tx90", &info);
  std::ifstream in(test::source_dir() + "/config/robots/sah_tx90.json");
  const nlohmann::json robot_json = nlohmann::json::parse(in);
  const auto& block = robot_json.at("planner");
  REQUIRE(info.has_planner_defaults);
  CHECK(info.planner.delta == block.at("delta").get<double>());
  CHECK(info.planner.rho == block.at("rho").get<double>());
  CHECK(info.planner.edge_resolution == block.at("edge_resolution").get<double>());
  CHECK(info.planner.rrt_step == block.at("rrt_step").get<double>());
  CHECK(info.planner.delta != PlannerParams{}.delta);

  // A scenario for sah_tx90 without a planner block gets the robot's defaults ...
  std::ifstream sin(test::source_dir() + "/config/scenarios/tx90-scenario1.json");
  nlohmann::json scen = nlohmann::json::parse(sin);
  scen["robot"] = test::source_dir() + "/config/robots/sah_tx90.json";
  scen.erase("planner");
  const std::string plain = test::scratch_path("tx90_no_planner.json");
  std::ofstream(plain) << scen.dump(2);
  const io::ScenarioFile s0 = io::load_scenario(plain);
  CHECK(s0.params.delta == info.planner.delta);
  CHECK(s0.params.rho == info.planner.rho);
  CHECK(s0.params.n_per_dim == PlannerParams{}.n_per_dim);
  // ... and one with a block overrides what it names, keeping the rest.
  scen["planner"] = {{"delta", 0.02}, {"seed", 7}};
  const std::string over = test::scratch_path("tx90_delta.json");
  std::ofstream(over) << scen.dump(2);
  const io::ScenarioFile s1 = io::load_scenario(over);
  CHECK(s1.params.delta == 0.02);
  CHECK(s1.params.rho == info.planner.rho);
  CHECK(s1.params.edge_resolution == info.planner.edge_resolution);
  CHECK(s1.params.seed == 7);

  // A robot without a planner block (sah_arm3) leaves the paper's defaults.
  io::RobotInfo info3;
  load("sah_arm3", &info3);
  CHECK_FALSE(info3.has_planner_defaults);
  CHECK(info3.planner.delta == PlannerParams{}.delta);
  CHECK(info3.planner.edge_resolution == PlannerParams{}.edge_resolution);
}

TEST_CASE("robot planner defaults: a seed or an unknown key in a robot's planner block is an error naming it") {
  // A copy of sah_tx90 beside a copy of its geometry file (the robot names it relative to itself).
  std::ifstream gin(test::source_dir() + "/config/robots/sah_hand_geometry.json");
  std::ofstream(test::scratch_path("sah_hand_geometry.json")) << gin.rdbuf();
  std::ifstream in(test::source_dir() + "/config/robots/sah_tx90.json");
  const nlohmann::json robot_json = nlohmann::json::parse(in);
  for (const auto& [key, value] : {std::pair<std::string, nlohmann::json>{"seed", 3}, {"deltta", 0.01}}) {
    nlohmann::json j = robot_json;
    j["planner"][key] = value;
    const std::string path = test::scratch_path("tx90_bad_planner.json");
    std::ofstream(path) << j.dump(2);
    std::string message;
    try {
      io::load_robot(path);
    } catch (const io::LoadError& e) {
      message = e.what();
    }
    INFO(message);
    CHECK(message.find("planner." + key) != std::string::npos);
  }
}
