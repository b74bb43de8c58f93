/* handplan firmware API: the C ABI a robot controller embeds.
 * This header compiles on its own as C99 (-pedantic) and as C++.
 * So far it carries the version; the planning, execution and tick calls come
 * with the hardware-side work (see docs/ARCHITECTURE.md). */
#ifndef HANDPLAN_HANDPLAN_H
#define HANDPLAN_HANDPLAN_H

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a struct layout or a function signature of this API changes. */
#define HANDPLAN_ABI_VERSION 1

/* The library's version, "MAJOR.MINOR.PATCH"; a static string. */
const char* handplan_version(void);
/* The ABI version the library was built with (compare with HANDPLAN_ABI_VERSION). */
int handplan_abi_version(void);

#ifdef __cplusplus
}
#endif

#endif /* HANDPLAN_HANDPLAN_H */
