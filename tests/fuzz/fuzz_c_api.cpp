// The firmware C API's conversions of caller data (handplan.h): the scene
// (handplan_set_scene), the query (handplan_plan_begin and a few bounded
// plan steps) and the configuration (handplan_init), on the SIL rig of
// iros09-scenario2. The input's first byte picks the call (mod 8: 0-2 scene,
// 3-6 query, 7 configuration); the rest is read
// as raw values (doubles with every bit pattern: NaN, infinities, denormals).
// Every call must return a status, never crash; a refused configuration
// leaves the context re-initializable.
#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_support.hpp"
#include "handplan/handplan.h"
#include "sil_rig.hpp"

namespace {

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  template <class T>
  T raw() {
    T v{};
    std::uint8_t bytes[sizeof(T)] = {};
    for (auto& b : bytes) b = byte();
    std::memcpy(&v, bytes, sizeof(T));
    return v;
  }
  // A small integer around a valid value: -2 .. span - 3.
  int small(int span) { return static_cast<int>(byte() % span) - 2; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// The rig's devices cannot be configured again once shut down (their
// lifecycle ends in Finalized): a new configuration gets a new rig.
std::unique_ptr<handplan::controller::SilRig>& rig_slot() {
  static std::unique_ptr<handplan::controller::SilRig> r;
  return r;
}
handplan::controller::SilRig& rig() { return *rig_slot(); }
void new_rig() {
  handplan::controller::RigOptions o;
  o.scenario = handplan::fuzz::config_dir() + "/scenarios/iros09-scenario2.json";
  rig_slot() = std::make_unique<handplan::controller::SilRig>(o);
}

// A fresh rig, initialized with its own configuration and scene.
void init_good() {
  (void)handplan_shutdown();
  new_rig();
  const handplan_config config = rig().config();
  if (handplan_init(&config) != HANDPLAN_OK) __builtin_trap();
  const auto& obstacles = rig().obstacles();
  if (handplan_set_scene(obstacles.data(), static_cast<int>(obstacles.size())) != HANDPLAN_OK) __builtin_trap();
}

void fuzz_scene(Reader& in) {
  constexpr int kMaxFuzzObstacles = 70;  // a few past the build's 64
  static std::array<handplan_obstacle, kMaxFuzzObstacles> obstacles;
  static std::array<std::array<double, 3 * 56>, kMaxFuzzObstacles> vertices;
  static std::array<std::array<char, 40>, kMaxFuzzObstacles> names;
  const int count = in.small(kMaxFuzzObstacles + 3);
  for (int i = 0; i < std::max(count, 0); ++i) {
    handplan_obstacle& o = obstacles[static_cast<std::size_t>(i)];
    o = handplan_obstacle{};
    const std::uint8_t flags = in.byte();
    o.type = flags & 0x80 ? in.raw<int>() : static_cast<int>(flags % 6);
    o.radius = in.raw<double>();
    o.half_length = in.raw<double>();
    for (double& v : o.half_extents) v = in.raw<double>();
    for (double& v : o.position) v = in.raw<double>();
    for (double& v : o.rotation) v = in.raw<double>();
    if (flags & 0x40) {  // an identity rotation, so that the sizes and vertices get checked
      std::fill(std::begin(o.rotation), std::end(o.rotation), 0.0);
      o.rotation[0] = o.rotation[4] = o.rotation[8] = 1.0;
    }
    o.vertex_count = in.small(56);
    if (flags & 0x20) {
      auto& v = vertices[static_cast<std::size_t>(i)];
      for (int k = 0; k < 3 * std::clamp(o.vertex_count, 0, 56); ++k) v[static_cast<std::size_t>(k)] = in.raw<double>();
      o.vertices = v.data();
    }
    if (flags & 0x10) {
      auto& n = names[static_cast<std::size_t>(i)];
      for (char& c : n) c = static_cast<char>(in.byte());
      n.back() = '\0';
      o.name = n.data();
    }
  }
  (void)handplan_set_scene(in.byte() & 1 ? nullptr : obstacles.data(), count);
}

void fuzz_plan(Reader& in) {
  const handplan_plan_request good = rig().request();
  handplan_plan_request r = good;
  std::array<double, HANDPLAN_MAX_DOFS> start{}, goal{};
  const std::uint8_t flags = in.byte();
  for (int i = 0; i < good.dof_count; ++i) {
    start[static_cast<std::size_t>(i)] = flags & 1 ? in.raw<double>() : good.start[i] + 1e-3 * in.small(7);
    goal[static_cast<std::size_t>(i)] = flags & 2 ? in.raw<double>() : good.goal[i] + 1e-3 * in.small(7);
  }
  r.start = flags & 4 ? nullptr : start.data();
  r.goal = flags & 8 ? nullptr : goal.data();
  if (flags & 16) r.dof_count = in.small(HANDPLAN_MAX_DOFS + 5);
  r.seed = in.raw<std::uint64_t>();
  r.max_checks = flags & 32 ? in.raw<std::int64_t>() : in.byte() * 20;
  r.max_dimension = flags & 64 ? in.raw<int>() : in.small(15);
  r.edge_mode = flags & 128 ? in.raw<int>() : in.byte() % 2;
  if (handplan_plan_begin(&r) != HANDPLAN_OK) return;
  for (int step = 0; step < 4; ++step) {
    const std::int64_t budget = static_cast<std::int8_t>(in.byte());  // negative: refused
    if (handplan_plan_step(budget == 0 ? 1 : budget) != HANDPLAN_IN_PROGRESS) break;
  }
  handplan_plan_info info{};
  (void)handplan_get_plan_info(&info);
  std::array<double, 64 * HANDPLAN_MAX_DOFS> path{};
  int count = 0;
  (void)handplan_get_path(path.data(), in.small(66), &count);
}

void fuzz_config(Reader& in) {
  (void)handplan_shutdown();
  new_rig();
  handplan_config c = rig().config();
  static std::array<double, HANDPLAN_MAX_DOFS> velocity{}, acceleration{}, jerk{};
  const std::uint8_t flags = in.byte();
  if (flags & 1) c.arm_dofs = in.small(12);
  if (flags & 2) c.hand_dofs = in.small(18);
  if (flags & 4) c.period = in.raw<double>();
  if (flags & 8) c.limit_count = in.small(25);
  for (int i = 0; i < HANDPLAN_MAX_DOFS; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    velocity[k] = flags & 16 ? in.raw<double>() : (i < c.limit_count ? c.max_velocity[i] : 1.0);
    acceleration[k] = flags & 16 ? in.raw<double>() : (i < c.limit_count ? c.max_acceleration[i] : 1.0);
    jerk[k] = flags & 16 ? in.raw<double>() : (i < c.limit_count ? c.max_jerk[i] : 1.0);
  }
  c.max_velocity = velocity.data();
  c.max_acceleration = acceleration.data();
  c.max_jerk = flags & 32 ? nullptr : jerk.data();
  if (flags & 64) {
    c.following_error_limit = in.raw<double>();
    c.following_error_cycles = in.raw<int>();
    c.heartbeat_timeout_cycles = in.raw<int>();
    c.start_tolerance = in.raw<double>();
    c.rest_velocity = in.raw<double>();
  }
  if (flags & 128) {
    c.capacities.max_roadmap_nodes = in.raw<int>();
    c.capacities.max_path_waypoints = in.raw<int>();
    c.capacities.max_obstacles = in.raw<int>();
    c.abi_version = in.byte() & 1 ? in.raw<int>() : c.abi_version;
  }
  if (handplan_init(in.byte() == 0 ? nullptr : &c) != HANDPLAN_OK) init_good();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    init_good();
    return true;
  }();
  (void)ready;
  Reader in(data, size);
  // A new configuration costs a new rig and the collision world's self-pair
  // proof: one input in eight.
  switch (in.byte() % 8) {
    case 0: case 1: case 2: fuzz_scene(in); break;
    case 7: fuzz_config(in); break;
    default: fuzz_plan(in); break;
  }
  return 0;
}
