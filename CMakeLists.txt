cmake_minimum_required(VERSION 3.25)
project(handplan VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Heap-free PMD-subspace motion planner for anthropomorphic hand-arm systems")

# ---- options ---------------------------------------------------------------
option(HANDPLAN_BUILD_TESTS "Build the doctest suites" ON)
option(HANDPLAN_BUILD_TOOLS "Build the host tools (CLI, fitting tools, benchmarks)" ON)
option(HANDPLAN_BUILD_BENCHMARKS "Build Google Benchmark micro-benchmarks" ON)
option(HANDPLAN_WERROR "Treat warnings in project code as errors" OFF)
option(HANDPLAN_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
set(HANDPLAN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Read-only reference data (paper, Kautham meshes); tests that need it skip without it")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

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

# ---- host side ----------------------------------------------------------------
if(HANDPLAN_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(HANDPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(HandplanInstall)
