/* handplan firmware API: plan and execute hand-arm motions from a controller.
 * Compiles on its own as C99 (-pedantic) and as C++.
 *
 * One static context (no handles, no heap, nothing thrown): init once with a
 * robot, its devices and limits; set the scene; plan in bounded steps spread
 * over control cycles; execute; tick once per control period. docs/FIRMWARE.md
 * has the state machine, the tick's order of work and the thread model:
 *
 *   - Every call except handplan_plan_cancel() and the *_name / version
 *     functions must come from one thread (the control thread), never
 *     concurrently. None is re-entrant; none blocks or sleeps.
 *   - handplan_plan_cancel() may be called from any thread or an interrupt
 *     (it sets an atomic flag the planner polls between samples).
 *   - handplan_tick() does a bounded amount of work (one HAL read and write,
 *     one trajectory sample); handplan_plan_step() works until about
 *     `check_budget` collision checks are spent (a unit of work without a
 *     check counts as one, and a graph search only opens a step). A
 *     controller calls tick() first in each period, then plan_step() with
 *     what time is left.
 *
 * Units: angles in rad, lengths in m, times in s. Joint vectors are in the
 * planner's configuration order: the arm's joints in chain order, then the 13
 * SAH DOF (thumb_rotation, thumb_abduction, thumb_proximal, thumb_medial,
 * index_abduction, index_proximal, index_medial, middle_..., ring_...). */
#ifndef HANDPLAN_HANDPLAN_FIRMWARE_H
#define HANDPLAN_HANDPLAN_FIRMWARE_H

#include <stdint.h>

#include "handplan/handplan_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a struct layout or a function signature of this API
 * changes; the structs carry it and init / plan_begin refuse other values. */
#define HANDPLAN_ABI_VERSION 3

/* The library's version, "MAJOR.MINOR.PATCH"; a static string. */
const char* handplan_version(void);
/* The ABI version the library was built with (compare with HANDPLAN_ABI_VERSION). */
int handplan_abi_version(void);
/* Largest DOF count of a robot (arm joints + 13): 20, or 16 in the MCU
 * capacity profile (HANDPLAN_MCU_PROFILE, which the build passes to every
 * user of the library; handplan/config/capacities.hpp). */
#if defined(HANDPLAN_MCU_PROFILE) && HANDPLAN_MCU_PROFILE
#define HANDPLAN_MAX_DOFS 16
#else
#define HANDPLAN_MAX_DOFS 20
#endif

/* A robot model (kinematics, joint ranges, collision shapes, PMD model).
 * Opaque in C; built in C++ (firmware_bindings.hpp: a handplan::RobotModel
 * loaded on the host by tools/io, or generated at build time for an image). */
typedef struct handplan_robot handplan_robot;
/* The devices: the arm driver, the SAH hand driver and the e-stop input as
 * hal/ function tables (firmware_bindings.hpp: a handplan::hal::RobotHal). */
typedef struct handplan_hal handplan_hal;

/* Run-time capacities, at most the build's (handplan_build_capacities()). */
typedef struct handplan_capacities {
  int max_roadmap_nodes;   /* 0: the build's maximum */
  int max_path_waypoints;  /* 0: the build's maximum */
  int max_obstacles;       /* 0: the build's maximum */
} handplan_capacities;

/* The planner a context plans with (docs/PLANNER.md says which to choose when). */
typedef enum handplan_planner {
  HANDPLAN_PLANNER_PMD_CONNECT = 0, /* the default: RRT-Connect with the hand in the PMD
                                       subspace SC^j and the arm free (it detours) */
  HANDPLAN_PLANNER_PMD = 1          /* the paper's FIND PATH: the arm near the start-goal line */
} handplan_planner;
/* "pmd-connect", "pmd" (the `handplan plan --planner` names; "unknown_planner"
 * for another value). A static string. */
