/* The firmware API used from C99: misuse answered with codes, names for
 * every code, defaults filled. Exit 0 when every check holds. */
#include <stdio.h>
#include <string.h>

#include "handplan/handplan.h"

static int failures = 0;

static void check(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "c_api_test: FAILED: %s\n", what);
    ++failures;
  }
}

int main(void) {
  handplan_config config;
  handplan_plan_request request;
  handplan_execution_info info;
  handplan_capacities caps;

  check(handplan_abi_version() == HANDPLAN_ABI_VERSION, "abi version");
  check(strlen(handplan_version()) >= 5, "version string");
  check(strcmp(handplan_status_name(HANDPLAN_FAULT_ESTOP), "fault_estop") == 0, "status name");
  check(strcmp(handplan_status_name(777), "unknown_status") == 0, "unknown status name");
  check(strcmp(handplan_state_name(HANDPLAN_STATE_IDLE), "idle") == 0, "state name");

  handplan_default_config(&config);
  check(config.abi_version == HANDPLAN_ABI_VERSION, "default config abi");
  check(config.period > 0.0 && config.robot == NULL && config.hal == NULL, "default config values");
  check(config.planner == HANDPLAN_PLANNER_PMD_CONNECT, "default planner");
  check(strcmp(handplan_planner_name(HANDPLAN_PLANNER_PMD), "pmd") == 0, "planner name");
  check(strcmp(handplan_status_name(HANDPLAN_ARM_TUBE_BLOCKED), "arm_tube_blocked") == 0, "tube status name");
  check(handplan_init(&config) == HANDPLAN_ERR_INVALID_ARGUMENT, "init without robot");
  check(handplan_init(NULL) == HANDPLAN_ERR_INVALID_ARGUMENT, "init(NULL)");

  handplan_default_plan_request(&request);
  check(request.abi_version == HANDPLAN_ABI_VERSION && request.seed == 1u, "default request");
  check(handplan_plan_begin(&request) == HANDPLAN_ERR_NOT_INITIALIZED, "plan before init");
  check(handplan_tick() == HANDPLAN_ERR_NOT_INITIALIZED, "tick before init");
  check(handplan_execute() == HANDPLAN_ERR_NOT_INITIALIZED, "execute before init");
  check(handplan_get_execution(&info) == HANDPLAN_ERR_NOT_INITIALIZED && info.state == HANDPLAN_STATE_UNINITIALIZED,
        "execution info before init");
  check(handplan_build_capacities(&caps) == HANDPLAN_OK && caps.max_roadmap_nodes > 0, "build capacities");
  check(handplan_build_capacities(NULL) == HANDPLAN_ERR_INVALID_ARGUMENT, "capacities(NULL)");
  if (failures == 0) printf("c_api_test: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
