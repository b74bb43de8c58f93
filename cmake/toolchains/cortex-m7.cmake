# Bare-metal build for a Cortex-M7 with the double-precision FPU (fpv5-d16,
# hard-float ABI): Debian's arm-none-eabi GCC with newlib-nano. Builds the core
# and the firmware image for QEMU's mps2-an500 board (docs/CROSS.md); no tests,
# no host tools.
#   cmake -S . -B build-cm7 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m7.cmake
# libccd comes from Debian's source package, built in double precision for this
# target by tools/cross/build_libccd_cm7.sh into third_party/cortex-m7 (git-
# ignored), where this file points find_package(ccd) by default.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# No OS to link test programs against: configure checks compile static libraries.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(HANDPLAN_BARE_METAL ON CACHE BOOL "Bare-metal build: the core and the firmware image only")

# -ffunction-sections -fdata-sections with --gc-sections: whatever the image
# does not reach is dropped (libccd's EPA, which allocates, shares mpr.c's and
# ccd.c's objects with the functions the core calls). -ffp-contract=off as on
# the host: the M7's FPU has fused multiply-add, which would change rounding.
set(_hp_cpu "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# -D_GNU_SOURCE: g++ predefines it on Linux, so the core's code sees the same
# <cmath> there and here (M_PI and friends; newlib hides them otherwise).
set(_hp_common "${_hp_cpu} -ffunction-sections -fdata-sections -ffp-contract=off -D_GNU_SOURCE")
set(CMAKE_C_FLAGS_INIT "${_hp_common}")
set(CMAKE_ASM_FLAGS_INIT "${_hp_cpu}")
# No exceptions, no RTTI, and no guard calls or atexit registrations for
# static objects (there is one thread and no exit path that runs destructors).
# -Wno-error=maybe-uninitialized: arm-none-eabi GCC 12 at -O3 reports Eigen
# temporaries that are fully assigned (pmd_model.cpp's Gram matrix) as maybe
# uninitialized; it stays a visible warning, not a build failure.
set(CMAKE_CXX_FLAGS_INIT "${_hp_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -Wno-error=maybe-uninitialized")
# newlib-nano; the board's own startup file and linker script (no crt0, no
# syscall stubs: anything that needs an OS service fails to link).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_hp_cpu} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Libraries and headers for the target: only under the prefixes named here
# (the git-ignored libccd build), never the host's /usr; programs are the host's.
set(HANDPLAN_CM7_PREFIX "${CMAKE_CURRENT_LIST_DIR}/../../third_party/cortex-m7" CACHE PATH
    "Prefix holding libccd built for the Cortex-M7 (tools/cross/build_libccd_cm7.sh)")
set(ccd_DIR "${HANDPLAN_CM7_PREFIX}/lib/ccd" CACHE PATH "libccd (double precision) for the Cortex-M7")
# (libccd's own build, from build_libccd_cm7.sh, sets HANDPLAN_BUILDING_LIBCCD;
# its configure checks see it too.)
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES HANDPLAN_BUILDING_LIBCCD)
if(NOT HANDPLAN_BUILDING_LIBCCD AND NOT EXISTS "${ccd_DIR}/ccd-config.cmake")
  message(WARNING "libccd for the Cortex-M7 is not in ${HANDPLAN_CM7_PREFIX}: run "
                  "tools/cross/build_libccd_cm7.sh first (it builds Debian's libccd source package there)")
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH "${HANDPLAN_CM7_PREFIX}")