const char* handplan_planner_name(int planner);
/* 1 if this library plans with `planner`, else 0. The full library
 * (handplan::firmware_api) has both planners; handplan::firmware_api_connect_only
 * has only HANDPLAN_PLANNER_PMD_CONNECT (no FIND PATH roadmap in its context:
 * the build for a 512 KiB part), and its init refuses HANDPLAN_PLANNER_PMD with
 * HANDPLAN_ERR_INVALID_ARGUMENT. */
int handplan_planner_built(int planner);

typedef struct handplan_config {
  int abi_version;                 /* HANDPLAN_ABI_VERSION */
  const handplan_robot* robot;     /* copied by init */
  const handplan_hal* hal;         /* the tables are copied; the drivers must outlive the context */
  int arm_dofs;                    /* must equal the robot's */
  int hand_dofs;                   /* must be 13 */
  double period;                   /* s, the tick period (e.g. 0.001); finite, > 0 */
  /* Execution limits per DOF, limit_count = arm_dofs + hand_dofs values each. */
  const double* max_velocity;      /* rad/s, > 0 */
  const double* max_acceleration;  /* rad/s^2, > 0 */
  const double* max_jerk;          /* rad/s^3, > 0; NULL: not jerk-limited (trapezoids) */
  int limit_count;
  double following_error_limit;    /* rad: |setpoint - measured| beyond it on any joint ... */
  int following_error_cycles;      /* ... for this many consecutive ticks is a fault */
  int heartbeat_timeout_cycles;    /* a device heartbeat unchanged this long is a fault */
  double start_tolerance;          /* rad: execute needs the robot this close to the path's start */
  double rest_velocity;            /* rad/s: below it on every joint the robot counts as at rest */
  int planner;                     /* handplan_planner; 0: HANDPLAN_PLANNER_PMD_CONNECT */
  handplan_capacities capacities;
} handplan_config;

/* Fills *config with abi_version and the defaults: period 0.001 s, following
 * error 0.02 rad for 3 cycles, heartbeat timeout 20 cycles, start tolerance
 * 0.01 rad, rest velocity 0.03 rad/s (above the sensors' velocity noise),
 * planner HANDPLAN_PLANNER_PMD_CONNECT, capacities 0 (the build's); robot,
 * hal and the limits NULL (the caller must set them). */
void handplan_default_config(handplan_config* config);
/* The capacities this build was compiled with. */
handplan_status handplan_build_capacities(handplan_capacities* out);

/* Copies the robot, binds the devices (configure, activate), reads their
 * state and holds the robot where it is. Errors: INVALID_ARGUMENT (null, a
 * wrong size, a limit that is not finite and positive, a bad period, an
 * unknown planner),
 * ABI_MISMATCH, CAPACITY_EXHAUSTED (a capacity above the build's), HAL (a
 * device refused a transition, or its joint count differs from the robot's),
 * BUSY (already initialized: shutdown first). */
handplan_status handplan_init(const handplan_config* config);
/* Deactivates and shuts the devices down; the context returns to
 * uninitialized. NOT_INITIALIZED if it was not. */
handplan_status handplan_shutdown(void);

/* ---- the scene ---------------------------------------------------------------- */
typedef enum handplan_shape_type {
  HANDPLAN_SHAPE_SPHERE = 0,    /* radius */
  HANDPLAN_SHAPE_CAPSULE = 1,   /* radius, half_length along the local z axis */
  HANDPLAN_SHAPE_CYLINDER = 2,  /* radius, half_length along the local z axis */
  HANDPLAN_SHAPE_BOX = 3,       /* half_extents */
  HANDPLAN_SHAPE_CONVEX = 4     /* the hull of `vertex_count` vertices (x, y, z triplets, local frame) */
} handplan_shape_type;

typedef struct handplan_obstacle {
  const char* name;         /* may be NULL; copied (at most 31 characters) */
  int type;                 /* handplan_shape_type */
  double radius;
  double half_length;
  double half_extents[3];
  const double* vertices;   /* convex only; copied */
  int vertex_count;
  double position[3];       /* the obstacle frame in the world (the robot's base frame) */
  double rotation[9];       /* row-major rotation matrix, world from obstacle */
} handplan_obstacle;

