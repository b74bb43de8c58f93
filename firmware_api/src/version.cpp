#include "handplan/handplan.h"

#ifndef HANDPLAN_VERSION_STRING
#define HANDPLAN_VERSION_STRING "0.1.0"
#endif

extern "C" const char* handplan_version(void) { return HANDPLAN_VERSION_STRING; }
extern "C" int handplan_abi_version(void) { return HANDPLAN_ABI_VERSION; }
