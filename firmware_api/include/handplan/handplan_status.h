/* handplan firmware API: status and error codes.
 * Compiles on its own as C99 (-pedantic) and as C++.
 *
 * Every call of the firmware API returns one of these. Zero and positive
 * values are outcomes, negative values are errors. The planner's codes keep
 * the values of the core's handplan::Status; the API adds its own for misuse
 * and, one code per cause, for the faults that end an execution. */
#ifndef HANDPLAN_HANDPLAN_STATUS_H
#define HANDPLAN_HANDPLAN_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum handplan_status {
  HANDPLAN_OK = 0,                    /* done; plan_step: solved; tick: at rest */
  /* ---- outcomes that are not errors ------------------------------------------- */
  HANDPLAN_NO_PATH = 1,               /* the planner ran to its end without a path */
  HANDPLAN_ARM_TUBE_BLOCKED = 2,      /* FIND PATH: proven that no path exists with the arm within rho of
                                         the start-goal line (it must detour: plan with PMD-Connect) */
  HANDPLAN_BUDGET_EXHAUSTED = 3,      /* the request's max_checks ran out */
  HANDPLAN_CANCELLED = 4,             /* handplan_plan_cancel() */
  HANDPLAN_IN_PROGRESS = 5,           /* plan_step: more to do; tick: moving */
  HANDPLAN_STOPPED = 6,               /* tick: an execution ended at rest by handplan_stop() */

  /* ---- errors: bad input (the core's codes) -------------------------------------- */
  HANDPLAN_ERR_INVALID_ARGUMENT = -1, /* null pointer, wrong size, NaN, bad parameter */
  HANDPLAN_ERR_OUT_OF_RANGE = -2,     /* a joint value outside its range */
  HANDPLAN_ERR_NOT_IN_PMD_MAP = -3,   /* a hand posture the PMD map cannot reach */
  HANDPLAN_ERR_START_IN_COLLISION = -4,
  HANDPLAN_ERR_GOAL_IN_COLLISION = -5,
  HANDPLAN_ERR_CAPACITY_EXHAUSTED = -10, /* a fixed-capacity buffer is full */
  HANDPLAN_ERR_NUMERICAL_FAILURE = -20,

  /* ---- errors: use of the API ---------------------------------------------------- */
  HANDPLAN_ERR_NOT_INITIALIZED = -30, /* handplan_init() has not succeeded */
  HANDPLAN_ERR_BUSY = -31,            /* not allowed now: planning or executing */
  HANDPLAN_ERR_NO_PLAN = -32,         /* no solved plan to return or execute */
  HANDPLAN_ERR_NOT_AT_START = -33,    /* execute: the robot is not at the path's start */
  HANDPLAN_ERR_HAL = -34,             /* a device refused a lifecycle transition or its info */
  HANDPLAN_ERR_ABI_MISMATCH = -35,    /* a struct's abi_version differs from HANDPLAN_ABI_VERSION */
  HANDPLAN_ERR_FAULTED = -36,         /* a fault stopped the robot: handplan_recover() first */

  /* ---- faults: each ends an execution with a controlled stop --------------------- */
  HANDPLAN_FAULT_COMM_LOST = -40,        /* a device stopped answering (communication timeout) */
  HANDPLAN_FAULT_WATCHDOG = -41,         /* a device's watchdog saw no command heartbeat */
  HANDPLAN_FAULT_STALL = -42,            /* a drive reports a stuck joint */
  HANDPLAN_FAULT_ENCODER_JUMP = -43,     /* a drive reports an implausible position change */
  HANDPLAN_FAULT_OVER_CURRENT = -44,
  HANDPLAN_FAULT_OVER_TEMPERATURE = -45,
  HANDPLAN_FAULT_DRIVER_RESET = -46,     /* a device restarted and lost its configuration */
  HANDPLAN_FAULT_ESTOP = -47,            /* the e-stop input is pressed */
  HANDPLAN_FAULT_CONTACT = -48,          /* a device reports a collision */
  HANDPLAN_FAULT_INVALID_COMMAND = -49,  /* a device rejected a command (NaN, infinite, bad mode) */
  HANDPLAN_FAULT_POSITION_LIMIT = -50,   /* a device rejected a command beyond its limits */
  HANDPLAN_FAULT_FOLLOWING_ERROR = -51,  /* measured and commanded positions drifted apart */
  HANDPLAN_FAULT_HEARTBEAT = -52,        /* a device's own heartbeat stopped advancing */
  HANDPLAN_FAULT_BAD_MEASUREMENT = -53   /* a device reported a NaN or infinite position */
} handplan_status;

/* The code's name: "ok", "in_progress", "fault_estop", ... ("unknown_status"
 * for a value that is not a code). A static string. */
const char* handplan_status_name(int status);

#ifdef __cplusplus
}
#endif

#endif /* HANDPLAN_HANDPLAN_STATUS_H */
