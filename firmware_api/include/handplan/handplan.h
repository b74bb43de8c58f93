/* handplan firmware API: the C ABI a robot controller embeds. One include for
 * all of it: the status codes, the version and the firmware calls. Compiles on
 * its own as C99 (-pedantic) and as C++. */
#ifndef HANDPLAN_HANDPLAN_H
#define HANDPLAN_HANDPLAN_H

#include "handplan/handplan_status.h"
#include "handplan/handplan_firmware.h"

#endif /* HANDPLAN_HANDPLAN_H */
