# handplan-ompl-bench (docs/BENCHMARKS.md): handplan's planners against OMPL's
# on the same scenes, seeds and collision checker. Host only and optional:
# built when Debian's libompl-dev is found, never a dependency of the core.
# OMPL's headers stay in one translation unit (ompl_query.cpp).
# Off in cross builds (no host OMPL there) and in the sanitizer build (OMPL is
# not instrumented, and its boost-heavy unit would add CI time for no check).
set(_hp_ompl_default ON)
if(CMAKE_CROSSCOMPILING OR HANDPLAN_SANITIZE)
  set(_hp_ompl_default OFF)
endif()
option(HANDPLAN_BUILD_OMPL_BENCH "Build handplan-ompl-bench when libompl-dev is found" ${_hp_ompl_default})
if(NOT HANDPLAN_BUILD_OMPL_BENCH)
  return()
endif()

find_package(ompl QUIET)
# OMPL's config also lists boost's development symlinks, which libompl-dev does
# not pull in; libompl.so names the boost libraries it needs itself.
find_library(HANDPLAN_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIR} NO_DEFAULT_PATH)
if(NOT OMPL_FOUND OR NOT HANDPLAN_OMPL_LIBRARY)
  message(STATUS "handplan-ompl-bench: libompl-dev not found, not built")
  return()
endif()
message(STATUS "handplan-ompl-bench: OMPL ${OMPL_VERSION}")

add_executable(handplan-ompl-bench main.cpp bench_report.cpp child_process.cpp ompl_query.cpp)
target_link_libraries(handplan-ompl-bench PRIVATE handplan_io handplan_planning handplan_metrics handplan_plot handplan_view CLI11::CLI11)
# Only OMPL's own folder: its config also lists /usr/include, which as a
# system include directory would break the C++ library's #include_next.
target_include_directories(handplan-ompl-bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(handplan-ompl-bench PRIVATE ${HANDPLAN_OMPL_LIBRARY})
handplan_strict_warnings(handplan-ompl-bench)