/* Sets or replaces the scene (0 obstacles: empty). Errors: INVALID_ARGUMENT
 * (null with count > 0, an unknown type, a size not finite and positive, a
 * rotation that is not orthonormal within 1e-6), CAPACITY_EXHAUSTED, BUSY
 * (planning or executing), NOT_INITIALIZED. On error the old scene stays. */
handplan_status handplan_set_scene(const handplan_obstacle* obstacles, int count);

/* ---- planning ------------------------------------------------------------------ */
typedef enum handplan_edge_mode {
  HANDPLAN_EDGES_LAZY = 0,   /* edges checked when the search uses them (the default) */
  HANDPLAN_EDGES_PAPER = 1   /* every edge checked when added, as the paper's FIND PATH */
} handplan_edge_mode;

typedef struct handplan_plan_request {
  int abi_version;           /* HANDPLAN_ABI_VERSION */
  const double* start;       /* dof_count values; NULL: the measured position, moved onto the
                                PMD map and into the ranges if that is within start_tolerance */
  const double* goal;        /* dof_count values */
  int dof_count;             /* arm_dofs + 13 */
  uint64_t seed;             /* the planner's random stream: same seed, same path */
  int64_t max_checks;        /* total collision-check budget; 0: none */
  int max_dimension;         /* highest PMD dimension j to try (PMD-Connect: its last stage); 0: all */
  int edge_mode;             /* handplan_edge_mode (FIND PATH's roadmap edges; PMD-Connect ignores it) */
} handplan_plan_request;

/* Fills *request with abi_version and the defaults (seed 1, lazy edges, no
 * limits); start, goal NULL, dof_count 0. */
void handplan_default_plan_request(handplan_plan_request* request);

/* Starts a query with the configuration's planner. Errors: INVALID_ARGUMENT,
 * ABI_MISMATCH, OUT_OF_RANGE, NOT_IN_PMD_MAP, START_IN_COLLISION,
 * GOAL_IN_COLLISION, CAPACITY_EXHAUSTED (FIND PATH: the line needs more arm
 * layers than the build holds), BUSY (executing), NOT_INITIALIZED, FAULTED.
 * A query already in progress is abandoned. Ok: call plan_step(). */
handplan_status handplan_plan_begin(const handplan_plan_request* request);
/* Works until about `check_budget` collision checks more are spent (0: to
 * the end; a unit of work that makes no check, such as connecting a node in
 * lazy mode, counts as one check; a graph search runs only at the start of
 * a step; a step may overrun by one unit of work, at most k edges) and
 * returns IN_PROGRESS, or the query's end: OK (solved), NO_PATH,
 * ARM_TUBE_BLOCKED (FIND PATH only: proven unsolvable with the arm near its
 * line; PMD-Connect can detour), BUDGET_EXHAUSTED, CANCELLED,
 * CAPACITY_EXHAUSTED. After
 * the end it returns the same status again. NO_PLAN if no query was begun. */
handplan_status handplan_plan_step(int64_t check_budget);
/* Asks the query in progress to stop at its next sample (any thread). */
handplan_status handplan_plan_cancel(void);

typedef struct handplan_plan_info {
  int status;                /* the query's status so far (IN_PROGRESS while planning) */
  int solved;                /* 1: a path is ready */
  int dimension;             /* the PMD dimension j that solved it (PMD-Connect: its stage) */
  int nodes;
  int edges;
  int64_t collision_checks;
  double path_length;        /* normalized joint units, as `handplan plan --json` */
  int waypoint_count;
  int dof_count;
  int k_max;                 /* FIND PATH: arm configurations on the line (PMD-Connect: 0) */
} handplan_plan_info;

