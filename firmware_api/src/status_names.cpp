// Names of the firmware API's codes and states.
#include "handplan/handplan_firmware.h"
#include "handplan/handplan_status.h"

extern "C" const char* handplan_status_name(int status) {
  switch (status) {
    case HANDPLAN_OK: return "ok";
    case HANDPLAN_NO_PATH: return "no_path";
    case HANDPLAN_ARM_TUBE_BLOCKED: return "arm_tube_blocked";
    case HANDPLAN_BUDGET_EXHAUSTED: return "budget_exhausted";
    case HANDPLAN_CANCELLED: return "cancelled";
    case HANDPLAN_IN_PROGRESS: return "in_progress";
    case HANDPLAN_STOPPED: return "stopped";
    case HANDPLAN_ERR_INVALID_ARGUMENT: return "invalid_argument";
    case HANDPLAN_ERR_OUT_OF_RANGE: return "out_of_range";
    case HANDPLAN_ERR_NOT_IN_PMD_MAP: return "not_in_pmd_map";
    case HANDPLAN_ERR_START_IN_COLLISION: return "start_in_collision";
    case HANDPLAN_ERR_GOAL_IN_COLLISION: return "goal_in_collision";
    case HANDPLAN_ERR_CAPACITY_EXHAUSTED: return "capacity_exhausted";
    case HANDPLAN_ERR_NUMERICAL_FAILURE: return "numerical_failure";
    case HANDPLAN_ERR_NOT_INITIALIZED: return "not_initialized";
    case HANDPLAN_ERR_BUSY: return "busy";
    case HANDPLAN_ERR_NO_PLAN: return "no_plan";
    case HANDPLAN_ERR_NOT_AT_START: return "not_at_start";
    case HANDPLAN_ERR_HAL: return "hal_error";
    case HANDPLAN_ERR_ABI_MISMATCH: return "abi_mismatch";
    case HANDPLAN_ERR_FAULTED: return "faulted";
    case HANDPLAN_FAULT_COMM_LOST: return "fault_comm_lost";
    case HANDPLAN_FAULT_WATCHDOG: return "fault_watchdog";
    case HANDPLAN_FAULT_STALL: return "fault_stall";
    case HANDPLAN_FAULT_ENCODER_JUMP: return "fault_encoder_jump";
    case HANDPLAN_FAULT_OVER_CURRENT: return "fault_over_current";
    case HANDPLAN_FAULT_OVER_TEMPERATURE: return "fault_over_temperature";
    case HANDPLAN_FAULT_DRIVER_RESET: return "fault_driver_reset";
    case HANDPLAN_FAULT_ESTOP: return "fault_estop";
    case HANDPLAN_FAULT_CONTACT: return "fault_contact";
    case HANDPLAN_FAULT_INVALID_COMMAND: return "fault_invalid_command";
    case HANDPLAN_FAULT_POSITION_LIMIT: return "fault_position_limit";
    case HANDPLAN_FAULT_FOLLOWING_ERROR: return "fault_following_error";
    case HANDPLAN_FAULT_HEARTBEAT: return "fault_heartbeat";
    case HANDPLAN_FAULT_BAD_MEASUREMENT: return "fault_bad_measurement";
    default: break;
  }
  return "unknown_status";
}

extern "C" const char* handplan_planner_name(int planner) {
  switch (planner) {
    case HANDPLAN_PLANNER_PMD_CONNECT: return "pmd-connect";
    case HANDPLAN_PLANNER_PMD: return "pmd";
    default: break;
  }
  return "unknown_planner";
}

extern "C" const char* handplan_state_name(int state) {
  switch (state) {
    case HANDPLAN_STATE_UNINITIALIZED: return "uninitialized";
    case HANDPLAN_STATE_IDLE: return "idle";
    case HANDPLAN_STATE_EXECUTING: return "executing";
    case HANDPLAN_STATE_STOPPING: return "stopping";
    case HANDPLAN_STATE_FAULTED: return "faulted";
    default: break;
  }
  return "unknown_state";
}
