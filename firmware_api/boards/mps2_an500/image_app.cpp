#include "image_app.hpp"

#include <new>

#include "embedded_scenario.hpp"
#include "handplan/firmware_bindings.hpp"
#include "image_devices.hpp"
#include "plan_json.hpp"

namespace handplan::board {
namespace {

// Constructed in place at run time, never destroyed: no static constructors
// to order, nothing registered with atexit.
template <class T>
struct InPlace {
  alignas(T) unsigned char bytes[sizeof(T)];
  T& make() noexcept { return *new (bytes) T(); }
};

InPlace<handplan_robot> g_robot;  // the embedded robot (handplan_init copies it)
InPlace<PlanRequest> g_request;
const PlanRequest* g_req = nullptr;  // the embedded query, once made
handplan_hal g_hal;
double g_path[kImagePathWaypoints * kMaxDofs];

// The C API passes the seed, the check budget, the dimension cap and the edge
// mode; everything else is the planners' default.
bool params_match_api(const PlannerParams& p) noexcept {
  PlannerParams d;
  d.seed = p.seed;
  d.max_checks = p.max_checks;
  d.max_dimension = p.max_dimension;
  d.mode = p.mode;
  return p.delta == d.delta && p.n_per_dim == d.n_per_dim && p.rho == d.rho && p.max_trials == d.max_trials &&
         p.layer_trial_budget == d.layer_trial_budget && p.layer_trial_budget_dims == d.layer_trial_budget_dims &&
         p.max_nodes == d.max_nodes && p.k_neighbors == d.k_neighbors && p.edge_resolution == d.edge_resolution &&
         p.ordering == d.ordering && p.lazy_order == d.lazy_order && p.smoothing == d.smoothing && p.smoothing_attempts == d.smoothing_attempts &&
         p.rrt_step == d.rrt_step && p.connect_stall == d.connect_stall && p.connect_shortcut_gain == d.connect_shortcut_gain;
}

std::uint64_t now(TickSource ticks) noexcept { return ticks != nullptr ? ticks() : 0; }

ImageRun fail(ImageRun run, const char* call, handplan_status st) noexcept {
  run.failed_call = call;
  run.status = st;
  return run;
}

}  // namespace

ImageRun plan_embedded(std::int64_t step_budget, TickSource ticks) noexcept {
  ImageRun run;
  const embedded::ScenarioInfo& info = embedded::kScenario;
  handplan_robot& robot = g_robot.make();
  PlanRequest& req = g_request.make();
  g_req = &req;
  embedded::fill_robot(robot.model);
  embedded::fill_request(req);
  run.params_match = params_match_api(req.params);
  if (info.max_velocity == nullptr) return fail(run, "limits (the robot has no limits file)", HANDPLAN_ERR_INVALID_ARGUMENT);

  // The devices (the SIL mock, or a board's) start at the query's start posture.
  double period = 0.0;
  const char* failed = nullptr;
  const Status dst =
      make_devices(robot.model, req.start.data(), robot.model.dof_count, &g_hal.devices, &period, &failed);
  if (dst != Status::Ok) return fail(run, failed, static_cast<handplan_status>(static_cast<int>(dst)));

  handplan_config config;
  handplan_default_config(&config);
#ifdef HANDPLAN_IMAGE_PLANNER
  config.planner = HANDPLAN_IMAGE_PLANNER;  // an image of the other planner (the board's CMakeLists)
#endif
  run.planner = config.planner;
  config.robot = &robot;
  config.hal = &g_hal;
  config.arm_dofs = robot.model.arm_dofs;
  config.hand_dofs = kHandDofs;
  config.period = period;
  config.max_velocity = info.max_velocity;
  config.max_acceleration = info.max_acceleration;
  config.max_jerk = info.max_jerk;
  config.limit_count = robot.model.dof_count;
  std::uint64_t t0 = now(ticks);
  handplan_status st = handplan_init(&config);
  std::uint64_t t1 = now(ticks);
  run.init_ticks = t1 - t0;
  if (st != HANDPLAN_OK) return fail(run, "handplan_init", st);
  // The scene as constant data (embedded::kObstacles, in flash): the API copies it.
  t0 = now(ticks);
  st = handplan_set_scene(embedded::kObstacles, embedded::kObstacleCount);
  t1 = now(ticks);
  run.set_scene_ticks = t1 - t0;
  if (st != HANDPLAN_OK) return fail(run, "handplan_set_scene", st);

  handplan_plan_request r;
  handplan_default_plan_request(&r);
  r.start = req.start.data();
  r.goal = req.goal.data();
  r.dof_count = robot.model.dof_count;
  r.seed = req.params.seed;
  r.max_checks = req.params.max_checks;
  r.max_dimension = req.params.max_dimension;
  r.edge_mode = req.params.mode == EdgeMode::Paper ? HANDPLAN_EDGES_PAPER : HANDPLAN_EDGES_LAZY;

  t0 = now(ticks);
  st = handplan_plan_begin(&r);
  t1 = now(ticks);
  run.plan_ticks += t1 - t0;
  run.max_step_ticks = t1 - t0;
  if (st != HANDPLAN_OK) return fail(run, "handplan_plan_begin", st);
  do {
    t0 = now(ticks);
    st = handplan_plan_step(step_budget);
    t1 = now(ticks);
    run.plan_ticks += t1 - t0;
    if (t1 - t0 > run.max_step_ticks) run.max_step_ticks = t1 - t0;
    ++run.steps;
  } while (st == HANDPLAN_IN_PROGRESS);
  run.status = st;

  handplan_get_plan_info(&run.info);
  if (run.info.solved != 0) {
    const handplan_status pst = handplan_get_path(g_path, kImagePathWaypoints, &run.waypoint_count);
    if (pst != HANDPLAN_OK) return fail(run, "handplan_get_path", pst);
  }
  return run;
}

ExecuteRun execute_embedded(int max_cycles, TickSource ticks) noexcept {
  ExecuteRun run;
  std::uint64_t t0 = now(ticks);
  run.status = handplan_execute();
  std::uint64_t t1 = now(ticks);
  run.execute_ticks = t1 - t0;
  if (run.status != HANDPLAN_OK) return run;
  handplan_execution_info info;
  if (handplan_get_execution(&info) == HANDPLAN_OK) run.trajectory_duration = info.trajectory_duration;
  while (run.cycles < max_cycles) {
    t0 = now(ticks);
    run.status = handplan_tick();
    t1 = now(ticks);
    ++run.cycles;
    run.tick_ticks += t1 - t0;
    if (t1 - t0 > run.max_tick_ticks) run.max_tick_ticks = t1 - t0;
    if (!step_devices()) run.contact = true;
    if (handplan_get_execution(&info) != HANDPLAN_OK) break;
    if (info.state == HANDPLAN_STATE_FAULTED) break;
    if (info.state == HANDPLAN_STATE_IDLE && run.status != HANDPLAN_IN_PROGRESS) {
      run.goal_reached = info.goal_reached != 0;
      break;
    }
  }
  return run;
}

const double* image_path() noexcept { return g_path; }

void write_image_result(JsonWriter& w, const ImageRun& run, double time_us) noexcept {
  const handplan_plan_info& i = run.info;
  const PlanSummary s{i.solved != 0, static_cast<Status>(i.status), i.dimension, i.nodes, i.edges,
                      i.collision_checks, i.path_length, i.k_max};
  PathView path;
  path.q_rad = g_path;
  path.waypoints = s.solved ? run.waypoint_count : 0;
  path.dof_count = run.info.dof_count;
  PlanJsonMeta meta;
  meta.planner = handplan_planner_name(run.planner);
  if (g_req != nullptr) {
    meta.mode = g_req->params.mode == EdgeMode::Paper ? "paper" : "lazy";
    meta.seed = g_req->params.seed;
  }
  meta.time_us = time_us;
  write_plan_members(w, embedded::kScenario, s, path, meta);
}

void finish_embedded() noexcept { handplan_shutdown(); }

}  // namespace handplan::board