/* The current (or last) query's figures. NOT_INITIALIZED, INVALID_ARGUMENT (null). */
handplan_status handplan_get_plan_info(handplan_plan_info* out);
/* Copies the solved path: waypoint i at waypoints[i * dof_count], in rad; the
 * first and last waypoints are the request's start and goal exactly.
 * *waypoint_count receives the count. NO_PLAN (nothing solved),
 * CAPACITY_EXHAUSTED (max_waypoints too small: *waypoint_count says how many
 * are needed, nothing is copied), INVALID_ARGUMENT (null). */
handplan_status handplan_get_path(double* waypoints, int max_waypoints, int* waypoint_count);

/* ---- execution ----------------------------------------------------------------- */
typedef enum handplan_state {
  HANDPLAN_STATE_UNINITIALIZED = 0,
  HANDPLAN_STATE_IDLE = 1,       /* holding position (a query may be in progress) */
  HANDPLAN_STATE_EXECUTING = 2,  /* following the trajectory */
  HANDPLAN_STATE_STOPPING = 3,   /* braking along the path (a stop request or a fault) */
  HANDPLAN_STATE_FAULTED = 4     /* stopped after a fault: handplan_recover() */
} handplan_state;

/* Times the solved path (stop-and-go, jerk-limited, whole periods) and starts
 * following it from the next tick. NO_PLAN, NOT_AT_START (the measured
 * position is farther than start_tolerance from the path's start), BUSY
 * (already executing), FAULTED, NOT_INITIALIZED, CAPACITY_EXHAUSTED,
 * INVALID_ARGUMENT (the trajectory could not be timed). */
handplan_status handplan_execute(void);
/* Controlled stop of the execution: brakes along the current segment within
 * its limits; tick then returns STOPPED once at rest. OK (also when idle). */
handplan_status handplan_stop(void);

/* Once per control period: reads the devices, checks them (faults, e-stop,
 * heartbeats, following error), writes the next setpoint. Returns
 * IN_PROGRESS while moving, OK at rest (idle, or the goal reached: see
 * handplan_get_execution), STOPPED when a requested stop has come to rest,
 * and a FAULT_* code from the tick that detects a fault on: the robot is then
 * stopped under control and every later tick returns the same code until
 * handplan_recover(). NOT_INITIALIZED before init. */
handplan_status handplan_tick(void);
/* After a fault, once at rest: recovers the devices (recover, configure,
 * activate), holds where the robot is, and returns to idle. The fault's code
 * again if a device refuses (e.g. the e-stop is still pressed); BUSY while
 * still braking; OK when there was nothing to recover. */
handplan_status handplan_recover(void);

typedef struct handplan_execution_info {
  int state;                    /* handplan_state */
  int last_tick;                /* what the last tick returned */
  int fault;                    /* the fault that stopped the robot (HANDPLAN_OK: none) */
  uint32_t fault_flags;         /* the devices' fault bits when it was detected (hal/faults.hpp) */
  int fault_joint;              /* the joint (configuration order) it concerns, or -1 */
  int64_t cycle;                /* ticks since init */
  int64_t fault_cycle;          /* the tick that detected the fault (-1: none) */
  int64_t rest_cycle;           /* the first tick at rest after a stop or fault (-1: not yet) */
  int goal_reached;             /* 1 once the last execution ended at its goal, at rest */
  double trajectory_time;       /* s into the trajectory */
  double trajectory_duration;   /* s */
  double following_error;       /* rad, max over the joints at this tick */
  int following_error_joint;
  double max_following_error;   /* rad, since the execution started */
  int dof_count;
  double position[HANDPLAN_MAX_DOFS];  /* measured at this tick */
  double velocity[HANDPLAN_MAX_DOFS];  /* measured */
  double setpoint[HANDPLAN_MAX_DOFS];  /* commanded at this tick */
} handplan_execution_info;

/* NOT_INITIALIZED (state UNINITIALIZED is still written), INVALID_ARGUMENT (null). */
handplan_status handplan_get_execution(handplan_execution_info* out);
/* "uninitialized", "idle", "executing", "stopping", "faulted". */
const char* handplan_state_name(int state);

#ifdef __cplusplus
}
#endif

#endif /* HANDPLAN_HANDPLAN_FIRMWARE_H */
