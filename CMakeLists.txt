cmake_minimum_required(VERSION 3.25)
project(handplan VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Heap-free PMD-subspace motion planner for anthropomorphic hand-arm systems")

# ---- options ---------------------------------------------------------------
# Cross builds (cmake/toolchains/, docs/CROSS.md) leave out what belongs to the
# host: the Google Benchmark timings (and the OMPL comparison) stay off there.
# A bare-metal build (cortex-m7.cmake sets HANDPLAN_BARE_METAL) has no OS:
# only the core and the firmware image, no tests or tools.
set(_hp_host_default ON)
if(CMAKE_CROSSCOMPILING)
  set(_hp_host_default OFF)
endif()
set(_hp_hosted_default ON)
if(HANDPLAN_BARE_METAL)
  set(_hp_hosted_default OFF)
endif()
option(HANDPLAN_BUILD_TESTS "Build the doctest suites" ${_hp_hosted_default})
option(HANDPLAN_BUILD_TOOLS "Build the host tools (CLI, fitting tools, benchmarks)" ${_hp_hosted_default})
option(HANDPLAN_BUILD_BENCHMARKS "Build Google Benchmark micro-benchmarks" ${_hp_host_default})
# The microcontroller capacity profile (config/include/handplan/config/
# capacities.hpp, docs/FIRMWARE.md "The MCU profile"): on by default in a
# bare-metal build, off on the host, whose plans need the larger capacities.
set(_hp_mcu_default OFF)
if(HANDPLAN_BARE_METAL)
  set(_hp_mcu_default ON)
endif()
option(HANDPLAN_MCU_PROFILE "Smaller compile-time capacities sized for a microcontroller (512 KiB of RAM)" ${_hp_mcu_default})
option(HANDPLAN_WERROR "Treat warnings in project code as errors" OFF)
option(HANDPLAN_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# The libFuzzer targets (tests/fuzz/, docs/FUZZING.md) need clang; the same
# build serves the sanitizer suites: it implies HANDPLAN_SANITIZE and adds
# libFuzzer's coverage instrumentation to every target.
option(HANDPLAN_FUZZ "Build the libFuzzer targets (clang, ASan + UBSan)" OFF)
if(HANDPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HANDPLAN_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  set(HANDPLAN_SANITIZE ON CACHE BOOL "" FORCE)
endif()
# The developer's programs (tools/fit, tools/dev, the scene makers in
# tools/scenes) are run by hand on the host and by no test: cross and
# sanitizer builds leave them out (a third of the build's CPU time).
set(_hp_dev_default ${_hp_host_default})
if(HANDPLAN_SANITIZE)
  set(_hp_dev_default OFF)
endif()
option(HANDPLAN_BUILD_DEV_TOOLS "Build the fitting, scene-making and survey programs" ${_hp_dev_default})
# The host's vector ISA for the batched checker (geometry/simd.hpp): empty,
# the target's baseline (SSE2 on x86-64, NEON on aarch64: portable binaries),
# avx2 (4 lanes, without -mfma) or avx512 (8 lanes, AVX-512F; with -mfma,
# which Eigen demands there, cmake/HandplanCompileOptions.cmake). The lanes
# never fuse a multiply-add in either, so the verdicts are the same bits.
# `handplan --version` prints the choice.
set(HANDPLAN_HOST_ISA "" CACHE STRING "Vector ISA of the host build: empty (portable), avx2 or avx512")
set_property(CACHE HANDPLAN_HOST_ISA PROPERTY STRINGS "" avx2 avx512)
if(NOT HANDPLAN_HOST_ISA STREQUAL "" AND NOT HANDPLAN_HOST_ISA STREQUAL "avx2" AND NOT HANDPLAN_HOST_ISA STREQUAL "avx512")
  message(FATAL_ERROR "HANDPLAN_HOST_ISA must be empty, avx2 or avx512, not '${HANDPLAN_HOST_ISA}'")
endif()
set(HANDPLAN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Read-only reference data (paper, Kautham meshes); tests that need it skip without it")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Position-independent code for the host's and Linux targets' libraries; a
# bare-metal image is linked at fixed addresses (no GOT to place).
if(NOT HANDPLAN_BARE_METAL)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HandplanCompileOptions)
include(GNUInstallDirs)

# ---- dependencies (Debian packages; see tools/setup.sh) ---------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian's ccd-config.cmake reports 2.0 for the 2.1 library: ask for no version.
find_package(ccd REQUIRED)

# ---- the core ----------------------------------------------------------------
add_subdirectory(config)
add_subdirectory(geometry)
add_subdirectory(planner)
add_subdirectory(hal)
add_subdirectory(sim)
add_subdirectory(firmware_api)
# The bare-metal image for the emulated Cortex-M7 board (docs/CROSS.md).
if(HANDPLAN_BARE_METAL)
  add_subdirectory(firmware_api/boards/mps2_an500)
endif()

# ---- host side ----------------------------------------------------------------
if(HANDPLAN_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(HANDPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(HandplanInstall)
